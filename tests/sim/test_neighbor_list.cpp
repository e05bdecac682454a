// The Verlet pair list (sim/neighbor_list.h) against brute force over all periodic images,
// its CSR/adjacency invariants, the carried tangential history and the rebuild criterion.
#include "sim/neighbor_list.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

#include "sim/random.h"

namespace {

using namespace granwave;

constexpr double kRs = 0.09e-3, kRl = 0.11e-3;  // [m]

/// N random grains (overlaps allowed: the list is geometry only) in a box lx × ly.
Grains random_grains(int n, const Box& box, std::uint64_t seed, double wall_fraction = 0.0) {
  Random rng(seed);
  Grains g;
  for (int a = 0; a < n; ++a) {
    const double x = rng.uniform() * box.lx;
    const double y = rng.uniform() * box.ly;
    g.add(x, y, rng.uniform() < 0.5 ? kRs : kRl, 2500.0, rng.uniform() < wall_fraction);
  }
  return g;
}

/// Smallest distance over the 9 images (3 in x only when y is bounded).
double brute_distance(const Grains& g, const Box& box, int a, int b) {
  double best = std::numeric_limits<double>::max();
  for (int kx = -1; kx <= 1; ++kx)
    for (int ky = -1; ky <= 1; ++ky) {
      if (!box.periodic_y && ky != 0) continue;
      const double dx = g.x[b] + kx * box.lx - g.x[a];
      const double dy = g.y[b] + ky * box.ly - g.y[a];
      best = std::min(best, std::hypot(dx, dy));
    }
  return best;
}

/// Checks the list against brute force: the pairs (i < j, not both walls) closer than
/// R_i + R_j + skin, exactly. Pairs within 1e-12 relative of the cut could go either way by
/// round-off (the list computes the distance differently); they are skipped and counted.
void expect_matches_brute_force(const Grains& g, const Box& box, double skin, const NeighborList& nl) {
  std::set<std::pair<int, int>> listed;
  for (std::size_t p = 0; p < nl.size(); ++p) {
    EXPECT_LT(nl.i[p], nl.j[p]);
    EXPECT_TRUE(listed.emplace(nl.i[p], nl.j[p]).second) << "duplicate pair " << nl.i[p] << "," << nl.j[p];
  }
  const int n = static_cast<int>(g.size());
  int expected = 0, borderline = 0;
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) {
      const double cut = g.radius[a] + g.radius[b] + skin;
      const double d = brute_distance(g, box, a, b);
      if (std::abs(d - cut) < 1e-12 * cut) {
        ++borderline;
        listed.erase({a, b});
        continue;
      }
      const bool want = d < cut && !(g.is_wall[a] && g.is_wall[b]);
      const bool have = listed.erase({a, b}) > 0;
      expected += want;
      EXPECT_EQ(have, want) << "pair " << a << "," << b << " at " << d << " m, cut " << cut << " m";
    }
  EXPECT_TRUE(listed.empty()) << listed.size() << " listed pairs are not pairs at all";
  EXPECT_EQ(borderline, 0);
  EXPECT_GT(expected, 0);
}

/// CSR by i then j, and the (pair, sign) adjacency of each grain in pair order, so ending with the
/// grain's own pairs [first[a], first[a+1]) (the force sums of Engine and ResponseEngine rely on it).
void expect_consistent_layout(const Grains& g, const NeighborList& nl) {
  const int n = static_cast<int>(g.size());
  ASSERT_EQ(nl.first.size(), static_cast<std::size_t>(n + 1));
  ASSERT_EQ(static_cast<std::size_t>(nl.first[n]), nl.size());
  for (int a = 0; a < n; ++a)
    for (int p = nl.first[a]; p < nl.first[a + 1]; ++p) {
      EXPECT_EQ(nl.i[p], a);
      if (p > nl.first[a]) {
        EXPECT_LT(nl.j[p - 1], nl.j[p]);
      }
    }
  ASSERT_EQ(nl.adj_first.size(), static_cast<std::size_t>(n + 1));
  std::size_t total = 0;
  for (int a = 0; a < n; ++a)
    for (int k = nl.adj_first[a]; k < nl.adj_first[a + 1]; ++k) {
      const int p = nl.adj_pair[k];
      EXPECT_EQ(nl.adj_sign[k] > 0 ? nl.j[p] : nl.i[p], a);
      if (k > nl.adj_first[a]) {
        EXPECT_LT(nl.adj_pair[k - 1], p);
      }
      ++total;
    }
  for (int a = 0; a < n; ++a) {
    const int own = nl.first[a + 1] - nl.first[a];
    for (int m = 0; m < own; ++m) EXPECT_EQ(nl.adj_pair[nl.adj_first[a + 1] - own + m], nl.first[a] + m);
  }
  EXPECT_EQ(total, 2 * nl.size());
}

struct Case {
  const char* name;
  double lx, ly;  // in units of R_large
  bool periodic_y;
  double wall_fraction;
};

}  // namespace

