#include "sim/stiffness.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "sim/contacts.h"
#include "sim/pair_loop.h"

namespace granwave {

DofMap make_dof_map(const Grains& g, bool with_rotation, const std::vector<std::uint8_t>* drop,
                    const std::vector<int>* order) {
  DofMap m;
  m.per_grain = with_rotation ? 3 : 2;
  m.dof.assign(g.size(), -1);
  if (drop) m.dropped = *drop;
  const int n = static_cast<int>(g.size());
  for (int q = 0; q < n; ++q) {
    const int a = order ? (*order)[q] : q;
    if (g.is_wall[a] || m.is_dropped(a)) continue;
    m.dof[a] = m.count++;
  }
  return m;
}

namespace {
/// A network's contacts to first order, one slot per pair: what the assembly reads.
struct LinearNetwork {
  const NeighborList* pairs = nullptr;
  std::vector<LinearContact> contact;  ///< per pair; kt = 0 without tangential springs
  std::vector<std::uint8_t> in;        ///< 1 = a touching pair of the network, 0 = left out
};

/// The network's touching pairs, first order about its state (LinearContact): the evaluator of
/// the stiffness assembly. A pair out of the map (dropped grains, or two fixed ones) has
/// kn = fr = kt = 0 and `in` false.
struct StiffnessContact {
  struct Result {
    LinearContact lc;
    bool in;
  };
  using Tally = NoTally;
  const ContactNetwork* net;
  const Grains* g;
  const HertzMindlin* law;
  const DofMap* map;
  bool tangential;

  Result operator()(int p, Tally&) const {
    const ContactNetwork& c = *net;
    const int a = c.pairs.i[p], b = c.pairs.j[p];
    if (!c.touching(p) || (map->dof[a] < 0 && map->dof[b] < 0) || map->is_dropped(a) || map->is_dropped(b))
      return {LinearContact{}, false};
    const ContactGeometry geo{c.nx[p], c.ny[p], c.r[p], c.w[p], c.reff[p]};
    LinearContact lc = linear_contact(geo, c.fn[p], g->radius[a], g->radius[b], *law);
    if (!tangential) lc.kt = 0.0;
    return {lc, true};
  }
};

/// One contact's Hessian over (x_a, y_a, θ_a, x_b, y_b, θ_b), row-major (h[6 i + j]): the Jacobian rows of
/// LinearContact::force (the normal spring sees d·n, the turning normal (−f/r) the transverse
/// centre displacement, the tangential spring the slip of the contact points at mid-overlap), and
/// H = Σ k rowᵀ row, so the force of LinearContact is −H u, term by term.
void contact_hessian(const LinearContact& lc, std::array<double, 36>& h) {
  const double nx = lc.nx, ny = lc.ny, tx = -ny, ty = nx;
  const double jn[6] = {-nx, -ny, 0.0, nx, ny, 0.0};
  const double jt[6] = {-tx, -ty, 0.0, tx, ty, 0.0};
  const double js[6] = {-tx, -ty, -lc.la, tx, ty, -lc.lb};
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) h[6 * i + j] = lc.kn * jn[i] * jn[j] - lc.fr * jt[i] * jt[j] + lc.kt * js[i] * js[j];
}

Eigen::SparseMatrix<double> assemble_linear(const LinearNetwork& net, const DofMap& map);
}  // namespace

Eigen::SparseMatrix<double> assemble_stiffness(const ContactNetwork& net, const Grains& g, const HertzMindlin& law,
                                               const DofMap& map, bool tangential) {
  const int np = static_cast<int>(net.size());
  // Each pair's linearised contact in its own slot (the pair loop, serial: a team of its own, so
  // the caller may itself be inside a parallel region, e.g. realisations run side by side).
  LinearNetwork lin;
  lin.pairs = &net.pairs;
  lin.contact.resize(np);
  lin.in.resize(np);
  NoTally none;
#pragma omp parallel num_threads(1)
  pair_loop(np, StiffnessContact{&net, &g, &law, &map, tangential},
            [&](int p, const StiffnessContact::Result& c) {
              lin.contact[p] = c.lc;
              lin.in[p] = c.in;
            },
            none);
  return assemble_linear(lin, map);
}

AffineLoad affine_strain_load(const ContactNetwork& net, const Grains& g, const HertzMindlin& law, const DofMap& map,
                              bool tangential, double exx, double eyy, double exy) {
  AffineLoad out;
  out.gradient = Eigen::VectorXd::Zero(map.size());
  const int k = map.per_grain;
  for (std::size_t p = 0; p < net.size(); ++p) {
    const int a = net.pairs.i[p], b = net.pairs.j[p];
    if (!net.touching(p) || map.is_dropped(a) || map.is_dropped(b)) continue;
    const ContactGeometry geo{net.nx[p], net.ny[p], net.r[p], net.w[p], net.reff[p]};
    LinearContact lc = linear_contact(geo, net.fn[p], g.radius[a], g.radius[b], law);
    if (!tangential) lc.kt = 0.0;
    std::array<double, 36> h;
    contact_hessian(lc, h);
    const double bx = net.r[p] * net.nx[p], by = net.r[p] * net.ny[p];  // branch vector [m]
    const double v[6] = {0.0, 0.0, 0.0, exx * bx + exy * by, exy * bx + eyy * by, 0.0};
    double hv[6] = {};
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) hv[i] += h[6 * i + j] * v[j];
    double e = 0.0;
    for (int i = 0; i < 6; ++i) e += 0.5 * v[i] * hv[i];
    out.energy += e;
    for (int s = 0; s < 2; ++s) {
      const int d = map.dof[s == 0 ? a : b];
      if (d < 0) continue;
      for (int i = 0; i < k; ++i) out.gradient[d * k + i] += hv[3 * s + i];
    }
  }
  return out;
}

