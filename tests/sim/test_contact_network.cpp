// The contact network as a value (sim/contact_network.h): the pure function against the network
// an Engine keeps (the same bits: one evaluator, one sink), Hertz and Newton's third law pair by
// pair, the prepared springs under the Coulomb cap, and the response engine's reference network.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "sim/contact_network.h"
#include "sim/engine.h"
#include "sim/response.h"
#include "tests/sim/sim_test_util.h"

using namespace granwave;

namespace {

Material frictionless() {
  Material m = test::glass();
  m.friction = 0.0;
  return m;
}

}  // namespace

// Reference: Engine's own evaluation of the same grains (frictionless, no dashpot), which must
// agree bit for bit, since both run EngineContact and store_contact over the same pair list.
TEST(ContactNetwork, IsTheNetworkAnEngineKeepsBitForBit) {
  const Packing& pk = test::small_packing(120, 1, true);
  const Grains before = pk.grains;
  const ContactNetwork net = contact_network(pk.grains, pk.box, HertzMindlin(frictionless()), default_skin(pk.grains));
  EXPECT_EQ(pk.grains.x, before.x);  // pure: the grains are untouched
  Grains g = pk.grains;
  EngineOptions o;
  o.friction = false;
  o.dt = 1e-9;  // [s] given: no timestep is derived
  const Engine e(g, pk.box, frictionless(), o);
  const ContactNetwork& en = e.network();
  ASSERT_GT(net.size(), 0u);
  EXPECT_EQ(net.pairs.i, en.pairs.i);
  EXPECT_EQ(net.pairs.j, en.pairs.j);
  for (auto field : {&ContactNetwork::nx, &ContactNetwork::ny, &ContactNetwork::r, &ContactNetwork::w,
                     &ContactNetwork::reff, &ContactNetwork::fn, &ContactNetwork::ft, &ContactNetwork::fx,
                     &ContactNetwork::fy})
    EXPECT_EQ(net.*field, en.*field);
  EXPECT_EQ(pressure(net, pk.box), e.pressure());
  EXPECT_EQ(mean_contact_force(net), e.mean_contact_force());
  std::vector<double> fx, fy, tq;
  contact_forces_on_grains(net, g.size(), false, fx, fy, tq);
  EXPECT_EQ(fx, g.fx);
  EXPECT_EQ(fy, g.fy);
}

// Reference: Hertz f_n = (2/3) C_n √R w^{3/2} along the unit normal (sim/contact_law.h) for every
// touching pair, nothing on an open one; and Newton's third law: the contact forces on all grains
// sum to zero, to the round-off of adding ~2 N_c terms of size ⟨f⟩ (a few ε N_c ⟨f⟩).
TEST(ContactNetwork, HertzAlongTheNormalAndNoNetForce) {
  const Packing& pk = test::small_packing(120);
  const HertzMindlin law(frictionless());
  const ContactNetwork net = contact_network(pk.grains, pk.box, law, default_skin(pk.grains));
  int touching = 0;
  for (std::size_t p = 0; p < net.size(); ++p) {
    if (net.w[p] <= 0.0) {
      EXPECT_EQ(net.fn[p], 0.0);
      EXPECT_EQ(net.fx[p], 0.0);
      continue;
    }
    ++touching;
    EXPECT_EQ(net.fn[p], law.normal_force(net.w[p], net.reff[p]));
    EXPECT_NEAR(std::hypot(net.nx[p], net.ny[p]), 1.0, 4e-16);
    EXPECT_EQ(net.fx[p], net.fn[p] * net.nx[p]);
    EXPECT_EQ(net.ft[p], 0.0);
    // The Hertz inverse gives the overlap back (pow and sqrt: a few ulps).
    EXPECT_NEAR(law.half_overlap_at(net.fn[p], net.reff[p]), net.w[p], 1e-13 * net.w[p]);
  }
  ASSERT_GT(touching, 100);
  std::vector<double> fx, fy, tq;
  contact_forces_on_grains(net, pk.grains.size(), false, fx, fy, tq);
  double sx = 0.0, sy = 0.0;
  for (std::size_t a = 0; a < fx.size(); ++a) {
    sx += fx[a];
    sy += fy[a];
  }
  const double scale = 10.0 * std::numeric_limits<double>::epsilon() * touching * mean_contact_force(net);
  EXPECT_LT(std::abs(sx), scale);
  EXPECT_LT(std::abs(sy), scale);
}

// Reference: the Coulomb cap |f_t| ≤ μ f_n of the law and the torques −ℓ f_t with the lever arms
// ℓ = R − w at mid-overlap (sim/contacts.h); a spring below the cap is taken as it is.
TEST(ContactNetwork, SpringsUnderTheCoulombCapWithTheirTorques) {
  const Packing& pk = test::small_packing(120);
  const Material m = test::glass();
  const HertzMindlin law(m);
  const ContactNetwork plain = contact_network(pk.grains, pk.box, law, default_skin(pk.grains));
  std::vector<TangentialSpring> springs;
  for (std::size_t p = 0; p < plain.size(); ++p)
    if (plain.touching(p))
      springs.push_back({plain.pairs.i[p], plain.pairs.j[p], springs.size() % 2 ? 1.0 : 1e-3 * plain.fn[p]});
  const ContactNetwork net = contact_network(pk.grains, pk.box, law, default_skin(pk.grains), &springs);
  EXPECT_EQ(net.fn, plain.fn);
  std::size_t k = 0;
  for (std::size_t p = 0; p < net.size(); ++p) {
    if (!net.touching(p)) continue;
    const double expect = k++ % 2 ? m.friction * net.fn[p] : 1e-3 * net.fn[p];  // 1 N is far past the cap
    EXPECT_EQ(net.ft[p], expect);
    EXPECT_EQ(net.tqi[p], -(pk.grains.radius[net.pairs.i[p]] - net.w[p]) * net.ft[p]);
    EXPECT_EQ(net.tqj[p], -(pk.grains.radius[net.pairs.j[p]] - net.w[p]) * net.ft[p]);
  }
  EXPECT_EQ(k, springs.size());
}

// Reference: the response engine's reference network is contact_network of its reference with its
// skin and law, and it stays so while the response steps.
TEST(ContactNetwork, TheResponseEnginesReferenceIsFixed) {
  const Packing& pk = test::small_packing(120, 1, true);
  EngineOptions o;
  o.friction = true;
  o.damping = 1e5;  // [1/s]
  ResponseEngine e(pk.grains, pk.box, test::glass(), o);
  const ContactNetwork net = contact_network(pk.grains, pk.box, e.law(), default_skin(pk.grains));
  EXPECT_EQ(e.reference_network().pairs.i, net.pairs.i);
  EXPECT_EQ(e.reference_network().fn, net.fn);
  const std::vector<double> fn0 = e.reference_network().fn;
  const int grain = test::central_grain(pk);
  e.set_point_force({grain, 0.0, -0.1 * mean_contact_force(net)});
  e.step(200);
  EXPECT_EQ(e.reference_network().fn, fn0);
}
