#pragma once
/// Verlet pair list built from a cell list, with a skin; an explicit value, never global.
#include <cstdint>
#include <vector>

#include "sim/box.h"
#include "sim/grains.h"

namespace granwave {

/// Candidate contacts: every pair (i < j) closer than R_i + R_j + skin when built, in CSR order
/// by i then j, so the list (and everything summed over it) is the same for any thread count.
/// Carries the per-pair state that must survive a rebuild: the tangential history.
struct NeighborList {
  std::vector<int> first;          ///< CSR: pairs of grain i are [first[i], first[i+1])
  std::vector<int> i, j;           ///< the pair's grains, i < j
  std::vector<double> ft;          ///< tangential force on j along t [N] (friction only)
  std::vector<int> adj_first;      ///< CSR over grains of (pair, sign) for deterministic sums
  std::vector<int> adj_pair;       ///< pair index
  std::vector<std::int8_t> adj_sign;  ///< +1 if the grain is j of the pair, −1 if it is i
  std::vector<double> x_built, y_built;  ///< positions at the last build [m]
  double skin = 0.0;               ///< [m]
  long builds = 0;                 ///< how many times the list was rebuilt

  std::size_t size() const { return i.size(); }
};

/// Rebuilds the list, carrying the tangential history of pairs that survive. Pairs of two wall
/// grains are left out (both are frozen, their mutual force never matters).
/// `stoppable`: every thread polls the interrupt flag and skips its remaining grains once it is
/// raised; then Interrupted is thrown, `list` left as it was. Only where no step is half done (a
/// resume continues from the state between whole steps, so a build inside a step must finish).
void build_neighbor_list(const Grains& g, const Box& box, double skin, NeighborList& list,
                         bool stoppable = false);

/// True when some grain has moved more than skin/2 since the last build (a contact may be missed).
bool needs_rebuild(const Grains& g, const Box& box, const NeighborList& list);

}  // namespace granwave
