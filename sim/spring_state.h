#pragma once
/// The tangential spring state of a packing, keyed by the grain pair: what a frictional
/// preparation leaves in its contacts, stored in packing.h5 and taken up by `run`.
#include <vector>

#include "sim/neighbor_list.h"

namespace granwave {

struct ContactNetwork;

/// The committed Mindlin spring of one contact: the tangential force on j along t = ẑ × n, n from
/// i to j [N]. The same number whichever grain is called i (force and t both flip).
struct TangentialSpring {
  int i = 0, j = 0;   ///< grains, i < j
  double ft = 0.0;    ///< [N]
};

/// The committed springs (the pairs' history) of the network's contacts with a non-zero spring,
/// sorted by (i, j).
std::vector<TangentialSpring> springs_of(const ContactNetwork& net);

/// The spring of each pair of `list` from `springs` (sorted by (i, j)), 0 where there is none.
std::vector<double> springs_on(const NeighborList& list, const std::vector<TangentialSpring>& springs);

/// `springs` after the grains were renumbered: grain old becomes new_index[old]; pairs re-sorted.
std::vector<TangentialSpring> renumber_springs(const std::vector<TangentialSpring>& springs,
                                               const std::vector<std::size_t>& new_index);

}  // namespace granwave
