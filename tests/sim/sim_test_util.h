#pragma once
/// Small shared fixtures for the sim tests: tiny prepared packings (cached per process, since a
/// preparation costs far more than the checks made on it), random velocities, sums.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <omp.h>
#include <tuple>

#include "sim/contact_law.h"
#include "sim/engine.h"
#include "sim/grains.h"
#include "sim/prepare.h"
#include "sim/random.h"

namespace granwave::test {

/// Runs the enclosed code on one OpenMP thread: these systems are far too small to gain from
/// threads, and on a loaded machine spinning threads make them many times slower.
class SingleThread {
 public:
  SingleThread() : saved_(omp_get_max_threads()) { omp_set_num_threads(1); }
  ~SingleThread() { omp_set_num_threads(saved_); }
  SingleThread(const SingleThread&) = delete;
  SingleThread& operator=(const SingleThread&) = delete;

 private:
  int saved_;
};

/// The paper's material (glass: G = 29 GPa, ν = 0.2, μ_f = 0.3, ρ = 2500 kg/m³).
inline Material glass() { return Material{}; }

/// A small jammed frictionless packing from the real preparation, periodic in x and y unless
/// `walls`. Cached by (n, seed, walls, pressure) so tests in one binary share the cost.
inline const Packing& small_packing(int n, std::uint64_t seed = 1, bool walls = false, double pressure = 2e3) {
  static std::map<std::tuple<int, std::uint64_t, bool, double>, Packing> cache;
  const auto key = std::make_tuple(n, seed, walls, pressure);
  auto it = cache.find(key);
  if (it == cache.end()) {
    PackingSpec spec;
    spec.n_grains = n;
    spec.seed = seed;
    spec.walls = walls;
    spec.pressure = pressure;
    SingleThread one;
    it = cache.emplace(key, prepare_packing(spec, glass())).first;
  }
  return it->second;
}

/// The mobile, non-rattler grain nearest the centre of the box: where the point force goes.
inline int central_grain(const Packing& pk) { return granwave::central_grain(pk.grains, pk.box, pk.rattler); }

/// A number as text in %.6g, for RecordProperty (std::to_string would print 0.000000).
inline std::string sci(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

/// Uniform in [−1, 1).
inline double symmetric(Random& rng) { return 2.0 * rng.uniform() - 1.0; }

/// Random velocities of magnitude up to v [m/s] and spins up to v / R [rad/s] on mobile grains,
/// with the mean momentum removed (so a periodic box does not drift).
inline void randomize_velocities(Grains& g, double v, std::uint64_t seed, bool spin) {
  Random rng(seed);
  double px = 0.0, py = 0.0, m = 0.0;
  for (std::size_t a = 0; a < g.size(); ++a) {
    if (g.is_wall[a]) continue;
    g.vx[a] = v * symmetric(rng);
    g.vy[a] = v * symmetric(rng);
    g.omega[a] = spin ? v / g.radius[a] * symmetric(rng) : 0.0;
    px += g.mass[a] * g.vx[a];
    py += g.mass[a] * g.vy[a];
    m += g.mass[a];
  }
  for (std::size_t a = 0; a < g.size(); ++a) {
    if (g.is_wall[a]) continue;
    g.vx[a] -= px / m;
    g.vy[a] -= py / m;
  }
}

}  // namespace granwave::test
