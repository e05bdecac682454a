// The run stage (run/stages.cpp) wires every physics key of the scene into the engine.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <numeric>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "analysis/run_data.h"
#include "analysis/spectrum.h"
#include "analysis/waves.h"
#include "run/scene.h"
#include "run/stages.h"
#include "io/h5.h"
#include "io/packing_io.h"
#include "../scratch_dir.h"

namespace granwave {
namespace {

const auto* const kScratch = test::remove_scratch_at_exit("run_stage");

// One definition of a contact and of ⟨f⟩: /stats counts and averages exactly the pairs of
// /contacts, and run scales its force by that same ⟨f⟩. Before, /stats came from the periodic
// cell before the walls were frozen (its wall–wall pairs included): 5378 against 5197 contacts
// on the default scene.
TEST(RunStage, StatsContactsAndRunForceShareOneMeanForce) {
  const auto dir = test::fresh_dir("run_stage", "mean_force").string();
  const Scene scene = granwave::parse_scene("name = \"meanf\"\nseed = 2\n[packing]\nn_grains = 200\n"
                                       "[probes]\npositions = \"0,-1\"\n[run]\nmethod = \"static\"\n", "test");
  stage_prepare(scene, dir, true);
  const auto pk = h5::File::open(dir + "/packing.h5");
  const std::vector<double> fn = pk.read_doubles("/contacts/fn");
  ASSERT_FALSE(fn.empty());
  double sum = 0.0;
  for (double f : fn) sum += f;
  EXPECT_EQ(pk.read_scalar("/stats/contacts"), static_cast<double>(fn.size()));
  EXPECT_NEAR(pk.read_scalar("/stats/mean_force"), sum / fn.size(), 1e-14 * sum / fn.size());
  stage_run(scene, dir + "/packing.h5", dir, true);
  const auto run = h5::File::open(dir + "/run.h5");
  EXPECT_NEAR(run.read_attr_double("/", "mean_force_N"), sum / fn.size(), 1e-14 * sum / fn.size());
  // The solve's wall time is recorded with the result (issue 9: printed and recorded).
  const double solve = run.read_attr_double("/", "static_solve_s");
  EXPECT_TRUE(std::isfinite(solve));
  EXPECT_GT(solve, 0.0);
}

struct RunResult {
  std::vector<double> sigma_yy, probe_time;
  std::vector<std::string> kinds;
  std::vector<double> probe, time;
};

RunResult read_run(const std::string& dir) {
  const auto f = h5::File::open(dir + "/run.h5");
  return {f.read_doubles("/static/sigma_yy"), f.read_doubles("/probes/time"), f.read_strings("/events/kind"),
          f.read_doubles("/events/probe"), f.read_doubles("/events/time")};
}

/// The A, B, A', B' and front events as (kind, probe, time) triples.
std::vector<std::tuple<std::string, double, double>> wave_events(const RunResult& r) {
  std::vector<std::tuple<std::string, double, double>> out;
  for (std::size_t k = 0; k < r.kinds.size(); ++k)
    if (r.kinds[k] == "A" || r.kinds[k] == "B" || r.kinds[k] == "A'" || r.kinds[k] == "B'" || r.kinds[k] == "front" ||
        r.kinds[k] == "front'")
      out.emplace_back(r.kinds[k], r.probe[k], r.time[k]);
  return out;
}

const char* kHybridScene = "name = \"hybrid\"\nseed = 4\n[packing]\nn_grains = 1000\n[probes]\npositions = \"1,-2;0,-3\"\n";

// Reference: the full dynamic run. The hybrid method records the same transient (the same steps,
// so the same A, B, A', B' to the bit) until every probe has its B', then takes the final state
// from the linear solve: the static field agrees with the dynamics run to equilibrium within
// 1e-4 of its peak (the dynamics stop at residual 1e-6 f, and the linear law is off by at most
// its floor at a few contacts), after a small fraction of the steps.
TEST(RunStage, HybridRecordsTheSameTransientAndReachesTheSameFinalState) {
  const auto dir = test::fresh_dir("run_stage", "hybrid").string();
  const Scene dyn = granwave::parse_scene(kHybridScene, "test");
  const Scene hyb = granwave::parse_scene(kHybridScene, "test", {"run.method=\"hybrid\""});
  stage_prepare(dyn, dir, true);
  std::filesystem::create_directories(dir + "/dyn");
  std::filesystem::create_directories(dir + "/hyb");
  stage_run(dyn, dir + "/packing.h5", dir + "/dyn", true);
  stage_run(hyb, dir + "/packing.h5", dir + "/hyb", true);
  const RunResult d = read_run(dir + "/dyn"), h = read_run(dir + "/hyb");
  ASSERT_EQ(d.sigma_yy.size(), h.sigma_yy.size());
  double peak = 0.0, diff = 0.0;
  for (std::size_t k = 0; k < d.sigma_yy.size(); ++k) {
    peak = std::max(peak, std::abs(d.sigma_yy[k]));
    diff = std::max(diff, std::abs(d.sigma_yy[k] - h.sigma_yy[k]));
  }
  EXPECT_LE(diff, 1e-4 * peak);
  const auto ed = wave_events(d), eh = wave_events(h);
  EXPECT_GE(std::count_if(eh.begin(), eh.end(), [](const auto& e) { return std::get<0>(e) == "B'"; }), 2);
  EXPECT_EQ(ed, eh);
  EXPECT_LT(h.probe_time.size() * 10, d.probe_time.size());  // the transient is a small part of the run

  // The hybrid's record stops at B'; its spectra are about its final state, the solve's, so they
  // are the spectra of the dynamic run's same samples about its equilibrium, within the 1e-4 of
  // the peak by which the final states may differ (a constant δ adds at most δ to a bin of a Hann
  // spectrum). About the mean of the record's last tenth instead, they were 0.1 of the peak off.
  const analysis::RunData rh = analysis::read_run(dir + "/hyb/run.h5"), rd = analysis::read_run(dir + "/dyn/run.h5");
  const analysis::WaveAnalysis wh = analysis::analyze_waves(rh);
  ASSERT_EQ(wh.probes.size(), rd.sigma_yy.size());
  for (std::size_t p = 0; p < wh.probes.size(); ++p) {
    const std::vector<double>& full = rd.sigma_yy[p];
    ASSERT_EQ(full.front(), 0.0);  // the response before any motion: the analysis' pre-force level
    const std::vector<double> same(full.begin(), full.begin() + static_cast<long>(rh.time.size()));
    analysis::SpectrumOptions so;
    so.baseline = analysis::SpectralBaseline::final_value;
    so.static_value = full.back();
    const analysis::Spectrum ref = analysis::amplitude_spectrum(same, wh.dt, so);
    const analysis::Spectrum& got = wh.probes[p].spectrum;
    ASSERT_EQ(got.amplitude.size(), ref.amplitude.size());
    double series_peak = 0.0, worst = 0.0;
    for (double v : full) series_peak = std::max(series_peak, std::abs(v));
    for (std::size_t k = 0; k < ref.amplitude.size(); ++k) worst = std::max(worst, std::abs(got.amplitude[k] - ref.amplitude[k]));
    EXPECT_LE(worst, 1e-4 * series_peak) << "probe " << p;
  }
}

// A force of 1e-1 <f> opens contacts in the transient (the weakest contacts near it carry less;
// 1e-2 <f> did in one packing of this scene, not in the one the bulk-modulus servo prepares): the
// linear solve would miss that, so the hybrid run says so and goes on with the dynamics (here to
// run.max_time, five times the switch).
TEST(RunStage, HybridGoesOnWithTheDynamicsWhenContactsOpen) {
  const auto dir = test::fresh_dir("run_stage", "hybrid_fallback").string();
  const Scene hyb = granwave::parse_scene(kHybridScene, "test",
                                     {"run.method=\"hybrid\"", "run.force_amplitude=1e-1", "run.max_time=1e-4"});
  stage_prepare(hyb, dir, true);
  stage_run(hyb, dir + "/packing.h5", dir, true);
  const RunResult h = read_run(dir);
  double t_fallback = -1.0;
  for (std::size_t k = 0; k < h.kinds.size(); ++k) {
    if (h.kinds[k] == "hybrid_fallback") t_fallback = h.time[k];
    EXPECT_NE(h.kinds[k], "equilibrium");
  }
  ASSERT_GT(t_fallback, 0.0);
  EXPECT_GT(h.probe_time.back(), 4.0 * t_fallback);  // the dynamics went on past the switch
}

/// Per-grain values (`per` interleaved) of a run in the user's order `user` mapped to the
/// sorted file's order: out[sorted[k]] = v[k], where the user's grain k is the sorted file's
/// grain sorted[k].
std::vector<double> to_sorted(const std::vector<double>& v, const std::vector<std::size_t>& sorted, int per) {
  std::vector<double> out(v.size());
  for (std::size_t k = 0; k < sorted.size(); ++k)
    for (int c = 0; c < per; ++c) out[per * sorted[k] + c] = v[per * k + c];
  return out;
}

// Reference: the same packing in granwave prepare's (spatial) order. An imported packing in any
// other order is sorted inside `run` (so it gains from a second core like a prepared one); its
// outputs come back in the user's order. The shuffled file runs the same grains in the same
// order, so every result is the same bits: the reference packing, the point force's grain, the
// probe series, every grain snapshot, the final displacements and per-contact force changes,
// grain for grain through the shuffle. Fails if a grain-indexed output is left in the run's order
// or the run computes in the file's order (other sums, other round-off).
TEST(RunStage, ShuffledPackingGivesTheSortedPackingsResultsInTheUsersOrder) {
  const auto dir = test::fresh_dir("run_stage", "shuffled").string();
  const Scene scene = granwave::parse_scene("name = \"shuffled\"\nseed = 5\n[packing]\nn_grains = 400\n"
                                       "[probes]\npositions = \"0,-1;1,1\"\nsnapshot_every = 50\ngrain_snapshot_every = 1\n"
                                       "[run]\nmax_time = 4e-6\nforce_amplitude = 1e-3\n",
                                       "test");
  stage_prepare(scene, dir, true);
  Packing sorted = read_packing_h5(dir + "/packing.h5");
  write_packing_csv(dir + "/sorted.csv", sorted);
  std::vector<std::size_t> perm(sorted.grains.size());  // the user's grain k is sorted grain perm[k]
  std::iota(perm.begin(), perm.end(), std::size_t{0});
  std::shuffle(perm.begin(), perm.end(), std::mt19937(11));
  Packing shuffled = sorted;
  shuffled.grains.permute(perm);
  shuffled.rattler.clear();  // a CSV carries none: run measures them
  write_packing_csv(dir + "/shuffled.csv", shuffled);
  for (const char* name : {"sorted", "shuffled"}) {
    std::filesystem::create_directories(dir + "/" + name);
    stage_run(scene, dir + "/" + name + ".csv", dir + "/" + name, true);
  }
  const auto a = h5::File::open(dir + "/sorted/run.h5"), b = h5::File::open(dir + "/shuffled/run.h5");
  // The reference is the user's file, row for row.
  EXPECT_EQ(b.read_doubles("/reference/x"), shuffled.grains.x);
  EXPECT_EQ(b.read_doubles("/reference/radius"), shuffled.grains.radius);
  EXPECT_EQ(to_sorted(b.read_doubles("/reference/y"), perm, 1), a.read_doubles("/reference/y"));
  const double ga = a.read_attr_double("/", "force_grain"), gb = b.read_attr_double("/", "force_grain");
  EXPECT_EQ(static_cast<double>(perm[static_cast<std::size_t>(gb)]), ga);
  EXPECT_EQ(b.read_doubles("/probes/sigma_yy"), a.read_doubles("/probes/sigma_yy"));
  EXPECT_EQ(b.read_doubles("/probes/kinetic_energy"), a.read_doubles("/probes/kinetic_energy"));
  for (const char* field : {"/static/ux", "/static/uy"})
    EXPECT_EQ(to_sorted(b.read_doubles(field), perm, 1), a.read_doubles(field)) << field;
  const std::vector<double> da = a.read_doubles("/grain_snapshots/displacement");
  const std::vector<double> db = b.read_doubles("/grain_snapshots/displacement");
  const std::size_t n = perm.size();
  ASSERT_EQ(da.size(), db.size());
  ASSERT_GE(da.size(), 2 * 2 * n);  // two snapshots at least
  for (std::size_t s = 0; s < da.size() / (2 * n); ++s) {
    const std::vector<double> one(db.begin() + 2 * n * s, db.begin() + 2 * n * (s + 1));
    EXPECT_EQ(to_sorted(one, perm, 2), std::vector<double>(da.begin() + 2 * n * s, da.begin() + 2 * n * (s + 1)))
        << "snapshot " << s;
  }
  // Contacts by their grains (in the sorted file's numbering) with the force change they carry.
  auto contacts = [](const h5::File& f, const std::vector<std::size_t>* to) {
    const std::vector<int> ci = f.read_ints("/reference/contact_i"), cj = f.read_ints("/reference/contact_j");
    const std::vector<double> dfn = f.read_doubles("/static/dfn");
    std::map<std::pair<std::size_t, std::size_t>, double> out;
    for (std::size_t c = 0; c < ci.size(); ++c) {
      std::size_t i = static_cast<std::size_t>(ci[c]), j = static_cast<std::size_t>(cj[c]);
      if (to) i = (*to)[i], j = (*to)[j];
      out[{std::min(i, j), std::max(i, j)}] = dfn[c];
    }
    return out;
  };
  const auto ca = contacts(a, nullptr), cb = contacts(b, &perm);
  EXPECT_GT(ca.size(), n);
  EXPECT_EQ(ca, cb);
}

}  // namespace
}  // namespace granwave
