#include "sim/neighbor_list.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/interrupt.h"

namespace granwave {

void build_neighbor_list(const Grains& g, const Box& box, double skin, NeighborList& list, bool stoppable) {
  const int n = static_cast<int>(g.size());
  double rmax = 0.0;
  for (double r : g.radius) rmax = std::max(rmax, r);
  const double reach = 2.0 * rmax + skin;
  // Cell list: at least 3 cells per periodic direction so the 3×3 stencil holds distinct cells.
  int ncx = std::max(1, static_cast<int>(std::floor(box.lx / reach)));
  double ymin = 0.0, ymax = box.ly;
  if (!box.periodic_y) {
    for (int a = 0; a < n; ++a) {
      ymin = std::min(ymin, g.y[a] - reach);
      ymax = std::max(ymax, g.y[a] + reach);
    }
  }
  const double hy = ymax - ymin;
  int ncy = std::max(1, static_cast<int>(std::floor(hy / reach)));
  const bool small_x = ncx < 3, small_y = ncy < 3;
  const double cx = box.lx / ncx, cy = hy / ncy;

  std::vector<int> cell_of(n), cell_count(ncx * ncy + 1, 0);
  for (int a = 0; a < n; ++a) {
    int ix = static_cast<int>(std::floor(box.wrap_x(g.x[a]) / cx));
    int iy = static_cast<int>(std::floor((box.wrap_y(g.y[a]) - ymin) / cy));
    ix = std::clamp(ix, 0, ncx - 1);
    iy = std::clamp(iy, 0, ncy - 1);
    cell_of[a] = iy * ncx + ix;
    ++cell_count[cell_of[a] + 1];
  }
  for (int c = 0; c < ncx * ncy; ++c) cell_count[c + 1] += cell_count[c];
  std::vector<int> cell_members(n), fill(cell_count.begin(), cell_count.end() - 1);
  for (int a = 0; a < n; ++a) cell_members[fill[cell_of[a]]++] = a;  // ascending within a cell

  // Per-grain neighbour lists, built in parallel, each sorted by j: deterministic.
  // An exception cannot leave an OpenMP region: a raised flag makes every thread skip the rest of
  // its grains (one relaxed load per grain), and the throw follows the region.
  std::vector<std::vector<int>> partners(n);
  const int slow_ms = stoppable ? test_slow_loop_ms("neighbor_list") : 0;
#pragma omp parallel for schedule(dynamic, 256)
  for (int a = 0; a < n; ++a) {
    if (stoppable && interrupt_requested()) continue;
    test_sleep_ms(slow_ms);
    auto& out = partners[a];
    const int ix = cell_of[a] % ncx, iy = cell_of[a] / ncx;
    int visited[9];
    int nvisited = 0;
    for (int ddy = -1; ddy <= 1; ++ddy) {
      int jy = iy + ddy;
      if (box.periodic_y) {
        jy = (jy + ncy) % ncy;
      } else if (jy < 0 || jy >= ncy) {
        continue;
      }
      for (int ddx = -1; ddx <= 1; ++ddx) {
        const int jx = (ix + ddx + ncx) % ncx;
        const int c = jy * ncx + jx;
        if ((small_x || small_y) && std::find(visited, visited + nvisited, c) != visited + nvisited) continue;
        visited[nvisited++] = c;
        for (int k = cell_count[c]; k < cell_count[c + 1]; ++k) {
          const int b = cell_members[k];
          if (b <= a) continue;
          if (g.is_wall[a] && g.is_wall[b]) continue;
          const double ddx_ = box.dx(g.x[a], g.x[b]);
          const double ddy_ = box.dy(g.y[a], g.y[b]);
          const double cut = g.radius[a] + g.radius[b] + skin;
          if (ddx_ * ddx_ + ddy_ * ddy_ < cut * cut) out.push_back(b);
        }
      }
    }
    std::sort(out.begin(), out.end());
  }
  if (stoppable) throw_if_interrupted();

  // Assemble the CSR, carrying the tangential history by merging old and new sorted rows.
  std::vector<int> first(n + 1, 0);
  for (int a = 0; a < n; ++a) first[a + 1] = first[a] + static_cast<int>(partners[a].size());
  const int npairs = first[n];
  std::vector<int> pi(npairs), pj(npairs);
  std::vector<double> ft(npairs, 0.0);
  const bool carry = !list.ft.empty() && static_cast<int>(list.first.size()) == n + 1;
#pragma omp parallel for schedule(static)
  for (int a = 0; a < n; ++a) {
    int old = carry ? list.first[a] : 0;
    const int old_end = carry ? list.first[a + 1] : 0;
    for (int k = first[a], m = 0; k < first[a + 1]; ++k, ++m) {
      pi[k] = a;
      pj[k] = partners[a][m];
      if (carry) {
        while (old < old_end && list.j[old] < pj[k]) ++old;
        if (old < old_end && list.j[old] == pj[k]) ft[k] = list.ft[old];
      }
    }
  }
  list.first = std::move(first);
  list.i = std::move(pi);
  list.j = std::move(pj);
  list.ft = std::move(ft);

  // Adjacency (pair, sign) per grain, in pair order: the force sum on a grain has a fixed order.
  std::vector<int> deg(n + 1, 0);
  for (int p = 0; p < npairs; ++p) {
    ++deg[list.i[p] + 1];
    ++deg[list.j[p] + 1];
  }
  for (int a = 0; a < n; ++a) deg[a + 1] += deg[a];
  list.adj_first = deg;
  list.adj_pair.assign(2 * npairs, 0);
  list.adj_sign.assign(2 * npairs, 0);
  std::vector<int> pos(deg.begin(), deg.end() - 1);
  for (int p = 0; p < npairs; ++p) {
    int a = list.i[p], b = list.j[p];
    list.adj_pair[pos[a]] = p;
    list.adj_sign[pos[a]++] = -1;
    list.adj_pair[pos[b]] = p;
    list.adj_sign[pos[b]++] = +1;
  }
  list.x_built = g.x;
  list.y_built = g.y;
  list.skin = skin;
  ++list.builds;
}

bool needs_rebuild(const Grains& g, const Box& box, const NeighborList& list) {
  if (list.x_built.size() != g.size()) return true;
  const double lim2 = 0.25 * list.skin * list.skin;
  const int n = static_cast<int>(g.size());
  int moved = 0;
#pragma omp parallel for reduction(| : moved) schedule(static)
  for (int a = 0; a < n; ++a) {
    const double ddx = box.dx(list.x_built[a], g.x[a]);
    const double ddy = box.dy(list.y_built[a], g.y[a]);
    if (ddx * ddx + ddy * ddy > lim2) moved = 1;
  }
  return moved != 0;
}

}  // namespace granwave
