#include "sim/stiffness.h"

#include <cmath>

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

Eigen::SparseMatrix<double> assemble_stiffness(const Engine& e, const DofMap& map, bool tangential) {
  const Grains& g = e.grains();
  const NeighborList& nl = e.neighbors();
  const PairForces& pf = e.pair_forces();
  const HertzMindlin& law = e.law();
  const int k = map.per_grain;
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(nl.size() * 4 * k * k);
  for (std::size_t p = 0; p < nl.size(); ++p) {
    if (pf.fn[p] <= 0.0) continue;
    const int a = nl.i[p], b = nl.j[p];
    const int da = map.dof[a], db = map.dof[b];
    if ((da < 0 && db < 0) || map.is_dropped(a) || map.is_dropped(b)) continue;
    const double ra = g.radius[a], rb = g.radius[b];
    const double r = pf.r[p];
    const double w = 0.5 * (ra + rb - r);
    const double reff = 2.0 * ra * rb / (ra + rb);
    const double nx = pf.nx[p], ny = pf.ny[p];
    const double kn = law.normal_stiffness_r(w, reff);
    const double fr = pf.fn[p] / r;
    // Generalised coordinates per grain: (x, y[, θ]). The relative displacement of b's contact
    // point w.r.t. a's is d = u_b − u_a − (θ_a r_a + θ_b r_b) t; the normal spring sees d·n plus
    // the geometric (−f/r) term on the transverse centre displacement; the tangential spring
    // (when asked) sees d·t.
    const double tx = -ny, ty = nx;
    // The contact's local Hessian over (x_a, y_a, θ_a, x_b, y_b, θ_b) from three strain rows.
    double jn[6] = {-nx, -ny, 0.0, nx, ny, 0.0};
    double jt[6] = {-tx, -ty, 0.0, tx, ty, 0.0};           // centre transverse
    double js[6] = {-tx, -ty, -(ra - w), tx, ty, -(rb - w)};  // slip of the contact points (mid-overlap)
    const double kt = tangential ? law.tangential_stiffness(w, reff) : 0.0;
    double h[6][6];
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) h[i][j] = kn * jn[i] * jn[j] - fr * jt[i] * jt[j] + kt * js[i] * js[j];
    const int dofs[2] = {da, db};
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
  }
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
