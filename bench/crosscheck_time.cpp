// granwave_lammps_crosscheck time: Engine::step on the run case, timed, and its final state against LAMMPS's.
#include "bench/lammps_crosscheck.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

#include "io/lammps.h"

namespace granwave::crosscheck {

namespace {

/// Reorders the grains along rows of cells of side 2 R_max (ids kept in `order`): what LAMMPS's
/// atom sorting does for cache locality; granwave keeps the preparation's random order.
void sort_spatially(CaseState& s, std::vector<std::size_t>& order) {
  Grains& g = s.grains;
  const std::size_t n = g.size();
  double rmax = 0.0;
  for (double r : g.radius) rmax = std::max(rmax, r);
  const double c = 2.0 * rmax;
  const long ncx = std::max(1L, static_cast<long>(s.box.lx / c));
  std::vector<long> key(n);
  for (std::size_t a = 0; a < n; ++a)
    key[a] = static_cast<long>(std::floor(g.y[a] / c)) * ncx +
             std::min(ncx - 1, static_cast<long>(std::floor(g.x[a] / c)));
  order.resize(n);
  for (std::size_t a = 0; a < n; ++a) order[a] = a;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t p, std::size_t q) { return key[p] < key[q]; });
  Grains out;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t a = order[k];
    out.add(g.x[a], g.y[a], g.radius[a], s.material.density, g.is_wall[a] != 0);
    out.vx[k] = g.vx[a];
    out.vy[k] = g.vy[a];
    out.omega[k] = g.omega[a];
  }
  g = std::move(out);
}

}  // namespace

int run_time(const std::string& dir, long steps, int threads, const std::string& lammps_final, double mu, bool sort) {
  if (threads > 0) omp_set_num_threads(threads);
  CaseState s = read_data(dir + "/run.data");
  if (mu >= 0.0) s.material.friction = mu;
  std::vector<std::size_t> order;  // order[k] = grain (id − 1) at index k
  if (sort) sort_spatially(s, order);
  RunEngine re(s);
  Engine& e = *re.engine;
  const double ke0 = e.kinetic_energy();
  const long builds0 = e.neighbors().builds;
  const std::clock_t c0 = std::clock();
  const auto t0 = std::chrono::steady_clock::now();
  for (long k = 0; k < steps; ++k) e.step();
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  const std::size_t n = e.grains().size();
  const int nt = omp_get_max_threads();
  std::printf("granwave loop time of %.6g on %d threads for %ld steps with %zu grains: %.4g particle-steps/s "
              "(mu %g%s; %.0f%% CPU use of %d threads)\n",
              secs, nt, steps, n, static_cast<double>(n) * steps / secs, s.material.friction,
              sort ? ", spatially sorted" : "", 100.0 * cpu / (secs * nt), nt);
  std::printf("  KE start %.9g J, end %.9g J; neighbour rebuilds during the run %ld; dt %.6g s\n", ke0,
              e.kinetic_energy(), e.neighbors().builds - builds0, e.timestep());
  if (!lammps_final.empty()) {
    const io::LammpsDump t = io::read_lammps_dump(lammps_final);
    const Grains& g = e.grains();
    const ContactTotals ct = contact_totals(e);
    std::vector<std::size_t> index_of(n);  // grain (id − 1) → our index
    for (std::size_t k = 0; k < n; ++k) index_of[sort ? order[k] : k] = k;
    const int cid = t.column("id"), cx = t.column("x"), cy = t.column("y"), cvx = t.column("vx"),
              cvy = t.column("vy"), cfx = t.column("fx"), cfy = t.column("fy");
    double dxm = 0, dvm = 0, vm = 0, dfm = 0, fm = 0, ke_l = 0;
    for (const auto& row : t.rows) {
      const std::size_t a = index_of[static_cast<std::size_t>(row[cid]) - 1];
      dxm = std::max(dxm, std::hypot(s.box.dx(g.x[a], row[cx]), s.box.dy(g.y[a], row[cy])));
      dvm = std::max(dvm, std::hypot(g.vx[a] - row[cvx], g.vy[a] - row[cvy]));
      vm = std::max(vm, std::hypot(row[cvx], row[cvy]));
      dfm = std::max(dfm, std::hypot(g.fx[a] - row[cfx], g.fy[a] - row[cfy]));
      fm = std::max(fm, std::hypot(row[cfx], row[cfy]));
      if (!g.is_wall[a]) ke_l += 0.5 * g.mass[a] * (row[cvx] * row[cvx] + row[cvy] * row[cvy]);
    }
    std::printf("  final state vs %s: max|dx| = %.3g <w>, max|dv|/max|v| = %.3g, max|dF|/max|F| = %.3g, "
                "KE(LAMMPS v, translation) %.9g J\n",
                lammps_final.c_str(), dxm / ct.mean_w, dvm / vm, dfm / fm, ke_l);
  }
  return 0;
}

}  // namespace granwave::crosscheck
