// granwave run: apply the point force to a packing and record the transient into run.h5.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <sstream>

#include "analysis/options.h"
#include "cli/commands.h"
#include "cli/common.h"
#include "cli/progress.h"
#include "run/scene.h"
#include "cli/stages.h"
#include "cli/target_error.h"
#include "io/folder_lock.h"
#include "io/h5.h"
#include "io/packing_io.h"
#include "probes/recorder.h"
#include "io/run_file.h"
#include "core/errors.h"
#include "core/interrupt.h"
#include "sim/linear_dynamics.h"
#include "sim/prepare.h"
#include "sim/response.h"
#include "sim/static_solve.h"

namespace granwave::cli {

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

}  // namespace

std::vector<probes::CellIndex> parse_probes(const std::string& text) {
  std::vector<probes::CellIndex> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ';')) {
    if (item.find_first_not_of(" ") == std::string::npos) continue;
    int x, y;
    char extra;
    if (std::sscanf(item.c_str(), " %d , %d %c", &x, &y, &extra) != 2)
      throw InputError("key 'probes.positions': cannot read '" + item + "' as 'x,y' (integers, units of l)");
    out.push_back({x, y});
  }
  return out;
}

namespace {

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

std::string stage_run(const Scene& scene, const std::string& packing_path, const std::string& dir, bool quiet,
                      const RunFlags& flags) {
  const io::FolderLock lock(dir, "run");  // before anything is read: the command's own, if it took it
  Packing pk = read_packing(packing_path, scene.material.density);
  check_packing_material(pk, scene.material, packing_path, flags.allow_material_change);
  // The run works on the grains in rows of the box (spatial_order: granwave prepare's order), so
  // neighbours have nearby indices and each thread its own band; an imported packing in any
  // other order is sorted here, before anything is measured, so it runs the same bits as the
  // sorted file. `user` maps back: the file's index of each grain of the run, for the grain
  // numbers the user gives and reads (run.force_grain, messages, every grain-indexed output).
  std::vector<int> user;  // empty: the file is in the run's order
  {
    const std::vector<std::size_t> order = spatial_order(pk.grains, pk.box);
    bool sorted = true;
    for (std::size_t k = 0; k < order.size() && sorted; ++k) sorted = order[k] == k;
    if (!sorted) {
      pk.grains.permute(order);
      if (pk.rattler.size() == order.size()) {
        std::vector<std::uint8_t> r(order.size());
        for (std::size_t k = 0; k < order.size(); ++k) r[k] = pk.rattler[order[k]];
        pk.rattler = std::move(r);
      }
      user.assign(order.begin(), order.end());
    }
  }
  auto user_grain = [&](int g) { return user.empty() || g < 0 ? g : user[g]; };
  check_memory(run_memory_bytes(static_cast<double>(pk.grains.size())),
               "running " + std::to_string(pk.grains.size()) + " grains of " + packing_path);
  // One measurement of the packing as it is (walls frozen): ⟨f⟩ for the force, and the rattlers
  // when the file does not carry them (CSV imports).
  std::vector<std::uint8_t> rattler;
  const PackingStats stats =
      measure_packing(pk.grains, pk.box, scene.material, scene.packing.rattler_min_contacts, &rattler);
  if (pk.rattler.size() != pk.grains.size()) pk.rattler = rattler;
  if (!(stats.mean_force > 0.0))
    throw InputError(packing_path + ": no force-bearing contact (<f> = 0 N): not a jammed packing, no force scale");
  // Grains that cannot take the force: rattlers, and (when rattler_min_contacts is 0) grains
  // without any force-bearing contact, whose equilibrium under f does not exist.
  std::vector<std::uint8_t> loose = pk.rattler;
  if (scene.packing.rattler_min_contacts < 1) measure_packing(pk.grains, pk.box, scene.material, 1, &loose);
  double r_mean = 0.0;  // [m] of the packing's grains (a CSV's need not be the scene's)
  for (double r : pk.grains.radius) r_mean += r / static_cast<double>(pk.grains.size());
  const double start_overlap = overlap_ratio(stats.mean_force, r_mean, scene.material);
  if (start_overlap > hertz_warn_overlap) {
    std::ostringstream w;
    w << packing_path << ": <f> = " << stats.mean_force << " N is a half overlap w/R = " << start_overlap << ", past "
      << hertz_warn_overlap << " where Hertz's small-strain law holds";
    warn(w.str());
  }
  const RunSpec& rs = scene.run;
  Material mat = scene.material;
  mat.friction = rs.friction;
  EngineOptions opt;
  opt.friction = rs.friction > 0.0;
  opt.dt = rs.timestep;
  opt.dt_safety = rs.dt_safety;
  opt.damping = rs.damping;
  opt.damping_rot = rs.damping_rot;
  opt.normal_dashpot = rs.normal_dashpot;
  ResponseEngine eng(pk.grains, pk.box, mat, opt);
  if (rs.timestep > 0.0) {
    // Past 2/omega_max velocity Verlet amplifies the stiffest mode every step: the run either blows
    // up or, at a timestep far past it, flies apart between samples and "completes" with a wrong
    // answer. Refused before any step, with the bound.
    const double bound = eng.stability_bound();
    if (!(rs.timestep <= bound)) {
      std::ostringstream o;
      o << "key 'run.timestep': " << rs.timestep << " s is past the stability bound 2/omega_max = " << bound
        << " s of this packing's contacts (velocity Verlet, omega_max the contact network's frequency bound); use at "
           "most " << bound << " s, or 0 to derive it from run.dt_safety (" << rs.dt_safety << ": "
        << bound * M_PI * rs.dt_safety << " s)";
      throw InputError(o.str());
    }
  }
  if (!pk.springs.empty()) {
    // A frictional preparation: the reference is in equilibrium with its springs, which the run
    // takes up (dynamic: the springs' change from them; static: the sticking stiffness about the
    // reference, a contact at the Coulomb cap counted among those the full law would slide).
    if (!opt.friction)
      throw InputError(packing_path + ": prepared with friction (packing.friction = " +
                       std::to_string(pk.stats.friction) + "): its tangential springs hold it in equilibrium, so "
                       "key 'run.friction' must be > 0 (the same mu, or more)");
    eng.set_reference_springs(pk.springs);
    if (rs.friction < pk.stats.friction)
      warn(packing_path + ": run.friction = " + std::to_string(rs.friction) + " is below the mu_prep = " +
           std::to_string(pk.stats.friction) + " the packing was prepared with: contacts past the new Coulomb cap "
           "slide at once");
  }

  // The point force, f = amplitude × ⟨f⟩ of the reference.
  const double mean_f = stats.mean_force;
  const int n_grains = static_cast<int>(pk.grains.size());
  if (rs.force_grain >= n_grains)
    throw InputError("key 'run.force_grain': grain " + std::to_string(rs.force_grain) +
                     " is not a grain of the packing (" + std::to_string(n_grains) + " grains)");
  int grain = rs.force_grain;  // in the run's order
  if (grain >= 0 && !user.empty()) grain = static_cast<int>(std::find(user.begin(), user.end(), grain) - user.begin());
  if (grain < 0) grain = central_grain(pk.grains, pk.box, loose);
  if (grain < 0) throw InputError("the packing has no mobile grain to apply the force to");
  if (pk.grains.is_wall[grain])
    throw InputError("key 'run.force_grain': grain " + std::to_string(user_grain(grain)) +
                     " is not a mobile grain of the packing (" + std::to_string(n_grains) + " grains)");
  if (loose[grain])
    throw InputError("key 'run.force_grain': grain " + std::to_string(user_grain(grain)) +
                     " is a rattler (fewer than packing.rattler_min_contacts force-bearing contacts, or none): it "
                     "cannot hold a force, so the run could never reach equilibrium; choose another grain or -1");
  if (rs.method != "static") {
    // The step count must be a number the loop can hold, and one a run can finish.
    const double steps = std::ceil(rs.max_time / eng.timestep());
    const double grain_steps = steps * static_cast<double>(pk.grains.size());
    if (!(grain_steps <= 1e16)) {
      std::ostringstream o;
      o << "key 'run.max_time': " << rs.max_time << " s is " << steps << " steps of dt = " << eng.timestep()
        << " s for " << pk.grains.size() << " grains, more than the 1e16 grain-steps a run may take (decades at 1e7 "
        << "grain-steps per second); lower it";
      throw InputError(o.str());
    }
  }
  const double fmag = rs.force_amplitude * mean_f;
  const double ang = rs.force_angle * M_PI / 180.0;
  PointForce pf{grain, fmag * std::cos(ang), fmag * std::sin(ang)};

  // Cells centred on the perturbed grain; probes in units of l from it.
  const double l = scene.probes.cell;
  const double x0 = pk.grains.x[grain], y0 = pk.grains.y[grain];
  double ylo = 0.0, yhi = pk.box.ly;
  // A cell must hold grains (l >= the smallest radius) and the box at least one cell; smaller l
  // also makes a grid of (L/l)^2 cells that need not fit in memory.
  const double r_min = *std::min_element(pk.grains.radius.begin(), pk.grains.radius.end());
  if (l < r_min || l > std::min(pk.box.lx, pk.box.ly)) {
    std::ostringstream o;
    o << "key 'probes.cell': l = " << l << " m must be from the smallest grain radius " << r_min
      << " m to the shorter box side " << std::min(pk.box.lx, pk.box.ly) << " m";
    throw InputError(o.str());
  }
  RecorderSetup setup;
  setup.grid = probes::make_periodic_grid(x0, y0, l, pk.box.lx, ylo, yhi);
  setup.probe_cells = parse_probes(scene.probes.positions);
  const std::size_t setup_probe_count = setup.probe_cells.size();
  for (const auto& c : setup.probe_cells)
    if (!setup.grid.contains(c.ix, c.iy))
      throw InputError("key 'probes.positions': probe (" + std::to_string(c.ix) + "," + std::to_string(c.iy) +
                       ") is outside the packing");
  // The same mapping as the offline analysis uses, so online and offline events agree.
  setup.rules = probes::event_rules(scene.events, fmag, l);
  for (const auto& c : setup.probe_cells) {
    probes::ResponseContext ctx;
    ctx.t0 = 0.0;
    ctx.sigma_t0 = 0.0;
    ctx.distance = std::hypot(c.ix, c.iy) * l;
    const double yprobe = y0 + c.iy * l;
    ctx.wall_distance = c.iy <= 0 ? yprobe : pk.box.ly - yprobe;
    if (ctx.wall_distance < 0.0) {
      std::ostringstream o;
      o << "key 'probes.positions': probe (" << c.ix << "," << c.iy << ") lies " << -ctx.wall_distance
        << " m beyond the " << (c.iy <= 0 ? "bottom" : "top") << " wall (force grain at y = " << y0
        << " m, box height " << pk.box.ly << " m, l = " << l << " m)";
      throw InputError(o.str());
    }
    // Below a downward force the response is compressive; above it, dilatation.
    const double down = -pf.fy;
    ctx.sign = (c.iy < 0) == (down > 0) ? 1 : -1;
    if (fmag == 0.0) ctx.sign = 1;
    setup.contexts.push_back(ctx);
  }
  setup.snapshots = scene.probes.snapshot_every > 0;
  setup.grain_snapshot_every = scene.probes.grain_snapshot_every;
  setup.user_index = user;
  Provenance prov{scene.name, resolved_scene_toml(scene), scene.seed, command_line()};
  RunRecorder rec(dir, prov, eng, setup,
                  {{"force_grain", user_grain(grain)}, {"force_x_N", pf.fx}, {"force_y_N", pf.fy}, {"mean_force_N", mean_f},
                   {"timestep_s", eng.timestep()}, {"friction", rs.friction}, {"damping_per_s", rs.damping},
                   {"force_amplitude", rs.force_amplitude}});
  for (const auto& [name, value] : flags.attributes) rec.attribute(name, value);

  // Energy scale f²/k for the stability check, k the Hertz stiffness at the mean contact force.
  const double w_typ = eng.law().half_overlap_at(mean_f, r_mean, r_mean);
  const double kmean = eng.law().normal_stiffness_r(w_typ, effective_radius(r_mean, r_mean));
  const double e_scale = fmag * fmag / kmean;  // [J]
  eng.set_point_force(pf);
  eng.compute_forces();
  std::ostringstream what;  // 6 significant digits: std::to_string would print 1e-7 N as 0.000000
  what << "point force of " << fmag << " N (f/<f> = " << rs.force_amplitude << ") at angle " << rs.force_angle
       << " deg on grain " << user_grain(grain);
  rec.event({"perturb", 0, 0.0, -1, fmag, what.str(), "N"});
  if (flags.resume && rs.method == "static")
    throw InputError("--resume: run.method = \"static\" has no transient to resume; run it again");
  if (flags.resume && rs.method == "linear")
    throw InputError("--resume: run.method = \"linear\" is not resumable (its transient is cheap); run it again");
  // The linear static response by a sparse solve (method 3 of DESIGN §3), loaded into the
  // engine; returns the rule of the equilibrium event it makes.
  ResponseEngine::LinearValidity lv;
  double solve_seconds = 0.0;
  const char* solver = "";
  StaticTiming parts;
  const bool linear = rs.method == "linear";
  StaticSolution linear_limit;  // linear: the solve, made before the transient for its network
  auto solve_statically = [&](const std::string& how) {
    const auto t0 = std::chrono::steady_clock::now();
    StaticSolution sol = linear ? linear_limit
                                : solve_static_response(eng.reference_network(), pk.grains, eng.law(),
                                                        rs.friction > 0.0, pf, pk.rattler);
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
  };
  auto print_static = [&] {
    std::printf("static solve    %.3g s (%s; CPU s: network %.3g, assembly %.3g, ordering %.3g, factorisation %.3g, "
                "solve %.3g, refinement %.3g)\n",
                solve_seconds, solver, parts.network, parts.assemble, parts.order, parts.factor, parts.solve, parts.refine);
    if (lv.opened + lv.sliding + lv.closed > 0)
      std::printf("linear regime   at f = %.3g N the full law would open %d, slide %d and close %d of the %d contacts; "
                  "the linear response ignores that (run.method = \"dynamic\" does not)\n",
                  fmag, lv.opened, lv.sliding, lv.closed, stats.contacts);
  };
  if (rs.method == "static") {
    const std::string rule = solve_statically("");
    rec.sample(eng);
    rec.event({"equilibrium", 0, 0.0, -1, eng.max_residual_force(), rule, "N"});
    const std::string path = rec.finish(eng, run_file::status_complete);
    if (!quiet) {
      double bfx, bfy, tfx, tfy;
      eng.wall_forces(bfx, bfy, tfx, tfy);
      print_static();
      std::printf("wall forces     bottom %.6g N, top %.6g N (y, received by the walls); |sum - f_y| = %.3g f\n", bfy, tfy,
                  fmag > 0 ? std::abs(bfy + tfy - pf.fy) / fmag : 0.0);
      std::printf("wrote           %s\n", path.c_str());
    }
    return path;
  }
  if (linear) {
    const auto t0 = std::chrono::steady_clock::now();
    linear_limit =
        solve_static_response(eng.reference_network(), pk.grains, eng.law(), rs.friction > 0.0, pf, pk.rattler);
    solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    start_linear_dynamics(eng, linear_limit);
  }
  const bool hybrid = rs.method == "hybrid";
  if (hybrid && rs.record_time <= 0.0 && setup_probe_count == 0)
    throw InputError("key 'run.method': \"hybrid\" with run.record_time = 0 waits for every probe's B' event, but "
                     "probes.positions is empty; set run.record_time [s]");
  // Hybrid: the final state may come from the linear solve when the linear law was off by less
  // than a floor at every contact that opened, slid or closed in the transient. One contact force
  // off by δF moves the stress of a cell of side l by at most δF·2R/l², against a peak of ~f/l
  // near the force: δF = 1e-4 f is ≤ 1e-4 of the peak. The reference's near-zero contacts carry
  // forces known only to its largest residual r (1e-10 <f> = 1e-4 f at the default f): an error
  // within 10 r of it is the reference's own uncertainty, which the dynamics do not resolve either.
  const double hybrid_floor = std::max(1e-4 * fmag, 10.0 * stats.max_residual);  // [N]
  if (hybrid) eng.set_nonlinear_floor(hybrid_floor);  // the dynamic method counts nothing (~5 % of a pair loop)
  LoopState loop;
  if (flags.resume) {
    const std::string from = RunRecorder::resume_source(dir);
    {
      // Only the keys that shape the run must match: render.*, analysis.*, threads (resume
      // notes another count), name and run.checkpoint_every do not change its bits.
      const std::string stored = h5::File::open(from).read_attr_string("/", "scene");
      const auto diff = scene_differences(parse_scene(stored, from + " (scene attribute)"), scene,
                                          {"render", "analysis", "threads", "name", "run.checkpoint_every"});
      if (!diff.empty()) {
        std::string list;
        for (const auto& d : diff) list += (list.empty() ? "" : "; ") + d;
        throw InputError(from + ": was recorded with another resolved scene: " + list +
                         "; resume needs the same values of the keys that shape the run");
      }
    }
    rec.resume(from, eng, loop);
    if (!quiet) std::printf("resuming       %s at step %ld (t = %.4g s)\n", from.c_str(), eng.steps(), eng.time());
  } else {
    rec.sample(eng);
  }

  const long max_steps = static_cast<long>(std::ceil(rs.max_time / eng.timestep()));
  const int every = scene.probes.every;
  const int snap = scene.probes.snapshot_every;
  const long batch = static_cast<long>(1e6 / static_cast<double>(pk.grains.size()));  // steps a call, at most
  Progress bar("run", !quiet);
  if (!quiet) {
    char line[200];
    std::snprintf(line, sizeof line, "dt = %.4g s, up to %ld steps (%.4g s), f = %.4g N", eng.timestep(), max_steps,
                  rs.max_time, fmag);
    bar.note(line);
  }
  std::string status = run_file::status_complete;
  bool equilibrium = false, hybrid_switched = false;
  // Tests only: "k" raises the interrupt flag before step k, as SIGINT would; "k,kill" sends
  // SIGKILL there (deterministic interrupts for the resume tests).
  const char* stop_env = std::getenv("GRANWAVE_TEST_INTERRUPT_AT_STEP");
  const long stop_at = stop_env ? std::atol(stop_env) : -1;
  const bool stop_kill = stop_env && std::strstr(stop_env, ",kill");
  using clock = std::chrono::steady_clock;
  auto last_checkpoint = clock::now();
  try {
    for (long s = eng.steps() + 1; s <= max_steps; ++s) {
      // Here, between whole steps, the state is what a resume continues from. The flag is one
      // atomic load: polled before every batch of steps (below), an interrupt is honoured within
      // a batch's wall time.
      if (s == stop_at) stop_kill ? void(std::raise(SIGKILL)) : request_interrupt();
      throw_if_interrupted();
      if (rs.checkpoint_every > 0 &&
          std::chrono::duration<double>(clock::now() - last_checkpoint).count() >= rs.checkpoint_every) {
        rec.checkpoint(eng, loop);
        last_checkpoint = clock::now();
      }
      // The steps up to the next sample, snapshot or test interrupt in one call: one team of
      // threads for all of them (the same bits as one by one). At most ~1e6 grain-steps (~0.1 s)
      // a call, so the interrupt flag and the checkpoint clock are still looked at often.
      long last = std::min({max_steps, (s + every - 1) / every * every, s - 1 + std::max(1L, batch)});
      if (snap > 0) last = std::min(last, (s + snap - 1) / snap * snap);
      if (stop_at > s) last = std::min(last, stop_at - 1);
      eng.step(last - s + 1);
      s = last;
      if (snap > 0 && s % snap == 0 && eng.time() <= scene.probes.snapshot_until) rec.snapshot(eng);
      if (s % every != 0) continue;
      const double ke = rec.sample(eng);
      loop.max_work = std::max(loop.max_work, std::abs(eng.work_done()));
      // Unstable: NaN, an overlap beyond 20 % of R, or more kinetic energy than the force ever
      // put in (damping only removes energy): the timestep is too large.
      const bool nan = !std::isfinite(ke);
      const double overlap = eng.max_overlap_ratio();
      if (nan || overlap > 0.2 || (fmag > 0 && ke > 2.0 * loop.max_work + 1e-300 && ke > 1e-6 * e_scale)) {
        std::ostringstream why;
        why << (nan ? "kinetic energy is not finite" : overlap > 0.2 ? "overlap beyond 0.2 R" : "kinetic energy exceeds the work done by the force")
            << " at step " << s << " (t = " << eng.time() << " s): KE = " << ke << " J, work = " << eng.work_done()
            << " J, max overlap w/R = " << overlap << "; " << unstable_advice(rs, start_overlap, eng.timestep());
        rec.event({"unstable", s, eng.time(), -1, ke, why.str(), "J"});
        rec.snapshot(eng);
        status = run_file::status_unstable;
        const std::string path = rec.finish(eng, status);
        bar.finish();
        throw NumericalError(why.str() + " (diagnostic file " + path + ")");
      }
      const double resid = eng.max_residual_force();
      loop.max_ke = std::max(loop.max_ke, ke);
      const bool transient_in = rs.record_time > 0.0 ? eng.time() >= rs.record_time : rec.reflections_in();
      if (linear && (transient_in || (ke < rs.kinetic_tolerance * loop.max_ke && resid < rs.residual_tolerance * fmag))) {
        // Linear: the final state is the t → ∞ limit of these dynamics, the solve made at the start.
        const std::string rule = solve_statically(
            "linear: transient of the linearised dynamics recorded to t = " + format_g(eng.time()) + " s (step " +
            std::to_string(eng.steps()) + (transient_in ? ", the transient in" : ", at rest") +
            "); final state, their t -> infinity limit, by the ");
        rec.event({"equilibrium", eng.steps(), eng.time(), -1, eng.max_residual_force(), rule, "N"});
        equilibrium = hybrid_switched = true;
        break;
      }
      if (hybrid && !hybrid_decided(rec) && transient_in) {
        // Hybrid: the transient is in. The linear solve gives the final state if the dynamics
        // so far stayed linear (no contact off by more than the floor); else go on.
        const ResponseEngine::NonlinearCount nc = eng.nonlinear_count();
        const long at = eng.steps();
        const double t_switch = eng.time();
        if (nc.total() == 0) {
          const std::string rule = solve_statically(
              "hybrid: transient recorded to t = " + format_g(t_switch) + " s (step " + std::to_string(at) +
              "), the linear law off by at most " + format_g(nc.max_excess / fmag) + " f at any contact that slid, "
              "opened or closed (floor " + format_g(hybrid_floor / fmag) + " f); final state by the ");
          rec.event({"equilibrium", at, t_switch, -1, eng.max_residual_force(), rule, "N"});
          equilibrium = true;
          hybrid_switched = true;
          break;
        }
        std::ostringstream why;
        why << "hybrid: transient recorded to t = " << t_switch << " s, but contacts off by more than "
            << hybrid_floor / fmag << " f opened " << nc.opened << ", slid " << nc.slid << " and closed " << nc.closed
            << " times (contact-evaluations; the linear law off by up to " << nc.max_excess << " N = "
            << nc.max_excess / fmag << " f): the linear solve would miss that; the dynamics go on to equilibrium";
        rec.event({"hybrid_fallback", at, t_switch, -1, static_cast<double>(nc.total()), why.str(), "1"});
        if (!quiet) bar.note(why.str());
      }
      if (fmag == 0.0 || (ke < rs.kinetic_tolerance * loop.max_ke && resid < rs.residual_tolerance * fmag)) {
        std::ostringstream rule;
        rule << "kinetic energy " << ke << " J < " << rs.kinetic_tolerance << " x its maximum (" << loop.max_ke
             << " J) and max residual response force " << resid << " N < " << rs.residual_tolerance << " f";
        rec.event({"equilibrium", s, eng.time(), -1, resid, rule.str(), "N"});
        equilibrium = true;
        break;
      }
      rec.flush_if_due();
      if (s % (every * 50) == 0) {
        char st[160];
        std::snprintf(st, sizeof st, "t=%.3g s KE=%.2e of max, resid=%.2e f", eng.time(),
                      loop.max_ke > 0 ? ke / loop.max_ke : 0.0, fmag > 0 ? resid / fmag : 0.0);
        bar.update(static_cast<double>(s) / max_steps, st);
      }
    }
  } catch (const Interrupted&) {
    status = run_file::status_interrupted;
    const std::string path = rec.finish(eng, status, &loop);
    bar.finish("interrupted; kept " + path + " ('granwave run --resume' continues it)");
    throw;
  }
  if (!equilibrium)
    rec.event({"max_time", eng.steps(), eng.time(), -1, eng.max_residual_force(),
               "run.max_time reached before equilibrium", "N"});
  const std::string path = rec.finish(eng, status);
  bar.finish();
  if (!quiet) {
    double bfx, bfy, tfx, tfy;
    eng.wall_forces(bfx, bfy, tfx, tfy);
    std::printf("steps           %ld (dt = %.4g s, simulated %.4g s)\n", eng.steps(), eng.timestep(), eng.time());
    std::printf("equilibrium     %s\n", hybrid_switched ? (linear ? "by the static solve after the linear transient"
                                                                  : "by the static solve after the transient (hybrid)")
                                        : equilibrium   ? "reached"
                                                        : "NOT reached (run.max_time)");
    if (hybrid_switched) print_static();
    std::printf("point force     %.4g N on grain %d (f/<f> = %.3g)\n", fmag, user_grain(grain), rs.force_amplitude);
    std::printf("wall forces     bottom %.6g N, top %.6g N (y, received by the walls); |sum - f_y| = %.3g f\n", bfy, tfy,
                fmag > 0 ? std::abs(bfy + tfy - pf.fy) / fmag : 0.0);
    int nA = 0;
    for (const auto& e : rec.events()) nA += e.kind == "A";
    std::printf("events          %zu (%d A peaks)\n", rec.events().size(), nA);
    std::printf("wrote           %s and %s/events.jsonl\n", path.c_str(), dir.c_str());
  }
  return path;
}

void register_run(CLI::App& app) {
  auto opts = std::make_shared<CommonOptions>();
  auto packing = std::make_shared<std::string>();
  auto flags = std::make_shared<RunFlags>();
  auto* cmd = app.add_subcommand(
      "run",
      "Apply the point force (run.force_amplitude x <f>, default 1e-6, downward on the grain nearest the centre) "
      "to a prepared packing with friction run.friction, and record the transient until equilibrium: probe "
      "series of the response stress [N/m], snapshots, events (A, B, A', B', equilibrium) and the final static "
      "response into <out>/run.h5 and events.jsonl.");
  cmd->add_option("scene", opts->input, "scene file (TOML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--packing", *packing, "packing.h5 or packing.csv (default <out>/packing.h5)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--resume", flags->resume,
                "continue an interrupted run from <out>/run.interrupted.h5 or <out>/run.checkpoint.h5 (the later "
                "one; written every run.checkpoint_every s of wall time); same scene, packing and threads give the "
                "bits of the uninterrupted run");
  cmd->add_flag("--allow-material-change", flags->allow_material_change,
                "run a packing.h5 prepared with another material with the scene's (G, nu; masses rescaled to its "
                "density); refused otherwise");
  auto target = std::make_shared<TargetOptions>();
  add_target_options(cmd, *target);
  add_common_options(cmd, *opts);
  cmd->callback([opts, packing, flags, target] {
    std::vector<std::string> sets = opts->sets;
    if (target->error > 0.0) {
      const auto choice = choose_for_target(*target, opts->input, opts->sets, false, opts->quiet, flags->attributes);
      sets.insert(sets.begin(), choice.sets.begin(), choice.sets.end());
    }
    Scene scene = load_scene(opts->input, sets);
    apply_threads(*opts, scene);
    const std::string dir = output_dir(*opts, scene, "run");
    const std::string pk = packing->empty() ? dir + "/packing.h5" : *packing;
    if (!std::filesystem::exists(pk))
      throw InputError(pk + ": no packing; run 'granwave prepare " + opts->input + "' first or pass --packing");
    stage_run(scene, pk, dir, opts->quiet, *flags);
  });
}

}  // namespace granwave::cli
