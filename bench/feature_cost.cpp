/// The cost of each optional piece of a run (issue 9 item 8): the same transient (same packing,
/// point force, dt, damping and number of steps) with one piece changed at a time, against a
/// baseline. It drives the run's own loop (run/run_loop.h, which `granwave run` drives too), with
/// observers that do the recorder's work (probes/recorder.cpp) piece by piece, so event detection
/// is told apart from probe sampling and the final whole-field output from the snapshots, which
/// no scene key separates (and no user needs to: they are measured here, not switched off in runs).
///
///   baseline     the scene's physics (μ_f = run.friction, so rotation too; no dashpot) and the
///                run loop's own checks every probes.every steps (kinetic energy, work, largest
///                overlap, largest residual force), nothing recorded
///   friction     μ_f = 0: no tangential springs and no rotation (the difference is their cost)
///   dashpot      run.normal_dashpot = 0.1 of critical (or the scene's value if set)
///   probes       the probe sample every probes.every steps and its rows (time, step, kinetic
///                energy, σ at each probe) appended to an HDF5 file, as the recorder does
///   events       the same plus the online event detectors fed every sample
///   snapshots    the whole field every probes.snapshot_every steps (default 40) while
///                t <= probes.snapshot_until, appended to an HDF5 file
///   output       once at the end: the final field, u, per-contact changes written (timed apart)
///
/// Rotation cannot be separated from friction: without friction no tangential force acts, so no
/// torque and ω stays zero (rotation costs nothing to integrate and changes nothing); with
/// friction the tangential force depends on the rolling of the contact points, so a
/// frictional model without rotation would be another physics (grains that cannot roll).
///
/// Usage: granwave_feature_cost [--scene scenes/default.toml] [--packing P.h5|P.csv]
///                              [--steps K] [--repeat R] [--threads T] [--work DIR]
/// Without --packing the scene's packing is prepared in-process. Every configuration runs once
/// per round, in turn (interleaved), R rounds (default 3); the table has the medians and the load
/// (/proc/loadavg) at the start and the end of every round. bench/feature_cost_callgrind.sh runs it
/// under callgrind for the same table in instructions, which no load changes. Costs are taken from the process's CPU
/// time, which a loaded machine inflates far less than the wall time (printed beside it); with
/// more than one thread it counts every thread, so read the wall column there.
#include <omp.h>
#include <time.h>
#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#else
#define CALLGRIND_ZERO_STATS
#define CALLGRIND_DUMP_STATS_AT(name)
#endif

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "analysis/options.h"
#include "run/run_loop.h"
#include "run/scene.h"
#include "run/stages.h"
#include "io/packing_io.h"
#include "io/run_file.h"
#include "probes/events.h"
#include "probes/response_stress.h"
#include "sim/prepare.h"
#include "sim/response.h"

using namespace granwave;
using clock_type = std::chrono::steady_clock;

