#include "run/run_observers.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/errors.h"
#include "core/interrupt.h"
#include "io/run_file.h"
#include "sim/linear_dynamics.h"
#include "sim/prepare.h"

namespace granwave {

namespace {

std::string format_g(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

/// The hybrid run already went on past its switch (a resumed run finds the event again).
bool hybrid_decided(const RunRecorder& rec) {
  for (const auto& e : rec.events())
    if (e.kind == "hybrid_fallback") return true;
  return false;
}

/// What most likely made a run unstable, and what to change, from the evidence: the packing's
/// own overlaps, a force that is not small against the contact forces, else the timestep.
std::string unstable_advice(const RunSpec& rs, double start_overlap, double timestep) {
  std::ostringstream o;
  if (start_overlap > hertz_warn_overlap)
    o << "the packing itself is pressed to half overlaps w/R ~ " << start_overlap
      << " (from <f>) before the force; prepare it at a lower packing.pressure";
  else if (rs.force_amplitude >= 1.0)
    o << "the point force is " << rs.force_amplitude
      << " <f>, not small against the contact forces: it drives the grain through its neighbours; lower "
         "run.force_amplitude (the linear response needs f << <f>, the paper uses 1e-6)";
  else if (rs.timestep > 0.0)
    o << "run.timestep = " << timestep << " s is too large for these contacts; lower it, or set 0 to derive it from "
      << "run.dt_safety";
  else
    o << "the timestep dt = " << timestep << " s (run.dt_safety = " << rs.dt_safety << ") is too large; lower run.dt_safety";
  return o.str();
}

}  // namespace

StaticResponse::StaticResponse(const Packing& pk, const RunSpec& rs, const ExternalLoad& load,
                               double fmag, ResponseEngine& eng, RunRecorder& rec)
    : pk(pk), rs(rs), applied(load), fmag(fmag), eng(eng), rec(rec), linear(rs.method == RunMethod::linear) {}

void StaticResponse::start_linear() {
  const auto t0 = std::chrono::steady_clock::now();
  linear_limit = solve_static_response(eng.reference_network(), pk.grains, eng.law(), rs.friction > 0.0, applied, pk.rattler);
  solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  start_linear_dynamics(eng, linear_limit);
}

std::string StaticResponse::load(const std::string& how) {
  const auto t0 = std::chrono::steady_clock::now();
  StaticSolution sol = linear ? linear_limit
                              : solve_static_response(eng.reference_network(), pk.grains, eng.law(),
                                                      rs.friction > 0.0, applied, pk.rattler);
  throw_if_interrupted();  // the factorisation cannot be stopped midway; its result is not written
  eng.set_linear_response(sol);
  if (!linear) solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Assembly, factorisation and refinement; a wall time, so an attribute and not in the
  // event's rule: the events of two identical runs stay the same bits.
  rec.attribute("static_solve_s", solve_seconds);
  solver = sol.solver;
  parts = sol.seconds;
  lv = eng.linear_validity();
  std::ostringstream rule;
  rule << how << "direct solve K u = f (relative residual " << sol.residual << ", " << sol.refinements
       << " refinements, " << sol.solver << "); max residual force " << eng.max_residual_force() << " N = "
       << (fmag > 0 ? eng.max_residual_force() / fmag : 0.0)
       << " f of the linear forces; at this f the nonlinear law would open " << lv.opened << ", slide "
       << lv.sliding << " and close " << lv.closed << " contacts";
  return rule.str();
}

Verdict RecordSample::operator()(long) {
  const double ke = rec.sample(eng);
  loop.max_work = std::max(loop.max_work, std::abs(eng.work_done()));
  sample.ke = ke;
  sample.resid = eng.max_residual_force();
  loop.max_ke = std::max(loop.max_ke, ke);
  return Verdict::go_on;
}

Verdict StabilityCheck::operator()(long s) {
  const double ke = sample.ke, fmag = scales_.fmag, e_scale = scales_.e_scale;
  const bool nan = !std::isfinite(ke);
  const double overlap = eng.max_overlap_ratio();
  if (!(nan || overlap > 0.2 || (fmag > 0 && ke > 2.0 * loop.max_work + 1e-300 && ke > 1e-6 * e_scale)))
    return Verdict::go_on;
  std::ostringstream why;
  why << (nan ? "kinetic energy is not finite" : overlap > 0.2 ? "overlap beyond 0.2 R" : "kinetic energy exceeds the work done by the force")
      << " at step " << s << " (t = " << eng.time() << " s): KE = " << ke << " J, work = " << eng.work_done()
      << " J, max overlap w/R = " << overlap << "; " << unstable_advice(rs, scales_.start_overlap, eng.timestep());
  rec.event({"unstable", s, eng.time(), -1, ke, why.str(), "J"});
  rec.snapshot(eng);
  const std::string path = rec.finish(eng, run_file::status_unstable);
  if (ending_) ending_();
  throw NumericalError(why.str() + " (diagnostic file " + path + ")");
}

std::string SwitchContext::reflection_note() const {
  if (rs.record_time > 0.0) return "";
  const std::string n = rec.reflection_note();
  return n.empty() ? n : "; " + n;
}

bool SwitchContext::transient_in() const {
  if (rs.record_time > 0.0) return eng.time() >= rs.record_time;
  return rec.reflections_in() || eng.time() >= rec.reflection_deadline();
}

Verdict LinearSwitch::operator()(long) {
  const RunSpec& rs = c_.rs;
  const ResponseEngine& eng = c_.eng;
  const bool transient_in = c_.transient_in();
  if (!(transient_in || (c_.sample.ke < rs.kinetic_tolerance * c_.loop.max_ke &&
                         c_.sample.resid < rs.residual_tolerance * c_.fmag)))
    return Verdict::go_on;
  const std::string rule = c_.statics.load(
      "linear: transient of the linearised dynamics recorded to t = " + format_g(eng.time()) + " s (step " +
      std::to_string(eng.steps()) + (transient_in ? ", the transient in" + c_.reflection_note() : ", at rest") +
      "); final state, their t -> infinity limit, by the ");
  c_.rec.event({"equilibrium", eng.steps(), eng.time(), -1, eng.max_residual_force(), rule, "N"});
  c_.end.equilibrium = c_.end.switched = true;
  return Verdict::stop;
}

Verdict HybridSwitch::operator()(long) {
  RunRecorder& rec = c_.rec;
  const ResponseEngine& eng = c_.eng;
  const double fmag = c_.fmag;
  if (hybrid_decided(rec) || !c_.transient_in()) return Verdict::go_on;
  const ResponseEngine::NonlinearCount nc = eng.nonlinear_count();
  const long at = eng.steps();
  const double t_switch = eng.time();
  if (nc.total() == 0) {
    const std::string rule = c_.statics.load(
        "hybrid: transient recorded to t = " + format_g(t_switch) + " s (step " + std::to_string(at) +
        c_.reflection_note() + "), the linear law off by at most " + format_g(nc.max_excess / fmag) + " f at any contact that slid, "
        "opened or closed (floor " + format_g(hybrid_floor / fmag) + " f); final state by the ");
    rec.event({"equilibrium", at, t_switch, -1, eng.max_residual_force(), rule, "N"});
    c_.end.equilibrium = c_.end.switched = true;
    return Verdict::stop;
  }
  std::ostringstream why;
  why << "hybrid: transient recorded to t = " << t_switch << " s" << c_.reflection_note() << ", but contacts off by more than "
      << hybrid_floor / fmag << " f opened " << nc.opened << ", slid " << nc.slid << " and closed " << nc.closed
      << " times (contact-evaluations; the linear law off by up to " << nc.max_excess << " N = "
      << nc.max_excess / fmag << " f): the linear solve would miss that; the dynamics go on to equilibrium";
  rec.event({"hybrid_fallback", at, t_switch, -1, static_cast<double>(nc.total()), why.str(), "1"});
  if (note_) note_(why.str());
  return Verdict::go_on;
}

Verdict EquilibriumCheck::operator()(long s) {
  const double ke = sample.ke, resid = sample.resid;
  if (!(fmag == 0.0 || (ke < rs.kinetic_tolerance * loop.max_ke && resid < rs.residual_tolerance * fmag)))
    return Verdict::go_on;
  std::ostringstream rule;
  rule << "kinetic energy " << ke << " J < " << rs.kinetic_tolerance << " x its maximum (" << loop.max_ke
       << " J) and max residual response force " << resid << " N < " << rs.residual_tolerance << " f";
  rec.event({"equilibrium", s, eng.time(), -1, resid, rule.str(), "N"});
  end.equilibrium = true;
  return Verdict::stop;
}

}  // namespace granwave
