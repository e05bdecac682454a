// What `granwave paper` finds in the gathered numbers: the fits against pressure, the elastic
// widths and the finite-size differences.
#include "studies/paper_findings.h"

#include <algorithm>
#include <cmath>

#include "analysis/elastic.h"
#include "analysis/paper_values.h"
#include "core/errors.h"

namespace granwave::studies::paper {

namespace {

namespace el = analysis::elastic;

/// The paper's value of a key of scenes/paper/paper_values.json.
Measured pv(const std::string& key) { return analysis::paper_value(key).measured; }

std::vector<double> values(const std::vector<Measured>& m) {
  std::vector<double> v;
  for (const auto& x : m) v.push_back(x.value);
  return v;
}
/// Standard errors for a weighted fit: a realisation count of one gives none, so a floor.
std::vector<double> errors(const std::vector<Measured>& m, double floor) {
  std::vector<double> v;
  for (const auto& x : m) v.push_back(std::max(std::isfinite(x.error) ? x.error : 0.0, floor));
  return v;
}

/// W/|y| of an elastic reference below the force: FWHM of σ_yy at depths 2 l … h₀ − 2 l, fitted
/// through the origin (W = k d, least squares), the measure the analysis applies to the packing.
double elastic_width_slope(el::ElasticProblem problem) {
  const double h0 = problem.kind == el::ElasticProblem::Kind::Layer ? problem.height : problem.resolved_force_height();
  std::vector<double> depths;
  for (double d = 2.0; d <= h0 - 2.0 + 1e-9; d += 1.0) depths.push_back(d);
  if (depths.empty()) return kNaN;
  const std::vector<double> x = el::grid(problem.width, 0.05);
  const el::StressProfile r = el::solve(problem, x, depths);
  double wd = 0, dd = 0;
  for (std::size_t i = 0; i < depths.size(); ++i) {
    const double w = el::fwhm(x, r.row(r.sigma_yy, i));
    if (std::isfinite(w)) wd += w * depths[i], dd += depths[i] * depths[i];
  }
  return dd > 0 ? wd / dd : kNaN;
}

PaperGeometry paper_geometry(double nu) {
  PaperGeometry g;
  g.size = analysis::paper_value("size_l").measured.value;
  g.nu = std::isfinite(nu) ? nu : analysis::paper_value("nu_e").measured.value;
  el::ElasticProblem q;
  q.width = g.size, q.nu = g.nu, q.walls = el::ElasticProblem::Walls::Rough;
  g.load_width = q.load_width;
  for (double d = 2.0; d <= g.size / 2.0 - 2.0 + 1e-9; d += 1.0) g.depths.push_back(d);
  g.half_plane = analysis::half_plane_width_slope(g.depths, g.load_width, 0.05);
  q.kind = el::ElasticProblem::Kind::Layer, q.height = g.size / 2.0;
  g.layer = elastic_width_slope(q);
  q.kind = el::ElasticProblem::Kind::Strip, q.height = g.size, q.force_height = g.size / 2.0;
  g.strip = elastic_width_slope(q);
  return g;
}

/// The run's geometry from the main case's summary.json, its elastic W/|y| at ν = 0.1, 0.2, the
/// paper's ν_e and 0.4 (the half-plane's does not depend on ν).
RunGeometryWidths run_geometry_widths(const Json& summary) {
  RunGeometryWidths out;
  el::ElasticProblem base;
  base.width = number(at(summary, {"geometry", "lx_l"}));
  const double h0 = number(at(summary, {"geometry", "force_height_l"}));
  const double H = number(at(summary, {"geometry", "strip_height_l"}));
  out.lx = base.width, out.force_height = h0, out.strip_height = H;
  for (double nu : {0.1, 0.2, pv("nu_e").value, 0.4}) {
    std::vector<double> widths;
    for (auto [kind, walls] : {std::pair{el::ElasticProblem::Kind::Layer, el::ElasticProblem::Walls::Rough},
                               {el::ElasticProblem::Kind::Strip, el::ElasticProblem::Walls::Rough},
                               {el::ElasticProblem::Kind::Layer, el::ElasticProblem::Walls::Smooth},
                               {el::ElasticProblem::Kind::Strip, el::ElasticProblem::Walls::Smooth}}) {
      el::ElasticProblem q = base;
      q.kind = kind, q.walls = walls, q.nu = nu;
      q.height = kind == el::ElasticProblem::Kind::Layer ? h0 : H;
      if (kind == el::ElasticProblem::Kind::Strip) q.force_height = h0;
      double k = kNaN;
      try {
        if (std::isfinite(q.width) && std::isfinite(q.height)) k = elastic_width_slope(q);
      } catch (const InputError&) {
      }
      widths.push_back(k);
    }
    out.by_nu.emplace_back(nu, widths);
  }
  return out;
}

/// Fig. 2: φ with the protocol's spread; Z − Z_c ∼ p^a at the paper's Z_c and with Z_c free.
void find_coordination(Findings& f) {
  for (const auto& c : f.cells) f.phi_compared.push_back(analysis::with_systematic(c.phi, analysis::kPhiProtocolSpread));
  f.zc = pv("z_c").value;
  std::vector<Measured> za, zamc, zb;
  for (const auto& c : f.cells) za.push_back(c.z_all), zb.push_back(c.z_backbone);
  for (std::size_t p = 0; p < kPressures.size(); ++p) zamc.push_back({za[p].value - f.zc, za[p].error});
  f.z_fit = analysis::fit_power_law(kPressures, values(zamc), errors(zamc, 1e-3));
  auto free_fit_of = [&](const std::vector<Measured>& z) {
    const std::vector<double> v = values(z);
    const double lowest = *std::min_element(v.begin(), v.end());
    return analysis::fit_offset_power_law(kPressures, v, errors(z, 1e-3), std::min(3.0, lowest - 1.0), lowest - 1e-3);
  };
  f.z_free = free_fit_of(za), f.z_backbone_free = free_fit_of(zb);
}

/// Fig. 3: the events of the main case, and the front speed against p fitted where Hertz holds.
/// The speed's exponent is beyond the paper (it states none; it cites the 3D effective-medium
/// moduli ∝ p^{1/3}, so c ∝ p^{1/6}).
void find_transient(Findings& f) {
  const CaseResult& main = f.main_result();
  if (main.event_values.size() >= 2) {
    f.a_decreases = true;
    for (std::size_t p = 1; p < main.event_values.size(); ++p)
      if (!(main.event_values[p][0].value < main.event_values[p - 1][0].value)) f.a_decreases = false;
  }
  if (!main.events.empty()) {
    f.all_events = true;
    for (const auto& pr : main.events)
      for (const auto& e : pr) f.all_events = *f.all_events && std::isfinite(e.value);
  }
  std::vector<double> hertz_c, hertz_e;
  for (std::size_t p = 0; p < kPressures.size(); ++p) {
    f.speed.push_back(f.of(static_cast<int>(p), 1, 0.3, "hybrid").speed);
    if (!f.cells[p].hertz) continue;
    f.hertz_pressures.push_back(kPressures[p]), hertz_c.push_back(f.speed.back().value);
    hertz_e.push_back(std::max(std::isfinite(f.speed.back().error) ? f.speed.back().error : 0.0, 1.0));
  }
  f.speed_fit = analysis::fit_power_law(f.hertz_pressures, hertz_c, hertz_e);
  f.speed_reference = {pv("emt_moduli_exponent").value / 2.0, 0.0};  // c = √(modulus/ρ)
}

/// Fig. 5: the widths at the five pressures, their trend in log₁₀ p, the wall shear's power law.
void find_pressure_dependence(Findings& f) {
  for (std::size_t p = 0; p < kPressures.size(); ++p) {
    f.width_rough.push_back(f.of(static_cast<int>(p), 2, 0.3, "static").width);
    f.width_smooth.push_back(f.of(static_cast<int>(p), 2, 0.0, "static").width);
    f.wall_shear.push_back(f.of(static_cast<int>(p), 2, 0.0, "static").wall_shear);
  }
  std::vector<double> lp;
  for (double p : kPressures) lp.push_back(std::log10(p));
  f.width_trend = analysis::fit_line(lp, values(f.width_rough), errors(f.width_rough, 1e-3));
  f.shear_fit = analysis::fit_power_law(kPressures, values(f.wall_shear), errors(f.wall_shear, 1e-12));
}

/// Finite size: the profiles of L = 1, 2, 3 cells against each other, and their widths.
void find_size(const Plan& plan, Findings& f) {
  for (int tile = 1; tile <= 3; ++tile)
    f.size_h5.push_back(plan.case_dir(*plan.find(kMain, tile, 0.3, tile == 1 ? "hybrid" : "static")) + "/analysis.h5");
  f.size_half = std::floor(f.cell_l / 4.0);  // |x| ≤ L/4 of the smallest box
  for (const char* comp : {"sigma_xx", "sigma_yy", "sigma_xy"})
    f.size_difference[comp] = {profile_difference(f.size_h5[0], f.size_h5[1], comp, f.size_half),
                               profile_difference(f.size_h5[1], f.size_h5[2], comp, f.size_half)};
  f.width_size = {f.main_result().width, f.of(kMain, 2, 0.3, "static").width, f.of(kMain, 3, 0.3, "static").width};
}

}  // namespace

const CaseResult& Findings::of(int p, int tile, double friction, const std::string& method) const {
  return cases.at(plan->find(p, tile, friction, method)->id);
}

double Findings::smooth_misfit(int p) const { return value_of(of(p, 2, 0.0, "static").elastic_rms, "strip_smooth"); }

double value_of(const std::map<std::string, double>& m, const std::string& name) {
  return m.count(name) ? m.at(name) : kNaN;
}

Findings gather_findings(const Plan& plan) {
  Findings f;
  f.plan = &plan;
  for (std::size_t p = 0; p < kPressures.size(); ++p) f.cells.push_back(cell_stats(plan, static_cast<int>(p)));
  for (const Case& c : plan.cases) f.cases[c.id] = case_result(plan, c);
  const Json& summary = f.main_result().summary;
  f.cell_l = number(at(summary, {"geometry", "lx_l"}));
  find_coordination(f);
  find_transient(f);
  // The paper's elastic width is the half-plane's (Flamant), in its geometry and depth range; our
  // layer and strip, in the paper's geometry and in ours, are shown beside it.
  f.geometry = paper_geometry(number(at(summary, {"geometry", "nu"})));
  f.run_widths = run_geometry_widths(summary);
  find_pressure_dependence(f);
  find_size(plan, f);
  return f;
}

}  // namespace granwave::studies::paper
