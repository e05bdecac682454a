// The run recorder (probes/recorder.h) on its own, without the CLI: what it writes of the samples
// and events it is given, and which file a run's status sends them to.
#include "probes/recorder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../scratch_dir.h"
#include "io/h5.h"
#include "io/run_file.h"
#include "tests/sim/sim_test_util.h"

namespace granwave {
namespace {

namespace fs = std::filesystem;
const auto* kScratch = test::remove_scratch_at_exit("recorder");

// A 100-grain packing under a downward point force of 1e-6 ⟨f⟩, no probes: the recorder keeps the
// time, step and kinetic energy of every sample, and the events it is handed.
struct Recording {
  const Packing& pk = test::small_packing(100, 2);
  ResponseEngine eng;
  RecorderSetup setup;
  double fy = 0;

  Recording() : eng(pk.grains, pk.box, material(), options()) {
    const int grain = test::central_grain(pk);
    fy = -1e-6 * pk.stats.mean_force;
    eng.set_point_force({grain, 0.0, fy});
    const double l = 2.2e-4;  // [m] a cell of about one grain diameter
    setup.grid = probes::make_periodic_grid(pk.grains.x[grain], pk.grains.y[grain], l, pk.box.lx, 0.0, pk.box.ly);
  }
  static Material material() {
    Material m = test::glass();
    m.friction = 0.0;
    return m;
  }
  static EngineOptions options() {
    EngineOptions o;
    o.friction = false;
    o.damping = o.damping_rot = 2e4;  // [1/s], the scene default
    return o;
  }
  // `samples` samples, `every` steps apart (the first at step 0), then finish(status).
  std::string record(const fs::path& dir, int samples, int every, const std::vector<RunEvent>& events,
                     const std::string& status) {
    RunRecorder rec(dir.string(), Provenance{"tiny", "name = \"tiny\"\n", 2, "test"}, eng, setup,
                    {{"force_y_N", fy}});
    for (int s = 0; s < samples; ++s) {
      if (s > 0)
        for (int k = 0; k < every; ++k) eng.step();
      rec.sample(eng);
    }
    for (const auto& ev : events) rec.event(ev);
    return rec.finish(eng, status);
  }
};

// Samples land in /probes/time and /probes/step as taken: steps 0, 5, ..., 20 exactly and times
// step·dt to round-off (the engine advances time by dt per step); the kinetic energy is ≥ 0 and
// grows from 0 (the grains start at rest and the force starts them). events.jsonl is one JSON
// object per event whose strings (quotes, backslash, newline, UTF-8 µ) parse back unchanged, and
// run.h5's event table holds the same. Nothing is left under a temporary name.
TEST(Recorder, WritesTheSamplesAndEventsItIsGiven) {
  test::SingleThread one;
  const fs::path d = test::fresh_dir("recorder", "complete");
  Recording r;
  const std::string rule = "force on: a \"quoted\" rule\\ with\na newline, 2 µs";
  const std::string path =
      r.record(d, 5, 5, {{"perturb", 0, 0.0, -1, r.fy, rule, "N"}, {"equilibrium", 20, 1e-6, -1, 1e-9, "ke", "J"}},
               run_file::status_complete);
  EXPECT_EQ(path, (d / "run.h5").string());
  for (const auto& entry : fs::directory_iterator(d))
    EXPECT_NE(entry.path().extension(), ".tmp") << entry.path();

  const auto f = h5::File::open(path);
  EXPECT_EQ(f.read_attr_string("/", "status"), run_file::status_complete);
  const auto step = f.read_doubles("/probes/step"), time = f.read_doubles("/probes/time");
  const auto ke = f.read_doubles("/probes/kinetic_energy");
  ASSERT_EQ(step.size(), 5u);
  ASSERT_EQ(time.size(), 5u);
  ASSERT_EQ(ke.size(), 5u);
  const double dt = r.eng.timestep();
  for (std::size_t s = 0; s < 5; ++s) {
    EXPECT_EQ(step[s], 5.0 * s);
    EXPECT_NEAR(time[s], step[s] * dt, 1e-12 * 20 * dt);
    EXPECT_GE(ke[s], 0.0);
  }
  EXPECT_EQ(ke[0], 0.0);
  EXPECT_GT(ke[4], 0.0);
  const auto kinds = f.read_strings("/events/kind"), rules = f.read_strings("/events/rule");
  ASSERT_EQ(kinds.size(), 2u);
  EXPECT_EQ(kinds[0], "perturb");
  EXPECT_EQ(rules[0], rule);

  std::ifstream in(d / "events.jsonl");
  std::vector<nlohmann::json> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0]["kind"], "perturb");
  EXPECT_EQ(lines[0]["rule"], rule);
  EXPECT_EQ(lines[0]["unit"], "N");
  EXPECT_NEAR(lines[0]["value"].get<double>(), r.fy, 1e-9 * std::abs(r.fy));  // %.10g
  EXPECT_EQ(lines[1]["step"], 20);
  EXPECT_EQ(lines[1]["unit"], "J");
}

// An interrupted or unstable run goes to run.<status>.h5 and events.<status>.jsonl: a complete
// run.h5 and events.jsonl already in the folder stay byte for byte as they were.
TEST(Recorder, AnIncompleteRunNeverReplacesACompleteOne) {
  test::SingleThread one;
  const fs::path d = test::fresh_dir("recorder", "incomplete");
  {
    Recording r;
    r.record(d, 2, 3, {{"perturb", 0, 0.0, -1, r.fy, "force on", "N"}}, run_file::status_complete);
  }
  const std::string run = test::slurp(d / "run.h5"), events = test::slurp(d / "events.jsonl");
  ASSERT_FALSE(run.empty());
  for (const std::string& status : {run_file::status_interrupted, run_file::status_unstable}) {
    Recording r;
    const std::string path = r.record(d, 3, 4, {}, status);
    EXPECT_EQ(path, (d / ("run." + status + ".h5")).string());
    EXPECT_TRUE(fs::exists(d / ("events." + status + ".jsonl")));
    EXPECT_EQ(h5::File::open(path).read_attr_string("/", "status"), status);
    EXPECT_TRUE(test::slurp(d / "run.h5") == run) << status;
    EXPECT_TRUE(test::slurp(d / "events.jsonl") == events) << status;
  }
}

}  // namespace
}  // namespace granwave
