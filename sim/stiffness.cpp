#include "sim/stiffness.h"

#include <cmath>

#include "sim/contacts.h"
#include "sim/pair_loop.h"

namespace granwave {

DofMap make_dof_map(const Engine& e, bool with_rotation, const std::vector<std::uint8_t>* drop) {
  const Grains& g = e.grains();
  DofMap m;
  m.per_grain = with_rotation ? 3 : 2;
  m.dof.assign(g.size(), -1);
  if (drop) m.dropped = *drop;
  for (std::size_t a = 0; a < g.size(); ++a) {
    if (g.is_wall[a] || m.is_dropped(static_cast<int>(a))) continue;
    m.dof[a] = m.count++;
  }
  return m;
}

namespace {
/// The engine's touching pairs, first order about the engine's state (LinearContact): the
/// evaluator of the stiffness assembly. A pair out of the map (dropped grains, or two fixed ones)
/// has kn = fr = kt = 0 and `in` false.
struct StiffnessContact {
  struct Result {
    LinearContact lc;
    bool in;
  };
  using Tally = NoTally;
  const Engine* e;
  const DofMap* map;
  bool tangential;

  Result operator()(int p, Tally&) const {
    const Grains& g = e->grains();
    const NeighborList& nl = e->neighbors();
    const PairForces& pf = e->pair_forces();
    const int a = nl.i[p], b = nl.j[p];
    if (pf.fn[p] <= 0.0 || (map->dof[a] < 0 && map->dof[b] < 0) || map->is_dropped(a) || map->is_dropped(b))
      return {LinearContact{}, false};
    const double ra = g.radius[a], rb = g.radius[b];
    const ContactGeometry geo{pf.nx[p], pf.ny[p], pf.r[p], pf.w[p], effective_radius(ra, rb)};
    LinearContact lc = linear_contact(geo, pf.fn[p], ra, rb, e->law());
    if (!tangential) lc.kt = 0.0;
    return {lc, true};
  }
};
}  // namespace

Eigen::SparseMatrix<double> assemble_stiffness(const Engine& e, const DofMap& map, bool tangential) {
  const NeighborList& nl = e.neighbors();
  const int k = map.per_grain;
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(nl.size() * 4 * k * k);
  // The Jacobian rows of LinearContact::force over (x_a, y_a, θ_a, x_b, y_b, θ_b): the normal
  // spring sees d·n, the turning normal (−f/r) the transverse centre displacement, the tangential
  // spring the slip of the contact points at mid-overlap. H = Σ k rowᵀ row, so the force of
  // LinearContact is −H u, term by term.
  auto add = [&](int p, const StiffnessContact::Result& c) {
    if (!c.in) return;
    const LinearContact& lc = c.lc;
    const int dofs[2] = {map.dof[nl.i[p]], map.dof[nl.j[p]]};
    const double nx = lc.nx, ny = lc.ny, tx = -ny, ty = nx;
    const double jn[6] = {-nx, -ny, 0.0, nx, ny, 0.0};
    const double jt[6] = {-tx, -ty, 0.0, tx, ty, 0.0};
    const double js[6] = {-tx, -ty, -lc.la, tx, ty, -lc.lb};
    double h[6][6];
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) h[i][j] = lc.kn * jn[i] * jn[j] - lc.fr * jt[i] * jt[j] + lc.kt * js[i] * js[j];
    for (int ga = 0; ga < 2; ++ga) {
      if (dofs[ga] < 0) continue;
      for (int gb = 0; gb < 2; ++gb) {
        if (dofs[gb] < 0) continue;
        for (int i = 0; i < k; ++i)
          for (int j = 0; j < k; ++j) {
            const double v = h[3 * ga + i][3 * gb + j];
            if (v != 0.0) t.emplace_back(dofs[ga] * k + i, dofs[gb] * k + j, v);
          }
      }
    }
  };
  NoTally none;
  // One thread fills the one triplet list: a team of its own, so the loop stays serial even when
  // the caller is itself inside a parallel region (e.g. realisations run side by side).
#pragma omp parallel num_threads(1)
  pair_loop(static_cast<int>(nl.size()), StiffnessContact{&e, &map, tangential}, add, none);
  Eigen::SparseMatrix<double> K(map.size(), map.size());
  K.setFromTriplets(t.begin(), t.end());
  return K;
}

double max_frequency_bound(const Engine& e, bool friction) {
  const Grains& g = e.grains();
  std::vector<std::uint8_t> none(g.size(), 0);
  // All grains, walls included as if mobile: a bound for every grain's rows.
  DofMap map;
  map.per_grain = friction ? 3 : 2;
  map.dof.resize(g.size());
  for (std::size_t a = 0; a < g.size(); ++a) map.dof[a] = map.count++;
  const Eigen::SparseMatrix<double> K = assemble_stiffness(e, map, friction);
  const int k = map.per_grain;
  auto inertia = [&](int row) {
    const int a = row / k;
    return (row % k == 2) ? g.inertia[a] : g.mass[a];
  };
  std::vector<double> rowsum(K.rows(), 0.0);
  for (int c = 0; c < K.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(K, c); it; ++it)
      rowsum[it.row()] += std::abs(it.value()) / std::sqrt(inertia(it.row()) * inertia(it.col()));
  double m = 0.0;
  for (double r : rowsum) m = std::max(m, r);
  return std::sqrt(m);
}

double safe_timestep(const Engine& e, double dt_safety) {
  return dt_safety * 2.0 * M_PI / max_frequency_bound(e, e.options().friction);
}

}  // namespace granwave