namespace {

std::string loadavg() {
  std::ifstream f("/proc/loadavg");
  double a = 0, b = 0, c = 0;
  f >> a >> b >> c;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f %.2f %.2f", a, b, c);
  return buf;
}

struct Config {
  const char* name;
  bool friction = true, dashpot = false, probes = false, events = false, snapshots = false;
};

/// Everything a transient needs that does not change between configurations.
struct Setup {
  Scene scene;
  Packing packing;
  PointForce force;
  double mean_force = 0.0;  // [N]
  probes::CellGrid grid;
  std::vector<probes::Probe> probes;
  std::vector<probes::ResponseContext> contexts;
  probes::EventRules rules;
  long steps = 0;
  std::string work;
};

/// CPU time of the process [s].
double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct Result {
  double seconds = 0.0;         // the transient, CPU time [s]
  double wall = 0.0;            // the transient, wall time [s]
  double output_seconds = 0.0;  // the final whole-field output, CPU time [s]
  long samples = 0, snapshots = 0, walked = 0;
};

Result run_once(const Setup& s, const Config& c) {
  const RunSpec& rs = s.scene.run;
  Material mat = s.scene.material;
  mat.friction = c.friction ? rs.friction : 0.0;
  EngineOptions opt = engine_options(rs);  // the run's, but for the configuration's friction and dashpot
  opt.friction = mat.friction > 0.0;
  opt.normal_dashpot = c.dashpot ? (rs.normal_dashpot > 0.0 ? rs.normal_dashpot : 0.1) : 0.0;
  ResponseEngine e(s.packing.grains, s.packing.box, mat, opt);
  const bool observe = c.probes || c.snapshots;
  std::unique_ptr<probes::ResponseStress> stress;
  if (observe) stress = std::make_unique<probes::ResponseStress>(s.grid, c.probes ? s.probes : std::vector<probes::Probe>{}, e);
  std::vector<probes::OnlineEventDetector> detectors;
  if (c.events)
    for (const auto& ctx : s.contexts) detectors.emplace_back(ctx, s.rules);
  // The run file as the recorder writes it (io/run_file.h), with the series this configuration records.
  const std::size_t np = s.probes.size();
  const Grains& g = s.packing.grains;
  const probes::CellGrid& cg = s.grid;
  std::vector<double> position;
  for (const auto& p : s.probes) position.push_back(p[0].ix), position.push_back(p[0].iy);
  io::RunWriter f(s.work + "/feature_cost.h5", {g.x, g.y, g.radius, g.is_wall, {}, {}, {}},
                  {cg.cell, cg.x0, cg.y0, cg.ix_min, cg.iy_min, cg.nx, cg.ny, s.packing.box.lx, s.packing.box.ly},
                  c.probes ? position : std::vector<double>{}, nullptr, {c.probes ? np : 0, c.snapshots, false});
  e.set_point_force(s.force);
  e.compute_forces();
  const int every = s.scene.probes.every;
  const int snap = s.scene.probes.snapshot_every > 0 ? s.scene.probes.snapshot_every : 40;
  std::vector<double> xx(np), yy(np), xy(np);
  Result r;
  double max_work = 0.0, guard = 0.0;
  CALLGRIND_ZERO_STATS;  // under callgrind, one profile per configuration (feature_cost_callgrind.sh)
  const auto t0 = clock_type::now();
  const double c0 = cpu_seconds();
  RunLoop loop(e, s.steps);
  if (c.snapshots)
    loop.add(Periodic(snap, s.scene.probes.snapshot_until), [&](long k) {
      const auto fld = stress->field(e);
      f.snapshot(e.time(), k, {fld.xx, fld.yy, fld.xy});
      ++r.snapshots;
      return Verdict::go_on;
    });
  if (c.probes)
    loop.add(Periodic(every), [&](long k) {
      const double t = e.time(), ke = e.kinetic_energy();
      const auto& v = stress->probes(e);
      for (std::size_t p = 0; p < np; ++p) {
        xx[p] = v[p].xx, yy[p] = v[p].yy, xy[p] = v[p].xy;
        if (c.events) guard += static_cast<double>(detectors[p].push(t, v[p].yy).size());
      }
      f.sample(t, k, ke, xx, yy, xy);
      r.walked = static_cast<long>(stress->walked());
      ++r.samples;
      return Verdict::go_on;
    });
  // The run loop's own checks (run/run_observers.h), in every configuration.
  loop.add(Periodic(every), [&](long) {
    max_work = std::max(max_work, std::abs(e.work_done()));
    guard += e.kinetic_energy() + e.max_overlap_ratio() + e.max_residual_force();
    return Verdict::go_on;
  });
  loop.run();
  r.seconds = cpu_seconds() - c0;
  r.wall = std::chrono::duration<double>(clock_type::now() - t0).count();
  CALLGRIND_DUMP_STATS_AT(c.name);
  // The final whole-field output of the recorder (RunRecorder::finish, without the event table),
  // with the reference field it is the difference from.
  const double c1 = cpu_seconds();
  {
    probes::ResponseStress final_stress(s.grid, {}, e);
    const auto fld = final_stress.field(e);
    f.write_static({fld.xx, fld.yy, fld.xy}, e.ux, e.uy, e.normal_force_change(), e.tangential_force());
    f.flush();
  }
  r.output_seconds = cpu_seconds() - c1;
  const std::string output_name = std::string(c.name) + ": output";  // alive while callgrind reads it
  CALLGRIND_DUMP_STATS_AT(output_name.c_str());
  if (guard < 0.0) std::printf("(guard %g)\n", guard);  // keeps the checks from being optimised away
  return r;  // f is not committed: its temporary file is removed
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  std::string scene_path = "scenes/default.toml", packing_path, work = "/tmp/granwave-feature-cost";
  long steps = 0;
  int repeat = 3, threads = 1;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    auto value = [&]() -> std::string {
      if (k + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++k];
    };
    if (a == "--scene") scene_path = value();
    else if (a == "--packing") packing_path = value();
    else if (a == "--steps") steps = std::atol(value().c_str());
    else if (a == "--repeat") repeat = std::atoi(value().c_str());
    else if (a == "--threads") threads = std::atoi(value().c_str());
    else if (a == "--work") work = value();
    else {
      std::fprintf(stderr, "usage: %s [--scene S.toml] [--packing P] [--steps K] [--repeat R] [--threads T] [--work DIR]\n",
                   argv[0]);
      return 2;
    }
  }
  omp_set_num_threads(std::max(1, threads));
  std::filesystem::create_directories(work);
  Setup s;
  s.work = work;
  s.scene = granwave::load_scene(scene_path);
  if (packing_path.empty()) {
    std::fprintf(stderr, "preparing N = %d from %s ...\n", s.scene.packing.n_grains, scene_path.c_str());
    s.packing = prepare_packing(s.scene.packing, s.scene.material);
  } else {
    s.packing = read_packing(packing_path, s.scene.material.density);
  }
  // As stage_run: ⟨f⟩, the force on the central non-rattler grain, cells centred on it.
  std::vector<std::uint8_t> loose;
  const PackingStats stats =
      measure_packing(s.packing.grains, s.packing.box, s.scene.material, std::max(1, s.scene.packing.rattler_min_contacts), &loose);
  s.mean_force = stats.mean_force;
  const RunSpec& rs = s.scene.run;
  const int grain = rs.force_grain >= 0 ? rs.force_grain : central_grain(s.packing.grains, s.packing.box, loose);
  const double fmag = rs.force_amplitude * s.mean_force, ang = rs.force_angle * M_PI / 180.0;
  s.force = {grain, fmag * std::cos(ang), fmag * std::sin(ang)};
  const double l = s.scene.probes.cell, x0 = s.packing.grains.x[grain], y0 = s.packing.grains.y[grain];
  s.grid = probes::make_periodic_grid(x0, y0, l, s.packing.box.lx, 0.0, s.packing.box.ly);
  s.rules = probes::event_rules(s.scene.events, fmag, l);
  for (const auto& c : parse_probes(s.scene.probes.positions)) {
    s.probes.push_back({c});
    probes::ResponseContext ctx;
    ctx.sigma_t0 = 0.0;
    ctx.distance = std::hypot(c.ix, c.iy) * l;
    ctx.wall_distance = c.iy <= 0 ? y0 + c.iy * l : s.packing.box.ly - (y0 + c.iy * l);
    ctx.sign = (c.iy < 0) == (-s.force.fy > 0) ? 1 : -1;
    s.contexts.push_back(ctx);
  }
  {
    Material m = s.scene.material;
    m.friction = rs.friction;
    EngineOptions o;
    o.friction = rs.friction > 0.0;
    o.dt = rs.timestep;
    o.dt_safety = rs.dt_safety;
    const ResponseEngine probe_dt(s.packing.grains, s.packing.box, m, o);
    s.scene.run.timestep = probe_dt.timestep();  // one dt for every configuration
    s.steps = steps > 0 ? steps : static_cast<long>(std::ceil(s.scene.probes.snapshot_until / probe_dt.timestep()));
  }
  const std::vector<Config> configs = {
      {"baseline"},
      {"friction off", false},
      {"dashpot", true, true},
      {"probes", true, false, true},
      {"probes+events", true, false, true, true},
      {"snapshots", true, false, false, false, true},
  };
  std::printf("feature cost: N = %zu grains, %zu contacts, %ld steps of dt = %.4g s (t = %.3g s), %d thread(s), %zu probes "
              "every %d steps, snapshots every %d steps to t = %.3g s\n",
              s.packing.grains.size(), static_cast<std::size_t>(stats.contacts), s.steps, s.scene.run.timestep,
              s.steps * s.scene.run.timestep, threads, s.probes.size(), s.scene.probes.every,
              s.scene.probes.snapshot_every > 0 ? s.scene.probes.snapshot_every : 40, s.scene.probes.snapshot_until);
  std::vector<std::vector<double>> seconds(configs.size()), wall(configs.size()), output(configs.size());
  std::vector<Result> last(configs.size());
  for (int round = 0; round < repeat; ++round) {
    const std::string before = loadavg();
    for (std::size_t c = 0; c < configs.size(); ++c) {
      last[c] = run_once(s, configs[c]);
      seconds[c].push_back(last[c].seconds);
      wall[c].push_back(last[c].wall);
      output[c].push_back(last[c].output_seconds);
    }
    std::printf("round %d: load %s -> %s\n", round + 1, before.c_str(), loadavg().c_str());
    std::fflush(stdout);
  }
  const double base = median(seconds[0]);
  auto row = [&](const std::string& piece, std::size_t c, double cost, const std::string& per) {
    std::printf("| %s | %.3f | %.3f | %+.1f %% | %s |\n", piece.c_str(), median(seconds[c]), median(wall[c]),
                100.0 * cost / base, per.c_str());
  };
  auto per = [](double v, const char* unit) {
    char b[64];
    std::snprintf(b, sizeof b, "%.1f %s", v, unit);
    return std::string(b);
  };
  const double pr = median(seconds[3]), ev = median(seconds[4]), sn = median(seconds[5]);
  const long samples = std::max<long>(1, last[3].samples), snaps = std::max<long>(1, last[5].snapshots);
  std::printf("\n| piece | CPU median [s] | wall median [s] | cost vs baseline | per event |\n|---|---|---|---|---|\n");
  row("baseline (engine + run checks)", 0, 0.0, per(1e6 * base / s.steps, "us/step"));
  row("friction + rotation (baseline - friction off)", 1, base - median(seconds[1]),
      per(1e6 * (base - median(seconds[1])) / s.steps, "us/step"));
  row("dashpot", 2, median(seconds[2]) - base, per(1e6 * (median(seconds[2]) - base) / s.steps, "us/step"));
  row("probe sampling (" + std::to_string(last[3].samples) + " samples, " + std::to_string(last[3].walked) +
          " contacts walked)", 3, pr - base, per(1e6 * (pr - base) / samples, "us/sample"));
  row("event detection (probes+events - probes)", 4, ev - pr, per(1e6 * (ev - pr) / samples, "us/sample"));
  row("whole-field snapshots (" + std::to_string(last[5].snapshots) + ")", 5, sn - base,
      per(1e6 * (sn - base) / snaps, "us/snapshot"));
  const double out = median(output[0]);
  std::printf("| whole-field output (final field, u, per-contact changes; once) | %.3f | - | %+.1f %% | %.1f ms once |\n",
              out, 100.0 * out / base, 1e3 * out);
  std::printf("\nload at the end: %s (1, 5, 15 min)\n", loadavg().c_str());
  return 0;
}
