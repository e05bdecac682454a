#include "sim/compression.h"

#include <algorithm>
#include <utility>
#include <cmath>
#include <limits>

namespace granwave {

std::vector<double> bidisperse_radii(const PackingSpec& spec, Random& rng) {
  std::vector<double> radii(spec.n_grains);
  for (int a = 0; a < spec.n_grains; ++a) radii[a] = a < spec.n_grains / 2 ? spec.radius_small : spec.radius_large;
  for (int a = spec.n_grains - 1; a > 0; --a) std::swap(radii[a], radii[rng.below(a + 1)]);  // Fisher–Yates
  return radii;
}

double packing_fraction(const Grains& g, const Box& box) {
  double a = 0.0;
  for (double r : g.radius) a += M_PI * r * r;
  return a / box.area();
}

void compress_to(Engine& e, double phi) {
  Grains& g = e.grains();
  Box box = e.box();
  const double s = std::sqrt(packing_fraction(g, box) / phi);
  for (std::size_t a = 0; a < g.size(); ++a) {
    g.x[a] *= s;
    g.y[a] *= s;
  }
  box.lx *= s;
  box.ly *= s;
  e.set_box(box);
  e.compute_forces();
}

double round_off_floor(const Engine& e) {
  const double fbar = e.mean_contact_force();
  if (fbar <= 0.0) return 0.0;
  const double r = e.grains().radius[0];
  const double w = e.law().half_overlap_at(fbar, r);  // the typical half overlap [m]
  const double L = std::max(e.box().lx, e.box().ly);
  return 1.5 * 2.0 * std::numeric_limits<double>::epsilon() * L / w;
}

}  // namespace granwave
