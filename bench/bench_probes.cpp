/// Google Benchmark of the observation of a run: one probe sample (ResponseStress::probes, the
/// default four probes of scenes/default.toml) and one whole-field snapshot (ResponseStress::
/// field), beside one response step for scale, mid-transient (f = 1e-6 <f> downward on the
/// central grain, μ_f = 0.3, after GRANWAVE_BENCH_WARM steps, default 1000).
///
/// Packings: bench/bench_packings.h; the figure is at N = 10⁴:
///   GRANWAVE_BENCH_PACKING=/tmp/p1e4/packing.h5 build/bench/granwave_bench_probes
/// One OpenMP thread (the sampling is serial; the step's threads are bench_engine's subject).
#include <benchmark/benchmark.h>
#include <omp.h>

#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "bench/bench_packings.h"
#include "probes/response_stress.h"
#include "sim/prepare.h"
#include "sim/response.h"

using namespace granwave;
using granwave::bench::fixtures;

namespace {

constexpr double kCell = 0.5e-3;  // [m] probes.cell of the default scene

/// The response engine mid-transient and its response stress at the default probes.
struct Transient {
  std::unique_ptr<ResponseEngine> engine;
  std::unique_ptr<probes::ResponseStress> stress;
};

Transient& transient(std::size_t fixture) {
  static std::vector<std::unique_ptr<Transient>> cache(fixtures().size());
  auto& t = cache[fixture];
  if (t) return *t;
  const Packing& pk = fixtures()[fixture].packing;
  Material m;
  EngineOptions o;
  o.friction = true;
  o.damping = 2e4;
  o.damping_rot = 2e4;
  t = std::make_unique<Transient>();
  t->engine = std::make_unique<ResponseEngine>(pk.grains, pk.box, m, o);
  std::vector<std::uint8_t> loose;
  const PackingStats st = measure_packing(pk.grains, pk.box, m, 1, &loose);
  const int c = central_grain(pk.grains, pk.box, loose);
  t->engine->set_point_force({c, 0.0, -1e-6 * st.mean_force});
  const auto grid = probes::make_periodic_grid(pk.grains.x[c], pk.grains.y[c], kCell, pk.box.lx, 0.0, pk.box.ly);
  const std::vector<probes::Probe> probes{{{1, -2}}, {{1, -4}}, {{1, -6}}, {{1, -8}}};
  std::vector<probes::Probe> inside;
  for (const auto& p : probes)
    if (grid.contains(p[0].ix, p[0].iy)) inside.push_back(p);
  t->stress = std::make_unique<probes::ResponseStress>(grid, inside, *t->engine);
  const char* warm = std::getenv("GRANWAVE_BENCH_WARM");
  const long steps = warm && *warm ? std::atol(warm) : 1000;
  for (long s = 0; s < steps; ++s) t->engine->step();
  return *t;
}

void BM_ProbeSample(benchmark::State& state, std::size_t fixture) {
  omp_set_num_threads(1);
  Transient& t = transient(fixture);
  for (auto _ : state) benchmark::DoNotOptimize(t.stress->probes(*t.engine).data());
  state.counters["walked"] = static_cast<double>(t.stress->walked());
  state.counters["pairs"] = static_cast<double>(t.engine->neighbors().size());
}

void BM_FieldSnapshot(benchmark::State& state, std::size_t fixture) {
  omp_set_num_threads(1);
  Transient& t = transient(fixture);
  for (auto _ : state) benchmark::DoNotOptimize(t.stress->field(*t.engine).yy.data());
  state.counters["cells"] = static_cast<double>(t.stress->grid().size());
}

void BM_ResponseStep(benchmark::State& state, std::size_t fixture) {
  omp_set_num_threads(1);
  Transient& t = transient(fixture);
  for (auto _ : state) t.engine->step();
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(t.engine->reference().size()));
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  granwave::bench::load_fixtures();
  for (std::size_t f = 0; f < fixtures().size(); ++f) {
    const std::string& label = fixtures()[f].label;
    benchmark::RegisterBenchmark(("ProbeSample/" + label).c_str(), BM_ProbeSample, f)->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("FieldSnapshot/" + label).c_str(), BM_FieldSnapshot, f)->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("ResponseStep/" + label).c_str(), BM_ResponseStep, f)->Unit(benchmark::kMicrosecond);
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
