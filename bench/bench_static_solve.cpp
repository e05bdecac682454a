/// Google Benchmark of the static response K u = f (issue: which solver, by measurement).
///
/// Packings: bench/bench_packings.h. For each packing, frictionless (2 unknowns per grain) and
/// frictional (3, with rotations), on one thread:
/// - StaticSolve/granwave: solve_static_response and ResponseEngine::set_linear_response, as
///   `granwave run` calls them (the span it records as static_solve_s), with the wall time of each
///   part per solve in ms as counters (CPU time of the thread, sim/static_solve.h): network (pair
///   list and contact forces of the reference), assemble (K), order (fill-reducing ordering,
///   symbolic analysis), factor, solve (the first one), refine (iterative refinement), load
///   (set_linear_response), and `cpu` the process CPU time of the whole;
/// - StaticSolve/<ordering>_<factorisation>: the same with each grain ordering (index, AMD,
///   METIS: sim/static_solve.h) and each factorisation (Eigen's simplicial LDLᵀ, CHOLMOD's
///   supernodal LLᵀ), granwave's choice among them made by these figures;
/// - Factor/<solver>: factorisation and one solve of the same assembled K, for Eigen's
///   SimplicialLDLT (AMD ordering), CHOLMOD's supernodal LLᵀ and simplicial LDLᵀ (with
///   GRANWAVE_HAVE_CHOLMOD, Debian libsuitesparse-dev), and conjugate gradients with an incomplete
///   Cholesky preconditioner to a relative residual of 1e-12; with GRANWAVE_HAVE_METIS (Debian
///   libmetis-dev), SimplicialLDLT with METIS's nested-dissection ordering instead of AMD.
/// The counter `residual` is ‖K u − f‖/‖f‖: every solver must reach round-off to count.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <ctime>
#include <fstream>
#include <malloc.h>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#ifdef GRANWAVE_HAVE_CHOLMOD
#include <Eigen/CholmodSupport>
#endif
#ifdef GRANWAVE_HAVE_METIS
#include <iostream>  // Eigen/MetisSupport uses std::cerr without including it
#include <Eigen/MetisSupport>
#endif

#include "bench/bench_packings.h"
#include "sim/response.h"
#include "sim/static_solve.h"
#include "sim/stiffness.h"

using namespace granwave;
using granwave::bench::fixtures;

namespace {

/// The system of one packing: K of the network without rattlers, f a downward force at the centre.
struct System {
  Eigen::SparseMatrix<double> K;
  Eigen::VectorXd f;
  PointForce force;
  std::vector<std::uint8_t> rattlers;
};

System make_system(const Packing& pk, bool friction) {
  System s;
  Material m;
  m.friction = friction ? 0.3 : 0.0;
  measure_packing(pk.grains, pk.box, m, 2, &s.rattlers);
  const int centre = central_grain(pk.grains, pk.box, s.rattlers);
  s.force = {centre, 0.0, -1e-6 * pk.stats.mean_force};
  const HertzMindlin law(m);
  const ContactNetwork net = contact_network(pk.grains, pk.box, law, default_skin(pk.grains));
  const StaticSolution sol = solve_static_response(net, pk.grains, law, friction, s.force, s.rattlers);
  const DofMap map = make_dof_map(pk.grains, friction, &sol.dropped);
  s.K = assemble_stiffness(net, pk.grains, law, map, friction);
  s.f = Eigen::VectorXd::Zero(s.K.rows());
  s.f[map.per_grain * map.dof[centre] + 1] = s.force.fy;
  return s;
}

/// CPU seconds of the calling thread (as the parts in StaticTiming).
double thread_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// supernodal_from and ordering as solve_static_response takes them (−1, automatic: granwave's
/// choice).
void BM_Granwave(benchmark::State& state, std::size_t fixture, bool friction, long supernodal_from,
                 GrainOrdering ordering) {
  omp_set_num_threads(1);
  const Packing& pk = fixtures()[fixture].packing;
  const System sys = make_system(pk, friction);
  Material m;
  m.friction = friction ? 0.3 : 0.0;
  EngineOptions o;
  o.friction = friction;
  o.dt = 1.0;
  ResponseEngine eng(pk.grains, pk.box, m, o);
  eng.set_point_force(sys.force);
  double residual = 0.0;
  int refinements = 0;
  StaticTiming sum;
  double load = 0.0, cpu = 0.0;
  for (auto _ : state) {
    const std::clock_t c0 = std::clock();
    const StaticSolution s =
        solve_static_response(pk.grains, pk.box, m, friction, sys.force, sys.rattlers, supernodal_from, ordering);
    const double t0 = thread_seconds();
    eng.set_linear_response(s);
    load += thread_seconds() - t0;
    cpu += static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    residual = s.residual;
    refinements = s.refinements;
    for (auto [total, part] : {std::pair{&sum.network, s.seconds.network}, {&sum.assemble, s.seconds.assemble},
                               {&sum.order, s.seconds.order}, {&sum.factor, s.seconds.factor},
                               {&sum.solve, s.seconds.solve}, {&sum.refine, s.seconds.refine}})
      *total += part;
    benchmark::DoNotOptimize(eng.fx.data());
  }
  state.counters["unknowns"] = static_cast<double>(sys.K.rows());
  state.counters["residual"] = residual;
  state.counters["refinements"] = refinements;
  const double ms = 1e3 / static_cast<double>(state.iterations());
  for (auto [name, total] : {std::pair{"network", sum.network}, {"assemble", sum.assemble}, {"order", sum.order},
                             {"factor", sum.factor}, {"solve", sum.solve}, {"refine", sum.refine}, {"load", load},
                             {"cpu", cpu}})
    state.counters[name] = total * ms;
}

template <class Solver>
void BM_Factor(benchmark::State& state, std::size_t fixture, bool friction) {
  omp_set_num_threads(1);
  const System sys = make_system(fixtures()[fixture].packing, friction);
  Eigen::VectorXd u;
  for (auto _ : state) {
    Solver solver;
    if constexpr (std::is_base_of_v<Eigen::IterativeSolverBase<Solver>, Solver>) solver.setTolerance(1e-12);
    solver.compute(sys.K);
    u = solver.solve(sys.f);
    benchmark::DoNotOptimize(u.data());
  }
  state.counters["unknowns"] = static_cast<double>(sys.K.rows());
  state.counters["nonzeros"] = static_cast<double>(sys.K.nonZeros());
  state.counters["residual"] = (sys.K * u - sys.f).norm() / sys.f.norm();
}

using Matrix = Eigen::SparseMatrix<double>;
using IcCg = Eigen::ConjugateGradient<Matrix, Eigen::Lower | Eigen::Upper, Eigen::IncompleteCholesky<double>>;

}  // namespace

