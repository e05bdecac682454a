/// Google Benchmark of each part of ResponseEngine::step (what `granwave run` runs): the
/// opening kick + drift, the pair loop frictionless (μ = 0) and frictional (μ = 0.3), the force
/// sum per grain, the whole step, and 10 steps in one call (one team of threads, as `granwave run`
/// takes the steps between two probe samples); items per second = grain-steps/s (pair loop: pair-steps/s).
///
/// Packings: bench/bench_packings.h (GRANWAVE_BENCH_PACKING=/tmp/p1e4/packing.h5 for the paper's
/// size). OpenMP threads: GRANWAVE_BENCH_THREADS (default "1,2"). The engine is set up as the
/// run's: derived dt, damping 6.5e4 1/s on translation and rotation, a point force of 1e-6 ⟨f⟩ on
/// the central grain, 200 steps taken first so the response is under way.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "bench/bench_packings.h"
#include "sim/response.h"

using namespace granwave;
using granwave::bench::Fixture;
using granwave::bench::fixtures;
using granwave::bench::split;

namespace {

enum class Part { kick_drift, pair_forces, accumulate, step, steps10 };

std::unique_ptr<ResponseEngine> make_engine(const Fixture& fx, bool friction) {
  const Packing& pk = fx.packing;
  Material mat;
  mat.friction = friction ? 0.3 : 0.0;
  EngineOptions opt;
  opt.friction = friction;
  opt.damping = opt.damping_rot = 6.5e4;  // [1/s] the LAMMPS comparison's
  auto e = std::make_unique<ResponseEngine>(pk.grains, pk.box, mat, opt);
  double mean_f = pk.stats.mean_force;
  if (!(mean_f > 0.0)) mean_f = 1e-3;  // [N] a CSV packing carries no statistics
  e->set_point_force({central_grain(pk.grains, pk.box, pk.rattler), 0.0, -1e-6 * mean_f});
  for (int s = 0; s < 200; ++s) e->step();
  return e;
}

void BM_Response(benchmark::State& state, std::size_t fixture, Part part, bool friction, int threads) {
  const Fixture& fx = fixtures()[fixture];
  omp_set_num_threads(threads);
  auto e = make_engine(fx, friction);
  for (auto _ : state) {
    switch (part) {
      case Part::kick_drift: e->part_kick_drift(); break;
      case Part::pair_forces: e->part_pair_forces(); break;
      case Part::accumulate: e->part_accumulate(); break;
      case Part::step: e->step(); break;
      case Part::steps10: e->step(10); break;
    }
  }
  const double per = part == Part::pair_forces ? static_cast<double>(e->neighbors().size())
                     : part == Part::steps10   ? 10.0 * static_cast<double>(fx.packing.grains.size())
                                               : static_cast<double>(fx.packing.grains.size());
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * per));
  state.counters["grains"] = static_cast<double>(fx.packing.grains.size());
  state.counters["pairs"] = static_cast<double>(e->neighbors().size());
}

/// STREAM-like triad a = b + s c over arrays far larger than the caches (3 × 16 MB): the memory
/// bandwidth the roofline is drawn against; bytes_per_second counts 3 × 8 B per element (no
/// write-allocate).
void BM_Triad(benchmark::State& state, int threads) {
  omp_set_num_threads(threads);
  const long n = 2L << 20;
  std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 2.0);
  for (auto _ : state) {
#pragma omp parallel for schedule(static)
    for (long k = 0; k < n; ++k) a[k] = b[k] + 0.5 * c[k];
    benchmark::DoNotOptimize(a.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * n * 24);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  granwave::bench::load_fixtures();
  const auto threads = split(std::getenv("GRANWAVE_BENCH_THREADS"), "1,2");
  struct Case {
    const char* name;
    Part part;
    bool friction;
  };
  const Case cases[] = {{"KickDrift/mu0.3", Part::kick_drift, true},   {"PairForces/mu0", Part::pair_forces, false},
                        {"PairForces/mu0.3", Part::pair_forces, true}, {"Accumulate/mu0.3", Part::accumulate, true},
                        {"Step/mu0", Part::step, false},               {"Step/mu0.3", Part::step, true},
                        {"Steps10/mu0.3", Part::steps10, true}};
  for (std::size_t k = 0; k < fixtures().size(); ++k)
    for (const Case& c : cases)
      for (const auto& t : threads) {
        const std::string name = std::string("Response/") + fixtures()[k].label + "/" + c.name + "/threads:" + t;
        benchmark::RegisterBenchmark(name.c_str(), BM_Response, k, c.part, c.friction, std::stoi(t))
            ->Unit(benchmark::kMicrosecond)
            ->UseRealTime();
      }
  for (const auto& t : threads)
    benchmark::RegisterBenchmark(("Triad/threads:" + t).c_str(), BM_Triad, std::stoi(t))
        ->Unit(benchmark::kMicrosecond)
        ->UseRealTime();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
