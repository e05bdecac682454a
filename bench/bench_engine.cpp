/// Google Benchmark of Engine::step on prepared packings: items per second = particle-steps/s.
///
/// Packings: bench/bench_packings.h.
/// OpenMP threads: GRANWAVE_BENCH_THREADS (default "1,2"), the last benchmark argument.
/// Each benchmark is one kernel: frictionless (the preparation's) or frictional (μ_f = 0.3, the
/// run's), no damping, dt = Engine's own; grains start with small random velocities (kinetic
/// energy 1 % of the elastic energy) so the tangential springs are loaded.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "bench/bench_packings.h"
#include "sim/engine.h"

using namespace granwave;
using granwave::bench::Fixture;
using granwave::bench::fixtures;
using granwave::bench::split;

namespace {

/// One kernel (friction on/off) on one packing with `threads` OpenMP threads.
void BM_EngineStep(benchmark::State& state, std::size_t fixture, bool friction, int threads) {
  const Fixture& fx = fixtures()[fixture];
  omp_set_num_threads(threads);
  Grains g = fx.packing.grains;
  Material mat;
  mat.friction = friction ? 0.3 : 0.0;
  EngineOptions opt;
  opt.friction = friction;
  // Built at rest (the constructor's force evaluation would otherwise add a tangential
  // increment), then given velocities.
  Engine e(g, fx.packing.box, mat, opt);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  double ke = 0.0;
  for (std::size_t a = 0; a < g.size(); ++a) {
    if (g.is_wall[a]) continue;
    g.vx[a] = normal(rng);
    g.vy[a] = normal(rng);
    ke += 0.5 * g.mass[a] * (g.vx[a] * g.vx[a] + g.vy[a] * g.vy[a]);
  }
  const double s = std::sqrt(1e-2 * e.potential_energy() / ke);
  for (std::size_t a = 0; a < g.size(); ++a) {
    g.vx[a] *= s;
    g.vy[a] *= s;
  }
  const long builds0 = e.neighbors().builds;
  for (auto _ : state) e.step();
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(g.size()));
  state.counters["grains"] = static_cast<double>(g.size());
  state.counters["pairs"] = static_cast<double>(e.neighbors().size());
  state.counters["rebuilds"] = static_cast<double>(e.neighbors().builds - builds0);
  state.counters["dt_s"] = e.timestep();
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  granwave::bench::load_fixtures();
  const auto threads = split(std::getenv("GRANWAVE_BENCH_THREADS"), "1,2");
  for (std::size_t k = 0; k < fixtures().size(); ++k)
    for (int friction : {0, 1})
      for (const auto& t : threads) {
        const std::string name = "EngineStep/" + fixtures()[k].label + (friction ? "/frictional" : "/frictionless") +
                                 "/threads:" + t;
        benchmark::RegisterBenchmark(name.c_str(), BM_EngineStep, k, friction != 0, std::stoi(t))
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
      }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