int main(int argc, char** argv) {
  // As granwave itself does (cli/main.cpp): large blocks from the heap, freed memory kept, so the
  // parts are not timed with a page fault per fresh 4 kB (which the first-run part pays for all).
  mallopt(M_MMAP_THRESHOLD, 1 << 30);  // [B]
  mallopt(M_TRIM_THRESHOLD, 1 << 30);  // [B]
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  granwave::bench::load_fixtures();
  // The machine's load beside the figures: timings on a loaded machine are noise.
  std::ifstream loadavg("/proc/loadavg");
  std::string la1, la5, la15;
  loadavg >> la1 >> la5 >> la15;
  benchmark::AddCustomContext("load average", la1 + " " + la5 + " " + la15);
  for (std::size_t k = 0; k < fixtures().size(); ++k)
    for (int friction : {0, 1}) {
      const std::string tail = "/" + fixtures()[k].label + (friction ? "/frictional" : "/frictionless");
      auto reg = [&](const std::string& name, auto fn, auto... args) {
        benchmark::RegisterBenchmark((name + tail).c_str(), fn, k, friction != 0, args...)
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
      };
      reg("StaticSolve/granwave", BM_Granwave, -1L, GrainOrdering::automatic);
      for (auto [oname, how] : {std::pair{"index", GrainOrdering::index}, {"amd", GrainOrdering::amd},
                                {"metis", GrainOrdering::metis}})
        for (auto [sname, from] : {std::pair{"simplicial", 1L << 40}, {"supernodal", 0L}})
          reg(std::string("StaticSolve/") + oname + "_" + sname, BM_Granwave, from, how);
      reg("Factor/EigenSimplicialLDLT", BM_Factor<Eigen::SimplicialLDLT<Matrix>>);
#ifdef GRANWAVE_HAVE_METIS
      reg("Factor/EigenSimplicialLDLT_Metis", BM_Factor<Eigen::SimplicialLDLT<Matrix, Eigen::Lower, Eigen::MetisOrdering<int>>>);
#endif
#ifdef GRANWAVE_HAVE_CHOLMOD
      reg("Factor/CholmodSupernodalLLT", BM_Factor<Eigen::CholmodSupernodalLLT<Matrix>>);
      reg("Factor/CholmodSimplicialLDLT", BM_Factor<Eigen::CholmodSimplicialLDLT<Matrix>>);
#endif
      reg("Factor/ConjugateGradientIC", BM_Factor<IcCg>);
    }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
