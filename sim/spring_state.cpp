#include "sim/spring_state.h"

#include <algorithm>
#include <utility>

#include "sim/contact_network.h"

namespace granwave {

namespace {
bool pair_less(const TangentialSpring& a, const TangentialSpring& b) {
  return a.i != b.i ? a.i < b.i : a.j < b.j;
}
}  // namespace

std::vector<TangentialSpring> springs_of(const ContactNetwork& net) {
  const NeighborList& nl = net.pairs;
  std::vector<TangentialSpring> out;
  for (std::size_t p = 0; p < nl.size(); ++p)
    if (net.touching(p) && nl.ft[p] != 0.0) out.push_back({nl.i[p], nl.j[p], nl.ft[p]});
  return out;  // the list is in CSR order by (i, j): already sorted
}

std::vector<double> springs_on(const NeighborList& list, const std::vector<TangentialSpring>& springs) {
  std::vector<double> ft(list.size(), 0.0);
  for (std::size_t p = 0; p < list.size(); ++p) {
    const TangentialSpring key{list.i[p], list.j[p], 0.0};
    const auto it = std::lower_bound(springs.begin(), springs.end(), key, pair_less);
    if (it != springs.end() && it->i == key.i && it->j == key.j) ft[p] = it->ft;
  }
  return ft;
}

std::vector<TangentialSpring> renumber_springs(const std::vector<TangentialSpring>& springs,
                                               const std::vector<std::size_t>& new_index) {
  std::vector<TangentialSpring> out;
  out.reserve(springs.size());
  for (const auto& s : springs) {
    int a = static_cast<int>(new_index[s.i]), b = static_cast<int>(new_index[s.j]);
    if (a > b) std::swap(a, b);
    out.push_back({a, b, s.ft});
  }
  std::sort(out.begin(), out.end(), pair_less);
  return out;
}

}  // namespace granwave
