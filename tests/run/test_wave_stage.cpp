// The wave field of a run (probes.wave_every; run/stages.cpp, probes/recorder.cpp, run.h5
// /wavefield): each sample is the mean of the grains' u and v over the cells, every transient
// method and the row source record it, a run without the key has none, and its moduli are those
// of `granwave modes`.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "io/modes_file.h"
#include "io/packing_io.h"
#include "io/run_file.h"
#include "run/modes_stage.h"
#include "run/scene.h"
#include "run/stages.h"
#include "stage_test_util.h"

namespace granwave {
namespace {

const auto* const kScratch = test::remove_scratch_at_exit("wave_stage");

/// 300 grains with walls (a 3.3 mm box, l = 0.5 mm), one probe below the force, 2e-5 s at most.
const char* const kScene =
    "name = \"waves\"\nseed = 3\n[packing]\nn_grains = 300\n[run]\nmax_time = 2e-5\n[probes]\npositions = \"0,-2\"\n";

/// Prepares and runs kScene with `overrides` ("key=value", as --set) in a fresh folder; returns it.
std::string run_scene(const std::string& name, const std::vector<std::string>& overrides) {
  return test::prepare_and_run(parse_scene(kScene, "test", overrides), "wave_stage", name);
}

using test::max_abs;

// With snapshot_every = wave_every and a grain snapshot with every field snapshot, each wave
// sample has its grain snapshot at the same step. The cell means are recomputed here from the
// grains' reference centres (/reference), u and v (/grain_snapshots) and the rattlers
// (packing.h5): a grain's bin is the nearest bin centre x_force + i·w modulo L_x, its band the
// nearest row centre y_force + j·l. The sums run over the same grains in the same order, so the
// only difference is the summation's round-off: 1e-12 of the component's largest value.
TEST(WaveStage, EachSampleIsTheMeanOfTheGrainsOverItsCell) {
  const int k = 6;
  const std::string dir = run_scene("cells", {"probes.wave_every=" + std::to_string(k), "probes.snapshot_every=6",
                                              "probes.grain_snapshot_every=1", "probes.wave_bins=9"});
  const io::RunFile run(dir + "/run.h5");
  ASSERT_TRUE(run.has_wavefield());
  const io::WaveFieldSeries w = run.read_wavefield();
  const io::WaveFieldLayout& L = w.layout;
  const io::RunGrid& grid = run.grid();
  ASSERT_EQ(L.nx, 9);
  EXPECT_EQ(L.ny, grid.ny);
  EXPECT_EQ(L.band, grid.cell);
  EXPECT_EQ(L.lx, grid.lx);
  EXPECT_DOUBLE_EQ(L.bin, grid.lx / 9);
  EXPECT_EQ(L.left_out, "wall grains and rattlers");
  for (int j = 0; j < L.ny; ++j) EXPECT_EQ(L.y[j], grid.iy_min + j);
  for (int i = 0; i < L.nx; ++i) {
    EXPECT_GT(L.x[i] * L.band, -0.5 * L.lx);
    EXPECT_LE(L.x[i] * L.band, 0.5 * L.lx);
    EXPECT_NEAR(std::remainder(L.x[i] * L.band - i * L.bin, L.lx), 0.0, 1e-12 * L.lx);
  }
  const std::vector<double> times = run.grain_snapshot_times();
  ASSERT_GT(w.time.size(), 3u);
  ASSERT_EQ(times.size(), w.time.size());
  const auto steps = run.grain_snapshot_steps();
  for (std::size_t t = 0; t < w.time.size(); ++t) {
    EXPECT_EQ(w.time[t], times[t]);
    EXPECT_EQ(w.step[t], steps[t]);
    EXPECT_EQ(w.step[t] % k, 0);
  }

  const io::RunReference ref = run.reference();
  const Packing pk = read_packing(dir + "/packing.h5", Material{}.density);
  ASSERT_EQ(pk.rattler.size(), ref.x.size());
  const std::size_t cells = L.cells();
  std::vector<int> cell(ref.x.size(), -1), count(cells, 0);
  int rattlers = 0;
  for (std::size_t a = 0; a < ref.x.size(); ++a) {
    rattlers += pk.rattler[a] && !ref.is_wall[a];
    if (ref.is_wall[a] || pk.rattler[a]) continue;
    const long j = std::lround((ref.y[a] - grid.origin_y) / grid.cell) - grid.iy_min;
    if (j < 0 || j >= L.ny) continue;
    long i = std::lround((ref.x[a] - grid.origin_x) / L.bin) % L.nx;
    if (i < 0) i += L.nx;
    cell[a] = static_cast<int>(j * L.nx + i);
    ++count[cell[a]];
  }
  EXPECT_GT(rattlers, 0) << "a packing with rattlers shows that they are left out";
  EXPECT_EQ(L.count, count);
  for (std::size_t t = 0; t < w.time.size(); ++t) {
    const io::GrainState g = run.grain_snapshot(t);
    std::vector<double> mean(cells * 4, 0.0);
    for (std::size_t a = 0; a < ref.x.size(); ++a) {
      if (cell[a] < 0) continue;
      double* m = &mean[4 * cell[a]];
      const double n = count[cell[a]];
      m[0] += g.displacement[2 * a] / n, m[1] += g.displacement[2 * a + 1] / n;
      m[2] += g.velocity[2 * a] / n, m[3] += g.velocity[2 * a + 1] / n;
    }
    const std::vector<double> got(w.values.begin() + t * cells * 4, w.values.begin() + (t + 1) * cells * 4);
    for (int c = 0; c < 4; ++c) {
      double scale = 0.0;
      for (std::size_t q = 0; q < cells; ++q) scale = std::max(scale, std::abs(mean[4 * q + c]));
      if (t > 0) {
        ASSERT_GT(scale, 0.0) << "sample " << t << " component " << c << ": the wave has moved the grains";
      }
      for (std::size_t q = 0; q < cells; ++q)
        ASSERT_NEAR(got[4 * q + c], mean[4 * q + c], 1e-12 * scale) << "sample " << t << " cell " << q << " " << c;
    }
  }
}

// Every method with a transient records the wave field every k steps up to probes.wave_until, the
// row source too; a run without the key has no /wavefield.
TEST(WaveStage, EveryTransientMethodAndTheRowSourceRecordItAndNoKeyNone) {
  const std::vector<std::string> waves{"probes.wave_every=5", "probes.wave_until=1.2e-5", "run.record_time=1.5e-5"};
  struct Case {
    std::string name;
    std::vector<std::string> keys;
  };
  const std::vector<Case> cases{{"dynamic", {}},
                                {"hybrid", {"run.method=hybrid"}},
                                {"linear", {"run.method=linear"}},
                                {"row", {"run.source=row", "run.source_row=1.0", "run.source_mode=1"}}};
  for (const Case& c : cases) {
    std::vector<std::string> keys = waves;
    keys.insert(keys.end(), c.keys.begin(), c.keys.end());
    const io::RunFile run(run_scene(c.name, keys) + "/run.h5");
    ASSERT_TRUE(run.has_wavefield()) << c.name;
    const io::WaveFieldSeries w = run.read_wavefield();
    const double dt = run.attributes().timestep;
    ASSERT_GT(w.time.size(), 10u) << c.name;
    for (std::size_t t = 0; t < w.time.size(); ++t) {
      EXPECT_EQ(w.step[t], 5 * static_cast<long>(t + 1)) << c.name << ": every 5th step from step 5";
      EXPECT_LE(w.time[t], 1.2e-5) << c.name;
    }
    EXPECT_GT(w.time.back() + 5 * dt, 1.2e-5) << c.name << ": up to probes.wave_until";
    EXPECT_GT(max_abs(w.values), 0.0) << c.name;
  }
  const io::RunFile none(run_scene("none", {}) + "/run.h5");
  EXPECT_FALSE(none.has_wavefield());
  EXPECT_FALSE(none.file().exists("/wavefield"));
}

// The moduli stored with the wave field are those `granwave modes` writes for the same packing
// and scene: one function (run/modes_stage.h's packing_stiffness) on the same packing, so the same
// numbers to round-off (1e-12); a jammed packing has c_t < c_l, both positive.
TEST(WaveStage, ModuliAreThoseOfGranwaveModes) {
  const std::string dir = run_scene("moduli", {"probes.wave_every=50"});
  const Scene scene = parse_scene(kScene, "test", {"probes.wave_every=50"});
  const io::WaveFieldLayout w = io::RunFile(dir + "/run.h5").read_wavefield().layout;
  stage_modes(scene, dir + "/packing.h5", dir, true, ModesFlags{2, 10, 1, 10});
  const StiffnessModuli m = io::read_modes(dir + "/modes.h5").moduli;
  for (auto [got, want] : {std::pair{w.bulk, m.bulk}, {w.shear, m.shear}, {w.density, m.density}, {w.c_l, m.c_l},
                           {w.c_t, m.c_t}}) {
    EXPECT_GT(want, 0.0);
    EXPECT_NEAR(got, want, 1e-12 * want);
  }
  EXPECT_LT(w.c_t, w.c_l);
  EXPECT_EQ(w.damping, scene.run.damping);
}

// xarray (engine h5netcdf) opens /wavefield with every axis named and labelled by its scale:
// time [s], y, x [l], component.
TEST(WaveStage, XarrayLabelsTheAxesOfTheWaveField) {
  const std::string dir = run_scene("xarray", {"probes.wave_every=20"});
  const std::string cmd = "/usr/bin/python3 " + std::string(GRANWAVE_SOURCE_DIR) + "/tests/io/check_xarray.py " + dir +
                          "/run.h5 wavefield:time:y:x:component 2>&1";
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  const int status = pclose(p);
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (code == 77) GTEST_SKIP() << "/usr/bin/python3 lacks xarray or h5netcdf (python3-xarray, python3-h5netcdf): " << out;
  EXPECT_EQ(code, 0) << out;
}

}  // namespace
}  // namespace granwave
