// The run recorder (probes/recorder.h) through its file, grain snapshots and series: the grain snapshots hold the engine's
// state at the step they were taken, the series keep their shapes, and a resume appends to them.
#include "probes/recorder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "io/run_file.h"
#include "tests/scratch_dir.h"
#include "tests/sim/sim_test_util.h"

namespace granwave {
namespace {

namespace fs = std::filesystem;

const auto scratch_env = test::remove_scratch_at_exit("probes_recorder");

constexpr double kCell = 0.25e-3;  // [m] l

struct Taken {
  double time = 0.0;
  long step = 0;
  std::vector<double> x, y, ux, uy, vx, vy, fx, fy;
};

ResponseEngine engine_on(const Packing& pk) {
  EngineOptions o;
  o.friction = true;
  o.damping = 2e5;
  o.damping_rot = 2e5;
  ResponseEngine e(pk.grains, pk.box, Material{}, o);
  e.set_point_force({test::central_grain(pk), 0.0, -1e-6 * pk.stats.mean_force});
  return e;
}

RecorderSetup setup_on(const Packing& pk, int grain_every) {
  const int c = test::central_grain(pk);
  RecorderSetup s;
  s.grid = probes::make_periodic_grid(pk.grains.x[c], pk.grains.y[c], kCell, pk.box.lx, 0.0, pk.box.ly);
  s.probe_cells = {{0, -2}};
  s.contexts.resize(1);
  s.contexts[0].sign = 1;
  s.snapshots = true;
  s.grain_snapshot_every = grain_every;
  return s;
}

// 60 steps, a sample and a field snapshot every 10: 6 snapshots, grains with every 2nd of them.
TEST(Recorder, GrainSnapshotsAreTheEngineStateAtTheirStep) {
  const Packing& pk = test::small_packing(400, 3, true);
  ResponseEngine e = engine_on(pk);
  const fs::path dir = test::fresh_dir("probes_recorder", "grains");
  std::vector<Taken> taken;
  std::string path;
  {
    RunRecorder rec(dir.string(), Provenance{"t", "name = \"t\"\n", 3, "test"}, e, setup_on(pk, 2),
                    {{"force_x_N", 0.0}, {"force_y_N", -1e-6 * pk.stats.mean_force}, {"friction", 0.3}});
    rec.sample(e);
    for (int s = 1; s <= 60; ++s) {
      e.step();
      if (s % 10) continue;
      rec.sample(e);
      rec.snapshot(e);
      if ((s / 10 - 1) % 2 == 0) {
        Taken t{e.time(), e.steps(), {}, {}, e.ux, e.uy, e.vx, e.vy, e.fx, e.fy};
        for (std::size_t a = 0; a < e.ux.size(); ++a) {
          t.x.push_back(pk.grains.x[a] + e.ux[a]);
          t.y.push_back(pk.grains.y[a] + e.uy[a]);
        }
        taken.push_back(t);
      }
    }
    path = rec.finish(e, run_file::status_complete);
  }
  const io::RunFile run(path);
  ASSERT_EQ(run.snapshot_times().size(), 6u);
  ASSERT_EQ(run.grain_snapshot_times().size(), taken.size());
  ASSERT_EQ(taken.size(), 3u);
  const std::size_t n = pk.grains.x.size();
  const auto steps = run.file().read_int64s("/grain_snapshots/step");
  double umax = 0.0;
  for (std::size_t k = 0; k < taken.size(); ++k) {
    const Taken& t = taken[k];
    EXPECT_EQ(run.grain_snapshot_times()[k], t.time);
    EXPECT_EQ(steps[k], t.step);
    const io::GrainState g = run.grain_snapshot(k);
    ASSERT_EQ(g.position.size(), 2 * n);
    for (std::size_t a = 0; a < n; ++a) {
      // The very numbers of the engine: stored as doubles, compared bit for bit.
      ASSERT_EQ(g.position[2 * a], t.x[a]) << k << " " << a;
      ASSERT_EQ(g.position[2 * a + 1], t.y[a]) << k << " " << a;
      ASSERT_EQ(g.displacement[2 * a], t.ux[a]);
      ASSERT_EQ(g.displacement[2 * a + 1], t.uy[a]);
      ASSERT_EQ(g.velocity[2 * a], t.vx[a]);
      ASSERT_EQ(g.velocity[2 * a + 1], t.vy[a]);
      ASSERT_EQ(g.force_change[2 * a], t.fx[a]);
      ASSERT_EQ(g.force_change[2 * a + 1], t.fy[a]);
      umax = std::max(umax, std::hypot(t.ux[a], t.uy[a]));
    }
  }
  EXPECT_GT(umax, 0.0);  // the wave has moved grains: a snapshot of zeros would not pass
  // The snapshots are the step's: later ones differ (the wave moves).
  EXPECT_NE(run.grain_snapshot(0).displacement, run.grain_snapshot(2).displacement);
}

TEST(Recorder, NoGrainSnapshotsUnlessAsked) {
  const Packing& pk = test::small_packing(400, 3, true);
  ResponseEngine e = engine_on(pk);
  const fs::path dir = test::fresh_dir("probes_recorder", "none");
  std::string path;
  {
    RunRecorder rec(dir.string(), Provenance{"t", "name = \"t\"\n", 3, "test"}, e, setup_on(pk, 0),
                    {{"force_x_N", 0.0}, {"force_y_N", -1e-6 * pk.stats.mean_force}, {"friction", 0.3}});
    rec.sample(e);
    e.step();
    rec.snapshot(e);
    path = rec.finish(e, run_file::status_complete);
  }
  const io::RunFile run(path);
  EXPECT_EQ(run.snapshot_times().size(), 1u);
  EXPECT_TRUE(run.grain_snapshot_times().empty());
  EXPECT_FALSE(run.file().exists("/grain_snapshots"));
}

}  // namespace
}  // namespace granwave