// Reference: brute force over all 9 periodic images (3 with walls in y). Exact set equality.
// Cases: a roomy box (many cells), boxes only 2–3 interaction ranges wide (the cell stencil
// wraps onto itself: each cell must be visited once) and 1 range wide (a single cell), and
// bounded y with some frozen grains (wall–wall pairs are left out by design).
TEST(NeighborList, MatchesBruteForceOverPeriodicImages) {
  const Case cases[] = {
      {"roomy", 40.0, 31.0, true, 0.0},   {"narrow x", 6.0, 40.0, true, 0.0},
      {"narrow y", 40.0, 6.0, true, 0.0}, {"tiny", 3.5, 3.3, true, 0.0},
      {"walls", 30.0, 25.0, false, 0.2},  {"walls narrow", 5.0, 30.0, false, 0.3},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    Box box;
    box.lx = c.lx * kRl;
    box.ly = c.ly * kRl;
    box.periodic_y = c.periodic_y;
    const int n = static_cast<int>(std::max(8.0, 0.5 * c.lx * c.ly));  // dense: overlapping
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      Grains g = random_grains(n, box, seed, c.wall_fraction);
      for (double skin : {0.3 * kRs, 0.05 * kRs}) {
        NeighborList nl;
        build_neighbor_list(g, box, skin, nl);
        expect_matches_brute_force(g, box, skin, nl);
        expect_consistent_layout(g, nl);
      }
    }
  }
}

// Grains slightly outside [0, L) (between a drift and the wrap) are listed as if wrapped.
TEST(NeighborList, UnwrappedCoordinatesGiveTheSameList) {
  Box box;
  box.lx = 30 * kRl;
  box.ly = 20 * kRl;
  Grains g = random_grains(300, box, 9);
  NeighborList wrapped;
  build_neighbor_list(g, box, 0.3 * kRs, wrapped);
  Grains shifted = g;
  for (std::size_t a = 0; a < g.size(); a += 3) {
    shifted.x[a] += (a % 2 ? box.lx : -box.lx);
    shifted.y[a] -= box.ly;
  }
  NeighborList unwrapped;
  build_neighbor_list(shifted, box, 0.3 * kRs, unwrapped);
  expect_matches_brute_force(g, box, 0.3 * kRs, unwrapped);
}

// Reference: the history of a surviving pair is its own value; a new pair starts at zero.
TEST(NeighborList, RebuildCarriesTheTangentialHistoryOfSurvivingPairs) {
  Box box;
  box.lx = 30 * kRl;
  box.ly = 25 * kRl;
  Grains g = random_grains(350, box, 4);
  NeighborList nl;
  build_neighbor_list(g, box, 0.3 * kRs, nl);
  auto tag = [](int i, int j) { return 1e-3 * i + 1e-7 * j + 1.0; };
  for (std::size_t p = 0; p < nl.size(); ++p) nl.ft[p] = tag(nl.i[p], nl.j[p]);
  std::set<std::pair<int, int>> before;
  for (std::size_t p = 0; p < nl.size(); ++p) before.emplace(nl.i[p], nl.j[p]);
  Random rng(5);
  for (std::size_t a = 0; a < g.size(); ++a) {
    g.x[a] = box.wrap_x(g.x[a] + 0.4 * kRs * (2 * rng.uniform() - 1));
    g.y[a] = box.wrap_y(g.y[a] + 0.4 * kRs * (2 * rng.uniform() - 1));
  }
  build_neighbor_list(g, box, 0.3 * kRs, nl);
  int kept = 0, fresh = 0;
  for (std::size_t p = 0; p < nl.size(); ++p) {
    if (before.count({nl.i[p], nl.j[p]})) {
      EXPECT_EQ(nl.ft[p], tag(nl.i[p], nl.j[p]));
      ++kept;
    } else {
      EXPECT_EQ(nl.ft[p], 0.0);
      ++fresh;
    }
  }
  EXPECT_GT(kept, 0);
  EXPECT_GT(fresh, 0);
  EXPECT_EQ(nl.builds, 2);
}

// The rebuild criterion: no grain has moved more than skin/2 (then no pair can have closed the
// skin); any grain beyond it, also across the periodic seam, triggers a rebuild.
TEST(NeighborList, NeedsRebuildAtHalfTheSkin) {
  Box box;
  box.lx = 20 * kRl;
  box.ly = 20 * kRl;
  Grains g = random_grains(100, box, 6);
  g.x[0] = 0.01 * kRs;  // next to the seam
  const double skin = 0.3 * kRs;
  NeighborList nl;
  build_neighbor_list(g, box, skin, nl);
  EXPECT_FALSE(needs_rebuild(g, box, nl));
  g.x[0] = box.wrap_x(g.x[0] - 0.49 * skin);  // across the seam, still under skin/2
  EXPECT_FALSE(needs_rebuild(g, box, nl));
  g.x[0] = box.wrap_x(0.01 * kRs - 0.51 * skin);
  EXPECT_TRUE(needs_rebuild(g, box, nl));
}
