#include "sim/grains.h"

#include <algorithm>
#include <cmath>

namespace granwave {

void Grains::add(double x0, double y0, double r, double density, bool wall) {
  const double m = 4.0 / 3.0 * M_PI * r * r * r * density;
  x.push_back(x0);
  y.push_back(y0);
  vx.push_back(0.0);
  vy.push_back(0.0);
  omega.push_back(0.0);
  fx.push_back(0.0);
  fy.push_back(0.0);
  torque.push_back(0.0);
  radius.push_back(r);
  mass.push_back(m);
  inertia.push_back(0.4 * m * r * r);
  is_wall.push_back(wall ? 1 : 0);
}

void Grains::resize(std::size_t n) {
  for (auto* v : {&x, &y, &vx, &vy, &omega, &fx, &fy, &torque, &radius, &mass, &inertia}) v->resize(n, 0.0);
  is_wall.resize(n, 0);
}

void Grains::permute(const std::vector<std::size_t>& order) {
  for (auto* v : {&x, &y, &vx, &vy, &omega, &fx, &fy, &torque, &radius, &mass, &inertia}) {
    std::vector<double> out(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) out[k] = (*v)[order[k]];
    *v = std::move(out);
  }
  std::vector<std::uint8_t> walls(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) walls[k] = is_wall[order[k]];
  is_wall = std::move(walls);
}

void Grains::clear_forces() {
  std::fill(fx.begin(), fx.end(), 0.0);
  std::fill(fy.begin(), fy.end(), 0.0);
  std::fill(torque.begin(), torque.end(), 0.0);
}

}  // namespace granwave