namespace {
/// K from the linearised contacts (pairs neither of whose grains is in the map contribute nothing).
Eigen::SparseMatrix<double> assemble_linear(const LinearNetwork& net, const DofMap& map) {
  const NeighborList& nl = *net.pairs;
  const int np = static_cast<int>(nl.size());
  const int k = map.per_grain;
  const int n = map.count;
  // A pair of the network with at least one grain in the map (and none dropped) adds its blocks.
  auto adds = [&](int p) {
    const int a = nl.i[p], b = nl.j[p];
    return net.in[p] && (map.dof[a] >= 0 || map.dof[b] >= 0) && !map.is_dropped(a) && !map.is_dropped(b);
  };

  // Each contact's Hessian once, for the four blocks it adds to.
  std::vector<int> slot(np, -1);
  int nin = 0;
  for (int p = 0; p < np; ++p)
    if (adds(p)) slot[p] = nin++;
  std::vector<std::array<double, 36>> hess(nin);
  for (int p = 0; p < np; ++p)
    if (slot[p] >= 0) contact_hessian(net.contact[p], hess[slot[p]]);

  // K straight in compressed columns, no triplets to sort: block column d (grain grain_of[d])
  // holds the blocks of the grain itself and of its mobile neighbours in the network, in
  // ascending number, as Eigen and CHOLMOD expect. The diagonal block sums the grain's contacts
  // in pair order (its adjacency), the order the triplet sum had, so K keeps the same bits.
  std::vector<int> grain_of(n);
  for (std::size_t a = 0; a < map.dof.size(); ++a)
    if (map.dof[a] >= 0) grain_of[map.dof[a]] = static_cast<int>(a);
  struct Block {
    int dof, pair;  ///< row block's number; the pair, −1 for the diagonal
  };
  std::vector<int> block_first(n + 1, 0);
  std::vector<Block> blocks;
  blocks.reserve(n + 2 * static_cast<std::size_t>(nin));
  for (int d = 0; d < n; ++d) {
    const int a = grain_of[d];
    const std::size_t start = blocks.size();
    blocks.push_back({d, -1});
    for (int q = nl.adj_first[a]; q < nl.adj_first[a + 1]; ++q) {
      const int p = nl.adj_pair[q];
      const int other = nl.i[p] == a ? nl.j[p] : nl.i[p];
      if (slot[p] >= 0 && map.dof[other] >= 0) blocks.push_back({map.dof[other], p});
    }
    std::sort(blocks.begin() + start, blocks.end(), [](const Block& x, const Block& y) { return x.dof < y.dof; });
    block_first[d + 1] = static_cast<int>(blocks.size());
  }
  Eigen::SparseMatrix<double> K(map.size(), map.size());
  K.resizeNonZeros(static_cast<Eigen::Index>(blocks.size()) * k * k);
  int* outer = K.outerIndexPtr();
  int* inner = K.innerIndexPtr();
  double* value = K.valuePtr();
  outer[0] = 0;
  auto h = [&](int p, int i, int j) { return hess[slot[p]][6 * i + j]; };
  for (int d = 0; d < n; ++d) {
    const int a = grain_of[d];
    const int nb = block_first[d + 1] - block_first[d];
    // Column j of the grain holds nb·k entries, k per block.
    for (int j = 0; j < k; ++j) outer[d * k + j + 1] = outer[d * k + j] + nb * k;
    for (int bq = block_first[d]; bq < block_first[d + 1]; ++bq) {
      const Block& blk = blocks[bq];
      double v[3][3] = {};  // [row i][column j] of the block
      if (blk.pair < 0) {
        for (int q = nl.adj_first[a]; q < nl.adj_first[a + 1]; ++q) {
          const int p = nl.adj_pair[q];
          if (slot[p] < 0) continue;
          const int s = nl.i[p] == a ? 0 : 3;
          for (int i = 0; i < k; ++i)
            for (int jj = 0; jj < k; ++jj) v[i][jj] += h(p, s + i, s + jj);
        }
      } else {
        const int sc = nl.i[blk.pair] == a ? 0 : 3, sr = 3 - sc;
        for (int i = 0; i < k; ++i)
          for (int jj = 0; jj < k; ++jj) v[i][jj] = h(blk.pair, sr + i, sc + jj);
      }
      const int off = (bq - block_first[d]) * k;
      for (int j = 0; j < k; ++j)
        for (int i = 0; i < k; ++i) {
          inner[outer[d * k + j] + off + i] = blk.dof * k + i;
          value[outer[d * k + j] + off + i] = v[i][j];
        }
    }
  }
  return K;
}

/// All grains, walls included as if mobile: the map of a bound for every grain's rows.
DofMap every_grain(std::size_t n, bool friction) {
  DofMap map;
  map.per_grain = friction ? 3 : 2;
  map.dof.resize(n);
  for (std::size_t a = 0; a < n; ++a) map.dof[a] = map.count++;
  return map;
}

double gershgorin_bound(const Grains& g, const DofMap& map, const Eigen::SparseMatrix<double>& K) {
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
}  // namespace

double max_frequency_bound(const ContactNetwork& net, const Grains& g, const HertzMindlin& law, bool friction) {
  const DofMap map = every_grain(g.size(), friction);
  return gershgorin_bound(g, map, assemble_stiffness(net, g, law, map, friction));
}

double safe_timestep(const ContactNetwork& net, const Grains& g, const HertzMindlin& law, bool friction,
                     double dt_safety) {
  return dt_safety * 2.0 * M_PI / max_frequency_bound(net, g, law, friction);
}

}  // namespace granwave
