// The pipeline's stages as library functions: prepare (a jammed packing -> packing.h5) and run
// (the point force's transient -> run.h5), each in pieces named by what they do.
#include "run/stages.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "core/process.h"
#include "core/errors.h"
#include "core/interrupt.h"
#include "io/folder_lock.h"
#include "io/granwave_file.h"
#include "io/lammps.h"
#include "io/packing_io.h"
#include "io/result_set.h"
#include "io/run_file.h"
#include "probes/recorder.h"
#include "run/modes_stage.h"
#include "run/run_observers.h"
#include "run/shown.h"
#include "sim/prepare.h"
#include "sim/response.h"

namespace granwave {

EngineOptions engine_options(const RunSpec& rs) {
  EngineOptions opt;
  opt.friction = rs.friction > 0.0;
  opt.dt = rs.timestep;
  opt.dt_safety = rs.dt_safety;
  opt.damping = rs.damping;
  opt.damping_rot = rs.damping_rot;
  opt.normal_dashpot = rs.normal_dashpot;
  return opt;
}

namespace {

// ---- prepare ----

void print_stats(const Shown& show, const PackingStats& s, std::size_t n, int walls, const Box& box) {
  show.print("grains          %zu (%d frozen in walls)\n", n, walls);
  show.print("box             %.6g m x %.6g m (%s in y)\n", box.lx, box.ly, box.periodic_y ? "periodic" : "walls");
  // A prepared packing's pressure is that of its periodic cell before the walls froze (the target);
  // an imported one (no preparation time) is measured on its grains, where the frozen walls' own
  // pairs do not count, so it reads below the pressure it was prepared at.
  if (s.wall_seconds > 0)
    show.print("pressure        %.6g N/m\n", s.pressure);
  else
    show.print("pressure        %.6g N/m of the grains as read (virial without the wall-wall pairs; not the "
               "pressure they were prepared at)\n", s.pressure);
  show.print("packing frac.   phi = %.4f\n", s.phi);
  show.print("coordination    Z = %.3f excluding %d rattlers (all mobile grains: %.3f)\n", s.z, s.rattlers, s.z_all);
  show.print("contacts        %d, mean normal force <f> = %.6g N\n", s.contacts, s.mean_force);
  show.print("residual force  max %.3g N = %.3g <f>\n", s.max_residual, s.max_residual_rel);
  if (s.friction > 0.0)
    show.print("friction        mu_prep = %.4g: torque residual max %.3g <f> R, %.1f %% of the contacts at the "
               "Coulomb cap\n", s.friction, s.max_torque_residual_rel, 100.0 * s.sliding_fraction);
  if (s.wall_seconds > 0) {
    show.print("wall time       %.1f s (%d servo iterations)\n", s.wall_seconds, s.outer_iterations);
    show.print("phases          gas %.2f s, compress %.2f s, servo %.2f s, newton %.2f s\n", s.gas_seconds,
               s.compress_seconds, s.servo_seconds, s.newton_seconds);
    show.print("work            compress %d FIRE steps, servo %d FIRE steps, newton %d iterations\n",
               s.compress_fire_steps, s.servo_fire_steps, s.newton_iterations);
  }
}

Packing make_packing(const Scene& scene, const PrepareFlags& flags, const Shown& show) {
  const std::string& from = flags.from;
  if (!from.empty()) {
    // A LAMMPS data file carries its own density; G and nu are the scene's (checked below).
    Packing pk = std::filesystem::path(from).extension() == ".data" ? io::read_lammps_data(from, scene.material)
                                                                     : read_packing(from, scene.material.density);
    check_packing_material(pk, scene.material, from, flags.allow_material_change);
    check_memory(run_memory_bytes(static_cast<double>(pk.grains.size())), "importing " + from);
    pk.stats = measure_packing(pk.grains, pk.box, scene.material, scene.packing.rattler_min_contacts, &pk.rattler);
    // `run` needs <f> for its force and a mobile grain to apply it to: refused here, not there.
    if (!(pk.stats.mean_force > 0.0))
      throw InputError(from + ": " + std::to_string(pk.grains.size()) +
                       " grain(s) with no force-bearing contact (<f> = 0 N): not a jammed packing, no force scale");
    return pk;
  }
  PackingSpec spec = scene.packing;
  spec.seed = scene.seed;
  Packing pk = prepare_packing(spec, scene.material, [&](const std::string& stage, double f, const std::string& status) {
    if (stage != "gas") show.note(stage + ": " + status);
    show.update(stage == "servo" ? f : 0.0, stage);
  });
  show.finish();
  std::size_t mobile = 0;
  for (auto w : pk.grains.is_wall) mobile += !w;
  if (mobile == 0)
    throw InputError("key 'packing.wall_thickness': the walls froze all " + std::to_string(pk.grains.size()) +
                     " grains of the packing (box " + std::to_string(pk.box.ly) + " m high); thinner walls leave "
                     "mobile grains between them");
  return pk;
}

std::string write_prepared(const Scene& scene, const Packing& pk, const std::string& dir, bool csv, const Shown& show) {
  Provenance prov{scene.name, resolved_scene_toml(scene), scene.seed, command_line()};
  const std::string path = dir + "/packing.h5";
  double r_mean = 0.0;  // [m]
  for (double r : pk.grains.radius) r_mean += r / static_cast<double>(pk.grains.size());
  const double w_r = overlap_ratio(pk.stats.mean_force, r_mean, scene.material);
  if (w_r > hertz_warn_overlap) {
    char line[300];
    std::snprintf(line, sizeof line,
                  "%s: <f> = %.4g N is a half overlap w/R = %.2g, past %.2g where Hertz's small-strain law holds "
                  "(phi = %.3f)",
                  path.c_str(), pk.stats.mean_force, w_r, hertz_warn_overlap, pk.stats.phi);
    warn(line);
  }
  // packing.h5 and its CSV are one result set: both replace earlier ones together, or neither does.
  io::ResultSet set(dir);
  write_packing_h5(set.stage(path), pk, scene.material, prov);
  if (csv) write_packing_csv(set.stage(dir + "/packing.csv"), pk);
  set.commit();
  if (!show.quiet()) {
    int walls = 0;
    for (auto w : pk.grains.is_wall) walls += w;
    print_stats(show, pk.stats, pk.grains.size(), walls, pk.box);
    show.print("wrote           %s%s\n", path.c_str(), csv ? (" and " + dir + "/packing.csv").c_str() : "");
  }
  return path;
}

// ---- run: the packing, the engine, the force and the recorder ----

/// The packing as the run takes it: in the run's order, measured once as it is (walls frozen).
struct RunPacking {
  Packing pk;
  /// The file's index of each grain of the run, for the grain numbers the user gives and reads
  /// (run.force_grain, messages, every grain-indexed output); empty: the file is in the run's order.
  std::vector<int> user;
  PackingStats stats;               // ⟨f⟩ for the force
  std::vector<std::uint8_t> loose;  // grains that cannot take the force
  double start_overlap = 0.0;       // half overlap w/R at ⟨f⟩ [1]
  double mean_radius = 0.0;         // [m] of the packing's grains (a CSV's need not be the scene's)
  int user_grain(int g) const { return user.empty() || g < 0 ? g : user[g]; }
};

/// The run works on the grains in rows of the box (spatial_order: granwave prepare's order), so
/// neighbours have nearby indices and each thread its own band; an imported packing in any other
/// order is sorted here, before anything is measured, so it runs the same bits as the sorted
/// file. Returns the file's index of each grain of the run (empty: the file's order is the run's).
std::vector<int> sort_into_run_order(Packing& pk) {
  std::vector<int> user;  // empty: the file is in the run's order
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
  return user;
}

RunPacking read_run_packing(const Scene& scene, const std::string& packing_path, const RunFlags& flags) {
  RunPacking rp;
  Packing& pk = rp.pk;
  pk = read_packing(packing_path, scene.material.density);
  check_packing_material(pk, scene.material, packing_path, flags.allow_material_change);
  rp.user = sort_into_run_order(pk);
  check_memory(run_memory_bytes(static_cast<double>(pk.grains.size())),
               "running " + std::to_string(pk.grains.size()) + " grains of " + packing_path);
  // One measurement of the packing as it is (walls frozen): ⟨f⟩ for the force, and the rattlers
  // when the file does not carry them (CSV imports).
  std::vector<std::uint8_t> rattler;
  rp.stats = measure_packing(pk.grains, pk.box, scene.material, scene.packing.rattler_min_contacts, &rattler);
  if (pk.rattler.size() != pk.grains.size()) pk.rattler = rattler;
  if (!(rp.stats.mean_force > 0.0))
    throw InputError(packing_path + ": no force-bearing contact (<f> = 0 N): not a jammed packing, no force scale");
  // Grains that cannot take the force: rattlers, and (when rattler_min_contacts is 0) grains
  // without any force-bearing contact, whose equilibrium under f does not exist.
  rp.loose = pk.rattler;
  if (scene.packing.rattler_min_contacts < 1) measure_packing(pk.grains, pk.box, scene.material, 1, &rp.loose);
  for (double r : pk.grains.radius) rp.mean_radius += r / static_cast<double>(pk.grains.size());
  rp.start_overlap = overlap_ratio(rp.stats.mean_force, rp.mean_radius, scene.material);
  if (rp.start_overlap > hertz_warn_overlap) {
    std::ostringstream w;
    w << packing_path << ": <f> = " << rp.stats.mean_force << " N is a half overlap w/R = " << rp.start_overlap
      << ", past " << hertz_warn_overlap << " where Hertz's small-strain law holds";
    warn(w.str());
  }
  return rp;
}

/// Past 2/omega_max velocity Verlet amplifies the stiffest mode every step: the run either blows
/// up or, at a timestep far past it, flies apart between samples and "completes" with a wrong
/// answer. Refused before any step, with the bound.
void check_timestep(const RunSpec& rs, const ResponseEngine& eng) {
  if (!(rs.timestep > 0.0)) return;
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

/// A frictional preparation: the reference is in equilibrium with its springs, which the run
/// takes up (dynamic: the springs' change from them; static: the sticking stiffness about the
/// reference, a contact at the Coulomb cap counted among those the full law would slide).
void take_reference_springs(const Packing& pk, const std::string& packing_path, const RunSpec& rs,
                            const EngineOptions& opt, ResponseEngine& eng) {
  if (pk.springs.empty()) return;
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

/// The grain of the point force, in the run's order: run.force_grain, or the mobile grain
/// nearest the centre; one that can hold a force.
int force_grain(const RunSpec& rs, const RunPacking& rp) {
  const Packing& pk = rp.pk;
  const std::vector<int>& user = rp.user;
  const int n_grains = static_cast<int>(pk.grains.size());
  if (rs.force_grain >= n_grains)
    throw InputError("key 'run.force_grain': grain " + std::to_string(rs.force_grain) +
                     " is not a grain of the packing (" + std::to_string(n_grains) + " grains)");
  int grain = rs.force_grain;  // in the run's order
  if (grain >= 0 && !user.empty()) grain = static_cast<int>(std::find(user.begin(), user.end(), grain) - user.begin());
  if (grain < 0) grain = central_grain(pk.grains, pk.box, rp.loose);
  if (grain < 0) throw InputError("the packing has no mobile grain to apply the force to");
  if (pk.grains.is_wall[grain])
    throw InputError("key 'run.force_grain': grain " + std::to_string(rp.user_grain(grain)) +
                     " is not a mobile grain of the packing (" + std::to_string(n_grains) + " grains)");
  if (rp.loose[grain])
    throw InputError("key 'run.force_grain': grain " + std::to_string(rp.user_grain(grain)) +
                     " is a rattler (fewer than packing.rattler_min_contacts force-bearing contacts, or none): it "
                     "cannot hold a force, so the run could never reach equilibrium; choose another grain or -1");
  return grain;
}

/// The step count must be a number the loop can hold, and one a run can finish.
void check_step_count(const RunSpec& rs, const ResponseEngine& eng, std::size_t n_grains) {
  const double steps = std::ceil(rs.max_time / eng.timestep());
  const double grain_steps = steps * static_cast<double>(n_grains);
  if (!(grain_steps <= 1e16)) {
    std::ostringstream o;
    o << "key 'run.max_time': " << rs.max_time << " s is " << steps << " steps of dt = " << eng.timestep()
      << " s for " << n_grains << " grains, more than the 1e16 grain-steps a run may take (decades at 1e7 "
      << "grain-steps per second); lower it";
    throw InputError(o.str());
  }
}

/// Cells centred on the perturbed grain; probes in units of l from it, each with what its online
/// event detector needs to know.
RecorderSetup recorder_setup(const Scene& scene, const RunPacking& rp, int grain, const PointForce& pf, double fmag) {
  const Packing& pk = rp.pk;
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
  setup.user_index = rp.user;
  return setup;
}

/// probes.wave_every > 0: the wave field's bins (probes.wave_bins, else default_wave_bins), the
/// rattlers it leaves out, and the damping and moduli it is stored with (the packing's stiffness,
/// as `granwave modes` computes it). InputError naming probes.wave_bins past L_x / the smallest
/// radius: bins narrower than that leave most cells of a row without a grain.
void wave_setup(const Scene& scene, RunPacking& rp, RecorderSetup& setup) {
  if (scene.probes.wave_every <= 0) return;
  Packing& pk = rp.pk;
  const double r_min = *std::min_element(pk.grains.radius.begin(), pk.grains.radius.end());  // [m]
  const int bins = scene.probes.wave_bins;
  if (bins > pk.box.lx / r_min) {
    std::ostringstream o;
    o << "key 'probes.wave_bins': " << bins << " bins along L_x = " << pk.box.lx << " m are narrower than the "
      << "smallest grain radius " << r_min << " m; use at most " << static_cast<long>(pk.box.lx / r_min)
      << ", or 0 for one bin per mean grain diameter";
    throw InputError(o.str());
  }
  setup.wave_bins = bins > 0 ? bins : probes::default_wave_bins(pk.grains, pk.box.lx);
  const StiffnessModuli q = packing_stiffness(scene, pk).moduli;
  setup.rattler = pk.rattler;
  io::WaveFieldLayout& m = setup.wave_medium;
  m.damping = scene.run.damping;
  m.bulk = q.bulk;
  m.shear = q.shear;
  m.density = q.density;
  m.c_l = q.c_l;
  m.c_t = q.c_t;
}

// ---- the source: the point force, or a row of grains, as a step or a pulse ----

/// The scene asks for the point force as a step: the engine's point force, whose bits the runs of
/// every earlier scene have.
bool default_source(const RunSpec& rs) { return rs.source == "point" && rs.source_pulse == "step"; }

/// The external load of run.source: the point force `pf` alone, or on every mobile grain that can
/// take a force (no wall grain, no rattler) with |y − y_row| < l/2, y_row = y of the force grain +
/// run.source_row · l, the force pf times cos(2π m (x − x_force)/L_x) (m = run.source_mode, 1 for
/// m = 0). Throws InputError naming run.source_row when the row holds no such grain.
ExternalLoad source_load(const Scene& scene, const RunPacking& rp, const PointForce& pf) {
  const RunSpec& rs = scene.run;
  ExternalLoad load;
  if (rs.source == "point") {
    load.grain = {pf.grain};
    load.fx = {pf.fx};
    load.fy = {pf.fy};
    return load;
  }
  const Grains& g = rp.pk.grains;
  const double l = scene.probes.cell;                                 // [m]
  const double y_row = g.y[pf.grain] + rs.source_row * l, x_c = g.x[pf.grain];  // [m]
  const double k = 2.0 * M_PI * rs.source_mode / rp.pk.box.lx;       // [1/m]
  for (std::size_t a = 0; a < g.size(); ++a) {
    if (g.is_wall[a] || (a < rp.loose.size() && rp.loose[a]) || !(std::abs(g.y[a] - y_row) < 0.5 * l)) continue;
    const double profile = rs.source_mode == 0 ? 1.0 : std::cos(k * (g.x[a] - x_c));  // [1]
    load.grain.push_back(static_cast<int>(a));
    load.fx.push_back(pf.fx * profile);
    load.fy.push_back(pf.fy * profile);
  }
  if (load.grain.empty()) {
    std::ostringstream o;
    o << "key 'run.source_row': the row at y = " << y_row << " m (the force grain's y + " << rs.source_row
      << " l, l = " << l << " m, band +- l/2) holds no mobile grain that can take a force (box height "
      << rp.pk.box.ly << " m); choose another row";
    throw InputError(o.str());
  }
  return load;
}

/// The applied force's y component summed over the load at time t [N].
double applied_fy(const ExternalLoad& load, const Pulse& pulse, double t) {
  double fy = 0.0;
  for (double f : load.fy) fy += f;
  return fy * pulse.at(t);
}

// ---- run: the static solve or the transient, and the summary ----

/// A run once its engine and recorder are built: what the static and the transient paths share.
struct Run {
  const Scene& scene;
  const RunPacking& rp;
  ResponseEngine& eng;
  RunRecorder& rec;
  StaticResponse& statics;
  const PointForce& pf;
  const ExternalLoad& load;    // of run.source (the point force alone by default)
  const Pulse& pulse;          // of run.source_pulse
  double fmag;                 // the point force [N]
  int grain;                   // of the force, in the run's order
  const RecorderSetup& setup;  // the probes, the grid, the wave field
  double e_scale;              // f²/k for the stability check [J]
  const Shown& show;
};

void print_static(const Run& r) {
  const StaticResponse& s = r.statics;
  const StaticTiming& parts = s.cpu_parts();
  const ResponseEngine::LinearValidity& lv = s.validity();
  r.show.print("static solve    %.3g s (%s; CPU s: network %.3g, assembly %.3g, ordering %.3g, factorisation %.3g, "
               "solve %.3g, refinement %.3g)\n",
               s.wall_seconds(), s.solver_name(), parts.network, parts.assemble, parts.order, parts.factor, parts.solve,
               parts.refine);
  if (lv.opened + lv.sliding + lv.closed > 0)
    r.show.print("linear regime   at f = %.3g N the full law would open %d, slide %d and close %d of the %d contacts; "
                 "the linear response ignores that (run.method = \"dynamic\" does not)\n",
                 r.fmag, lv.opened, lv.sliding, lv.closed, r.rp.stats.contacts);
}

void print_wall_forces(const Run& r) {
  double bfx, bfy, tfx, tfy;
  r.eng.wall_forces(bfx, bfy, tfx, tfy);
  const double fy = default_source(r.scene.run) ? r.pf.fy : applied_fy(r.load, r.pulse, r.eng.time());  // [N]
  r.show.print("wall forces     bottom %.6g N, top %.6g N (y, received by the walls); |sum - f_y| = %.3g f\n", bfy, tfy,
               r.fmag > 0 ? std::abs(bfy + tfy - fy) / r.fmag : 0.0);
}

/// The files of a complete run as RunRecorder::finish writes them: `path` (run.h5), the run.xdmf
/// that points into it and events.jsonl.
void print_wrote(const Shown& show, const std::string& path) {
  const std::string dir = std::filesystem::path(path).parent_path().string();
  show.print("wrote           %s, %s/run.xdmf and %s/events.jsonl\n", path.c_str(), dir.c_str(), dir.c_str());
}

/// run.method = "static": the final state by the solve, no transient.
std::string run_static(const Run& r) {
  RunRecorder& rec = r.rec;
  ResponseEngine& eng = r.eng;
  const std::string rule = r.statics.load("");
  rec.sample(eng);
  rec.event({"equilibrium", 0, 0.0, -1, eng.max_residual_force(), rule, "N"});
  const std::string path = rec.finish(eng, run_file::status_complete);
  if (!r.show.quiet()) {
    print_static(r);
    print_wall_forces(r);
    print_wrote(r.show, path);
  }
  return path;
}

/// --resume: the state of the run's resume file, recorded with the same keys that shape the run.
void resume_run(const Run& r, const std::string& dir, LoopState& loop) {
  ResponseEngine& eng = r.eng;
  const std::string from = RunRecorder::resume_source(dir);
  {
    // Only the keys that shape the run must match: render.*, analysis.*, threads (resume
    // notes another count), name and run.checkpoint_every do not change its bits.
    const auto stored_scene = io::read_provenance(from).scene_text;
    if (!stored_scene) throw InputError(from + ": holds no scene attribute to compare the resumed run with");
    const std::string& stored = *stored_scene;
    const auto diff = scene_differences(parse_scene(stored, from + " (scene attribute)"), r.scene,
                                        {"render", "analysis", "threads", "name", "run.checkpoint_every"});
    if (!diff.empty()) {
      std::string list;
      for (const auto& d : diff) list += (list.empty() ? "" : "; ") + d;
      throw InputError(from + ": was recorded with another resolved scene: " + list +
                       "; resume needs the same values of the keys that shape the run");
    }
  }
  r.rec.resume(from, eng, loop);
  r.show.print("resuming       %s at step %ld (t = %.4g s)\n", from.c_str(), eng.steps(), eng.time());
}

void print_transient(const Run& r, const RunEnd& end, const std::string& path) {
  const ResponseEngine& eng = r.eng;
  const bool linear = r.scene.run.method == RunMethod::linear;
  r.show.print("steps           %ld (dt = %.4g s, simulated %.4g s)\n", eng.steps(), eng.timestep(), eng.time());
  r.show.print("equilibrium     %s\n", end.switched ? (linear ? "by the static solve after the linear transient"
                                                              : "by the static solve after the transient (hybrid)")
                                       : end.equilibrium ? "reached"
                                                         : "NOT reached (run.max_time)");
  if (end.switched) print_static(r);
  if (r.scene.run.source == "row")
    r.show.print("row source      %.4g N x cos(2 pi %d (x - x_force) / L_x) on each of %zu grains (f/<f> = %.3g)\n",
                 r.fmag, r.scene.run.source_mode, r.load.grain.size(), r.scene.run.force_amplitude);
  else
    r.show.print("point force     %.4g N on grain %d (f/<f> = %.3g)\n", r.fmag, r.rp.user_grain(r.grain),
                 r.scene.run.force_amplitude);
  if (!r.pulse.step())
    r.show.print("pulse           Ricker, centre frequency %.4g Hz (peak at t = %.4g s)\n", r.pulse.ricker_frequency,
                 1.5 / r.pulse.ricker_frequency);
  print_wall_forces(r);
  if (const int k = r.scene.probes.wave_every; k > 0) {
    const io::WaveFieldLayout& m = r.setup.wave_medium;
    r.show.print("wave field      %d bins x %d bands of l every %d steps to t = %.4g s (/wavefield); packing c_l = %.4g "
                 "m/s, c_t = %.4g m/s\n", r.setup.wave_bins, r.setup.grid.ny, k, r.scene.probes.wave_until, m.c_l, m.c_t);
  }
  int nA = 0;
  for (const auto& e : r.rec.events()) nA += e.kind == "A";
  r.show.print("events          %zu (%d A peaks)\n", r.rec.events().size(), nA);
  print_wrote(r.show, path);
}

/// The observers of the transient on `run_loop`, in the order they look at a step.
void add_observers(RunLoop& run_loop, const Run& r, LoopState& loop, Sample& sample, RunEnd& end, long max_steps,
                   double hybrid_floor) {
  const RunSpec& rs = r.scene.run;
  RunRecorder& rec = r.rec;
  ResponseEngine& eng = r.eng;
  const Shown& show = r.show;
  const int every = r.scene.probes.every;
  run_loop.add(WallClock(rs.checkpoint_every), [&rec, &eng, &loop] { rec.checkpoint(eng, loop); });
  // The field snapshots and the wave field: every k-th step (k > 0) up to a time.
  const auto record = [&](int k, double until, void (RunRecorder::*what)(const ResponseEngine&)) {
    if (k > 0)
      run_loop.add(Periodic(k, until), [&rec, &eng, what](long) {
        (rec.*what)(eng);
        return Verdict::go_on;
      });
  };
  record(r.scene.probes.snapshot_every, r.scene.probes.snapshot_until, &RunRecorder::snapshot);
  record(r.scene.probes.wave_every, r.scene.probes.wave_until, &RunRecorder::wave_sample);
  run_loop.add(Periodic(every), RecordSample(rec, eng, loop, sample));
  run_loop.add(Periodic(every), StabilityCheck(rs, {r.fmag, r.e_scale, r.rp.start_overlap}, rec, eng, loop, sample,
                                               [&show] { show.finish(); }));
  const SwitchContext c{rs, r.fmag, r.statics, eng, rec, loop, sample, end};
  if (rs.method == RunMethod::linear) run_loop.add(Periodic(every), LinearSwitch(c));
  if (rs.method == RunMethod::hybrid)
    run_loop.add(Periodic(every), HybridSwitch(c, hybrid_floor, [&show](const std::string& why) { show.note(why); }));
  run_loop.add(Periodic(every), EquilibriumCheck(rs, r.fmag, rec, eng, loop, sample, end));
  run_loop.add(Periodic(every), [&rec](long) {
    rec.flush_if_due();
    return Verdict::go_on;
  });
  const double fmag = r.fmag;
  run_loop.add(Periodic(every * 50L), [&show, &eng, &loop, &sample, fmag, max_steps](long s) {
    char st[160];
    std::snprintf(st, sizeof st, "t=%.3g s KE=%.2e of max, resid=%.2e f", eng.time(),
                  loop.max_ke > 0 ? sample.ke / loop.max_ke : 0.0, fmag > 0 ? sample.resid / fmag : 0.0);
    show.update(static_cast<double>(s) / max_steps, st);
    return Verdict::go_on;
  });
}

/// The transient (dynamic, hybrid, linear) until equilibrium, a switch to the static solve or
/// run.max_time; an interrupted run keeps its state for --resume.
std::string run_transient(const Run& r, const RunFlags& flags, const std::string& dir) {
  const RunSpec& rs = r.scene.run;
  RunRecorder& rec = r.rec;
  ResponseEngine& eng = r.eng;
  const double fmag = r.fmag;
  const bool linear = rs.method == RunMethod::linear, hybrid = rs.method == RunMethod::hybrid;
  if (linear) r.statics.start_linear();
  if (hybrid && rs.record_time <= 0.0 && r.setup.probe_cells.empty())
    throw InputError("key 'run.method': \"hybrid\" with run.record_time = 0 waits for every probe's B' event, but "
                     "probes.positions is empty; set run.record_time [s]");
  // Hybrid: the final state may come from the linear solve when the linear law was off by less
  // than a floor at every contact that opened, slid or closed in the transient. One contact force
  // off by δF moves the stress of a cell of side l by at most δF·2R/l², against a peak of ~f/l
  // near the force: δF = 1e-4 f is ≤ 1e-4 of the peak. The reference's near-zero contacts carry
  // forces known only to its largest residual r (1e-10 <f> = 1e-4 f at the default f): an error
  // within 10 r of it is the reference's own uncertainty, which the dynamics do not resolve either.
  const double hybrid_floor = std::max(1e-4 * fmag, 10.0 * r.rp.stats.max_residual);  // [N]
  if (hybrid) eng.set_nonlinear_floor(hybrid_floor);  // the dynamic method counts nothing (~5 % of a pair loop)
  LoopState loop;
  if (flags.resume)
    resume_run(r, dir, loop);
  else
    rec.sample(eng);

  const long max_steps = static_cast<long>(std::ceil(rs.max_time / eng.timestep()));
  r.show.note(
      [&] {
        char line[200];
        std::snprintf(line, sizeof line, "dt = %.4g s, up to %ld steps (%.4g s), f = %.4g N", eng.timestep(),
                      max_steps, rs.max_time, fmag);
        return std::string(line);
      }());
  RunEnd end;
  Sample sample;
  RunLoop run_loop(eng, max_steps, flags.test_interrupt);
  add_observers(run_loop, r, loop, sample, end, max_steps, hybrid_floor);
  try {
    run_loop.run();
  } catch (const Interrupted&) {
    const std::string path = rec.finish(eng, run_file::status_interrupted, &loop);
    r.show.finish("interrupted; kept " + path + " ('granwave run --resume' continues it)");
    throw;
  }
  if (!end.equilibrium)
    rec.event({"max_time", eng.steps(), eng.time(), -1, eng.max_residual_force(),
               "run.max_time reached before equilibrium", "N"});
  const std::string path = rec.finish(eng, run_file::status_complete);
  {
    // The bar counts steps against run.max_time, and equilibrium or the switch to the static
    // solve usually ends the run well before: the run is done, so is the bar.
    char st[160];
    std::snprintf(st, sizeof st, "t=%.3g s: %s", eng.time(),
                  end.switched ? "switched to the static solve" : end.equilibrium ? "equilibrium" : "run.max_time");
    r.show.update(1.0, st);
  }
  r.show.finish();
  if (!r.show.quiet()) print_transient(r, end, path);
  return path;
}

}  // namespace

std::string stage_prepare(const Scene& scene, const std::string& dir, bool quiet, const PrepareFlags& flags,
                          const StageOutput& output) {
  const io::FolderLock lock(dir, "prepare");  // the command's own, if it took it
  const Shown show(output, quiet);
  return write_prepared(scene, make_packing(scene, flags, show), dir, flags.csv, show);
}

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

std::string stage_run(const Scene& scene, const std::string& packing_path, const std::string& dir, bool quiet,
                      const RunFlags& flags, const StageOutput& output) {
  const io::FolderLock lock(dir, "run");  // before anything is read: the command's own, if it took it
  RunPacking rp = read_run_packing(scene, packing_path, flags);
  Packing& pk = rp.pk;
  const RunSpec& rs = scene.run;
  Material mat = scene.material;
  mat.friction = rs.friction;
  const EngineOptions opt = engine_options(rs);
  ResponseEngine eng(pk.grains, pk.box, mat, opt);
  check_timestep(rs, eng);
  take_reference_springs(pk, packing_path, rs, opt, eng);

  // The point force, f = amplitude × ⟨f⟩ of the reference.
  const double mean_f = rp.stats.mean_force;
  const int grain = force_grain(rs, rp);
  if (rs.method != RunMethod::static_solve) check_step_count(rs, eng, pk.grains.size());
  const double fmag = rs.force_amplitude * mean_f;
  const double ang = rs.force_angle * M_PI / 180.0;
  PointForce pf{grain, fmag * std::cos(ang), fmag * std::sin(ang)};
  const ExternalLoad load = source_load(scene, rp, pf);
  const Pulse pulse{rs.source_pulse == "ricker" ? rs.source_frequency : 0.0};
  if (flags.resume && !pulse.step())
    throw InputError("--resume: run.source_pulse = \"ricker\" is not resumable (the pulse's work integral for the "
                     "stability check is not in the resume file); run it again");

  RecorderSetup setup = recorder_setup(scene, rp, grain, pf, fmag);
  wave_setup(scene, rp, setup);
  Provenance prov{scene.name, resolved_scene_toml(scene), scene.seed, command_line()};
  RunRecorder rec(dir, prov, eng, setup,
                  {{"force_grain", rp.user_grain(grain)}, {"force_x_N", pf.fx}, {"force_y_N", pf.fy}, {"mean_force_N", mean_f},
                   {"timestep_s", eng.timestep()}, {"friction", rs.friction}, {"damping_per_s", rs.damping},
                   {"force_amplitude", rs.force_amplitude}});
  for (const auto& [name, value] : flags.attributes) rec.attribute(name, value);
  rec.attribute("source", rs.source);
  rec.attribute("source_row_l", rs.source_row);
  rec.attribute("source_mode", static_cast<double>(rs.source_mode));
  rec.attribute("source_pulse", rs.source_pulse);
  rec.attribute("source_frequency_Hz", rs.source_frequency);
  rec.attribute("source_grains", static_cast<double>(load.grain.size()));

  // Energy scale f²/k for the stability check, k the Hertz stiffness at the mean contact force.
  const double r_mean = rp.mean_radius;  // the packing's own radii, not the scene's
  const double w_typ = eng.law().half_overlap_at(mean_f, r_mean, r_mean);
  const double kmean = eng.law().normal_stiffness_r(w_typ, effective_radius(r_mean, r_mean));
  const double e_scale = fmag * fmag / kmean;  // [J]
  if (default_source(rs))
    eng.set_point_force(pf);
  else
    eng.set_external_load(load, pulse);
  eng.compute_forces();
  std::ostringstream what;  // 6 significant digits: std::to_string would print 1e-7 N as 0.000000
  if (rs.source == "row")
    what << "row source: " << fmag << " N (f/<f> = " << rs.force_amplitude << ") x cos(2 pi " << rs.source_mode
         << " (x - x_force) / L_x) at angle " << rs.force_angle << " deg on each of " << load.grain.size()
         << " grains of the row " << rs.source_row << " l above grain " << rp.user_grain(grain);
  else
    what << "point force of " << fmag << " N (f/<f> = " << rs.force_amplitude << ") at angle " << rs.force_angle
         << " deg on grain " << rp.user_grain(grain);
  if (!pulse.step()) what << ", times a Ricker pulse of centre frequency " << rs.source_frequency << " Hz";
  rec.event({"perturb", 0, 0.0, -1, fmag, what.str(), "N"});
  if (flags.resume && rs.method == RunMethod::static_solve)
    throw InputError("--resume: run.method = \"static\" has no transient to resume; run it again");
  if (flags.resume && rs.method == RunMethod::linear)
    throw InputError("--resume: run.method = \"linear\" is not resumable (its transient is cheap); run it again");
  StaticResponse statics(pk, rs, load, fmag, eng, rec);
  const Shown show(output, quiet);
  const Run r{scene, rp, eng, rec, statics, pf, load, pulse, fmag, grain, setup, e_scale, show};
  return rs.method == RunMethod::static_solve ? run_static(r) : run_transient(r, flags, dir);
}

}  // namespace granwave
