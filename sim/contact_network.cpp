#include "sim/contact_network.h"

#include <algorithm>
#include <limits>
#include <utility>

namespace granwave {

double default_skin(const Grains& g) {
  double rmin = std::numeric_limits<double>::max();
  for (double r : g.radius) rmin = std::min(rmin, r);
  return 0.3 * (g.size() ? rmin : 1e-4);
}

namespace {
/// Every per-pair array sized to the pairs: the effective radii set, the rest zero.
void size_to_pairs(ContactNetwork& net, const Grains& g) {
  const std::size_t np = net.pairs.size();
  for (auto* v : {&net.nx, &net.ny, &net.r, &net.w, &net.fn, &net.ft, &net.fx, &net.fy, &net.tqi, &net.tqj})
    v->assign(np, 0.0);
  net.reff.resize(np);
  for (std::size_t p = 0; p < np; ++p) net.reff[p] = effective_radius(g.radius[net.pairs.i[p]], g.radius[net.pairs.j[p]]);
}
}  // namespace

void rebuild_pairs(ContactNetwork& net, const Grains& g, const Box& box, double skin, bool stoppable) {
  build_neighbor_list(g, box, skin, net.pairs, stoppable);
  size_to_pairs(net, g);
}

ContactNetwork contact_network(const Grains& g, const Box& box, const HertzMindlin& law, double skin,
                               const std::vector<TangentialSpring>* springs) {
  NeighborList pairs;
  build_neighbor_list(g, box, skin, pairs);
  return contact_network(g, box, law, std::move(pairs), springs);
}

ContactNetwork contact_network(const Grains& g, const Box& box, const HertzMindlin& law, NeighborList pairs,
                               const std::vector<TangentialSpring>* springs) {
  ContactNetwork net;
  net.pairs = std::move(pairs);
  size_to_pairs(net, g);
  const PairSet set{net.pairs.i.data(), net.pairs.j.data(), g.radius.data(), g.mass.data()};
  // The springs evaluated, not advanced (no slip: slip_dt = 0), as Engine::compute_forces does.
  if (springs) {
    net.pairs.ft = springs_on(net.pairs, *springs);
    const EngineContact<true, false> eval{set, g.x.data(), g.y.data(), g.vx.data(), g.vy.data(), g.omega.data(),
                                          net.pairs.ft.data(), box, law, 0.0, 0.0};
#pragma omp parallel
    evaluate_contacts(net, eval, false);
  } else {
    std::fill(net.pairs.ft.begin(), net.pairs.ft.end(), 0.0);
    const EngineContact<false, false> eval{set, g.x.data(), g.y.data(), g.vx.data(), g.vy.data(), g.omega.data(),
                                           net.pairs.ft.data(), box, law, 0.0, 0.0};
#pragma omp parallel
    evaluate_contacts(net, eval, false);
  }
  return net;
}

void contact_forces_on_grains(const ContactNetwork& net, std::size_t grains, bool with_torque, std::vector<double>& fx,
                              std::vector<double>& fy, std::vector<double>& torque) {
  fx.assign(grains, 0.0);
  fy.assign(grains, 0.0);
  torque.assign(grains, 0.0);
  const NeighborList& nl = net.pairs;
  for (std::size_t a = 0; a < grains; ++a) {
    const int g = static_cast<int>(a);
    if (with_torque)
      grain_sum<true>(nl.adj_first.data(), nl.adj_pair.data(), nl.first.data(), g, net.fx.data(), net.fy.data(),
                      net.tqi.data(), net.tqj.data(), fx[a], fy[a], torque[a]);
    else
      grain_sum<false>(nl.adj_first.data(), nl.adj_pair.data(), nl.first.data(), g, net.fx.data(), net.fy.data(),
                       net.tqi.data(), net.tqj.data(), fx[a], fy[a], torque[a]);
  }
}

void box_stress(const ContactNetwork& net, const Box& box, double& sxx, double& syy, double& sxy) {
  sxx = syy = sxy = 0.0;
  for (std::size_t p = 0; p < net.size(); ++p) {
    if (!net.touching(p)) continue;
    const double bx = net.nx[p] * net.r[p], by = net.ny[p] * net.r[p];
    sxx += net.fx[p] * bx;
    syy += net.fy[p] * by;
    sxy += 0.5 * (net.fx[p] * by + net.fy[p] * bx);
  }
  const double a = box.area();
  sxx /= a;
  syy /= a;
  sxy /= a;
}

double pressure(const ContactNetwork& net, const Box& box) {
  double sxx, syy, sxy;
  box_stress(net, box, sxx, syy, sxy);
  return 0.5 * (sxx + syy);
}

double mean_contact_force(const ContactNetwork& net) {
  double s = 0.0;
  long c = 0;
  for (double f : net.fn)
    if (f > 0.0) {
      s += f;
      ++c;
    }
  return c ? s / c : 0.0;
}

}  // namespace granwave
