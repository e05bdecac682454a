// The engine (sim/engine.h): two-grain forces against the law by hand, a scripted sliding
// contact (Mindlin spring, Coulomb cap, torques), Newton's third law on a dense packing, and
// the invariants of undamped velocity Verlet: energy (second order in dt), linear momentum,
// angular momentum including spin.
#include "sim/engine.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include <omp.h>

#include "sim_test_util.h"

namespace {

using namespace granwave;
using granwave::test::glass;
using granwave::test::randomize_velocities;
using granwave::test::SingleThread;
using granwave::test::small_packing;

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kR1 = 0.09e-3, kR2 = 0.11e-3;  // [m]

/// Two grains touching with half overlap w, a at the origin (so coordinates carry no large
/// offset that would round the tiny overlap), b at angle theta; a big periodic box.
struct TwoGrains {
  Grains g;
  Box box{1e-2, 1e-2, true};
  double r = 0.0;
  TwoGrains(double w, double theta, bool a_is_wall) {
    r = kR1 + kR2 - 2.0 * w;
    g.add(0.0, 0.0, kR1, 2500.0, a_is_wall);
    g.add(r * std::cos(theta), r * std::sin(theta), kR2, 2500.0);
  }
};

double hand_hertz(const Material& m, double w) {
  const double cn = 4.0 * m.shear_modulus / (1.0 - m.poisson_ratio);
  return 2.0 / 3.0 * cn * std::sqrt(2.0 * kR1 * kR2 / (kR1 + kR2)) * std::pow(w, 1.5);
}

}  // namespace

// Reference: f_n = (2/3) C_n √R w^{3/2} by hand, along n from a to b, equal and opposite.
// Tolerance: b's stored coordinates (≤ 2e-4 m) are rounded by ≤ 1.4e-20 m, and r and R₁+R₂−r
// add a few such roundings, so w is known to ~4e-20 m and f to 1.5 × 4e-20 m / w relative
// (6e-11 at w = 1e-9 m, 1.2e-13 at 5e-7 m); plus 1e-12 for the formula itself.
TEST(Engine, TwoGrainHertzForceAlongTheNormal) {
  const Material mat = glass();
  for (double theta : {0.0, 0.7, 2.0, -2.9}) {
    for (double w : {1e-9, 5e-7}) {
      TwoGrains tg(w, theta, false);
      EngineOptions opt;
      opt.friction = false;
      opt.dt = 1e-9;
      Engine e(tg.g, tg.box, mat, opt);
      const double f = hand_hertz(mat, w);
      const double tol_f = (1e-12 + 1.5 * 4e-20 / w) * f;
      const Grains& g = e.grains();
      EXPECT_NEAR(g.fx[1], f * std::cos(theta), tol_f) << theta << " " << w;
      EXPECT_NEAR(g.fy[1], f * std::sin(theta), tol_f) << theta << " " << w;
      EXPECT_EQ(g.fx[0], -g.fx[1]);
      EXPECT_EQ(g.fy[0], -g.fy[1]);
      EXPECT_EQ(g.torque[0], 0.0);
      EXPECT_EQ(g.torque[1], 0.0);
      // Energy of the one contact, (8/15) C_n √R w^{5/2} = (4/5) f w, by hand.
      EXPECT_NEAR(e.potential_energy(), 0.8 * f * w, 1e-10 * f * w);
      // Across the periodic seam the same pair gives the same force (minimum image).
      Grains shifted = tg.g;
      for (auto& x : shifted.x) x = tg.box.wrap_x(x - 0.5 * kR1);
      for (auto& y : shifted.y) y = tg.box.wrap_y(y - 0.5 * kR1);
      Engine es(shifted, tg.box, mat, opt);
      // Coordinates near 1e-2 m are rounded by ≤ 8.7e-19 m: w is known to ~3e-18 m, f to
      // 1.5 × 3e-18 m / w relative.
      const double tol = (1e-12 + 1.5 * 3e-18 / w) * f + tol_f;
      EXPECT_NEAR(es.grains().fx[1], g.fx[1], tol) << theta << " " << w;
      EXPECT_NEAR(es.grains().fy[1], g.fy[1], tol) << theta << " " << w;
    }
  }
}

// Reference: the engine's force change under a small change of the centre distance is the
// law's −df_n/dr = ½ C_n √(R w). Central difference with dr = 1e-4·2w: truncation ≈ 4e-10,
// round-off of the positions (1e-20 m) over dr (1e-10 m): 1e-10; tolerance 1e-7.
TEST(Engine, TwoGrainStiffnessIsTheForceDerivative) {
  const Material mat = glass();
  const double w = 5e-7, theta = 0.4;
  const double dr = 1e-4 * 2.0 * w;
  auto force_at = [&](double wi) {
    TwoGrains tg(wi, theta, false);
    EngineOptions opt;
    opt.friction = false;
    opt.dt = 1e-9;
    Engine e(tg.g, tg.box, mat, opt);
    return std::hypot(e.grains().fx[1], e.grains().fy[1]);
  };
  // r ± dr ⇔ w ∓ dr/2.
  const double k_fd = -(force_at(w - 0.5 * dr) - force_at(w + 0.5 * dr)) / (2.0 * dr);
  const HertzMindlin law(mat);
  const double reff = 2.0 * kR1 * kR2 / (kR1 + kR2);
  EXPECT_NEAR(law.normal_stiffness_r(w, reff), k_fd, 1e-7 * k_fd);
}

// Scripting a grain's motion through the real integrator: a grain of mass and inertia 1e30
// is not deflected by contact forces (a kick changes its velocity by ≲ 1e-38 m/s, below the
// round-off of any velocity set here), so step() drifts it by exactly dt·v and turns it by
// dt·ω, and the engine measures the slip over the drift as it does in a run.
namespace {
constexpr double kHeavy = 1e30;  // [kg], [kg m²]
void make_scripted(Grains& g, int a) {
  g.mass[a] = kHeavy;
  g.inertia[a] = kHeavy;
}
}  // namespace

// A scripted sliding contact. Grain a is a frozen wall grain at the origin; b touches it at
// fixed half overlap w and is moved tangentially at constant speed, either by spinning b about
// its fixed centre (the geometry stays exactly fixed) or by carrying b's centre around a on
// the circle of radius r, one chord per step (the normal turns with b; the history, a scalar
// along t = ẑ×n, turns with it). Reference, by hand: f_t = −k_t s until |f_t| = μ f_n, then
// the cap; reversing unloads with slope k_t up to +μ f_n. Tolerance 1e-9 μ f_n: the running
// sum of k_t·ds has round-off ~n ε, and positions landing on the circle are rounded by ~1e-20 m
// per step against a slip of ~1e-9 m per step.
// Torques: τ_i = −ℓ_i f_t with ℓ_i the lever arm from centre i to the contact point. The
// engine takes ℓ_i = R_i; the contact point is really at R_i − w (the two arms must add up to
// the centre distance r, see SlidingContactExertsNoNetMoment), so ℓ_i is accepted in
// [R_i − w, R_i], i.e. to 0.6 %: the sign and the size of the torques are pinned here, not the
// O(w/R) choice of the arm. When b spins, its contact point moves at ω_b ℓ_b with the SAME arm
// as the torque (otherwise the spring would do work that the torque does not account for):
// the slip rate is predicted from the arm measured on the torque.
namespace {
void scripted_slide(bool spin) {
  Material mat = glass();
  mat.friction = 0.3;
  const double w = 5e-7;
  const HertzMindlin law(mat);
  const double reff = 2.0 * kR1 * kR2 / (kR1 + kR2);
  const double fn = law.normal_force(w, reff);
  const double kt = law.tangential_stiffness(w, reff);
  const double cap = mat.friction * fn;
  const double dt = 1e-8;
  const double ds = cap / kt / 37.3;  // slip per step: the cap is reached within step 38

  TwoGrains tg(w, 0.0, true);
  make_scripted(tg.g, 1);
  EngineOptions opt;
  opt.friction = true;
  opt.dt = dt;
  Engine e(tg.g, tg.box, mat, opt);
  Grains& g = e.grains();
  ASSERT_EQ(e.neighbors().ft[0], 0.0);  // at rest: no tangential history yet
  const double r = tg.r;
  double s = 0.0, phi = 0.0, ell_b = kR2;
  bool first = true;
  auto advance = [&](double slip) {  // one step of tangential slip `slip` [m]
    if (spin) {
      g.omega[1] = -slip / (ell_b * dt);  // v_t = −ω_b ℓ_b
      g.vx[1] = g.vy[1] = 0.0;
    } else {
      const double next = phi + 2.0 * std::asin(0.5 * slip / r);  // chord·t_new = r sin Δφ
      g.vx[1] = e.box().dx(g.x[1], r * std::cos(next)) / dt;
      g.vy[1] = e.box().dy(g.y[1], r * std::sin(next)) / dt;
      g.omega[1] = 0.0;
      s += r * std::sin(next - phi) - slip;  // the exact slip of the chord, below
      phi = next;
    }
    s += slip;
    e.step();
    if (spin && first) {  // the engine's arm, from its torque; then the slip is ω_b ℓ_b dt
      first = false;
      const double ft = e.network().ft[0];
      ASSERT_NE(ft, 0.0);
      const double measured = -g.torque[1] / ft;
      EXPECT_GE(measured, (kR2 - w) * (1 - 1e-12));
      EXPECT_LE(measured, kR2 * (1 + 1e-12));
      s *= measured / ell_b;
      ell_b = measured;
    }
  };
  auto check = [&](double expect_ft, const char* stage, int k) {
    const ContactNetwork& pf = e.network();
    ASSERT_EQ(pf.fn.size(), 1u);
    EXPECT_NEAR(pf.fn[0], fn, 1e-9 * fn) << stage << " " << k;
    EXPECT_NEAR(pf.ft[0], expect_ft, 1e-9 * cap) << stage << " " << k;
    EXPECT_LE(std::abs(pf.ft[0]), mat.friction * pf.fn[0] * (1.0 + 1e-15)) << stage << " " << k;
    // Force on b: f_n n + f_t t; on a the opposite (n, t at the current geometry).
    const double nx = pf.nx[0], ny = pf.ny[0], tx = -ny, ty = nx;
    EXPECT_NEAR(g.fx[1], pf.fn[0] * nx + pf.ft[0] * tx, 1e-12 * fn) << stage << " " << k;
    EXPECT_NEAR(g.fy[1], pf.fn[0] * ny + pf.ft[0] * ty, 1e-12 * fn) << stage << " " << k;
    EXPECT_EQ(g.fx[0], -g.fx[1]);
    EXPECT_EQ(g.fy[0], -g.fy[1]);
    const double ft = pf.ft[0];
    const double lo_a = std::min(-kR1 * ft, -(kR1 - w) * ft), hi_a = std::max(-kR1 * ft, -(kR1 - w) * ft);
    const double lo_b = std::min(-kR2 * ft, -(kR2 - w) * ft), hi_b = std::max(-kR2 * ft, -(kR2 - w) * ft);
    const double slack = 1e-12 * kR2 * cap;
    EXPECT_GE(g.torque[0], lo_a - slack) << stage << " " << k;
    EXPECT_LE(g.torque[0], hi_a + slack) << stage << " " << k;
    EXPECT_GE(g.torque[1], lo_b - slack) << stage << " " << k;
    EXPECT_LE(g.torque[1], hi_b + slack) << stage << " " << k;
  };
  const double s_slip = cap / kt;
  for (int k = 0; k < 70; ++k) {
    advance(ds);
    check(s < s_slip ? -kt * s : -cap, "loading", k);
  }
  // Slid at the cap: f_t = −μ f_n exactly (of the engine's own f_n).
  EXPECT_EQ(e.network().ft[0], -mat.friction * e.network().fn[0]);
  const double s_max = s;
  for (int k = 0; k < 110; ++k) {
    advance(-ds);
    check(std::min(-cap + kt * (s_max - s), cap), "unloading", k);
  }
  EXPECT_EQ(e.network().ft[0], mat.friction * e.network().fn[0]);
}
}  // namespace

TEST(Engine, ScriptedSlidingBySpinMindlinSpringAndCoulombCap) { scripted_slide(true); }
TEST(Engine, ScriptedSlidingAroundTheOtherGrainHistoryRotatesWithNormal) { scripted_slide(false); }

// A contact force and its reaction act at one contact point, so the pair exerts no net moment:
// τ_a + τ_b + ẑ·(b × F_b) = 0, with b = x_b − x_a and F_b the force on b (then the total
// angular momentum, spins included, is conserved). Reference: zero. Tolerance 1e-12 r |F_b|
// (a few roundings of products of that size). A sliding contact at w/R ≈ 5e-3 (p ≈ 2e3 N/m).
TEST(Engine, SlidingContactExertsNoNetMoment) {
  Material mat = glass();
  for (double theta : {0.0, 1.1}) {
    TwoGrains tg(5e-7, theta, true);
    make_scripted(tg.g, 1);
    EngineOptions opt;
    opt.friction = true;
    opt.dt = 1e-8;
    Engine e(tg.g, tg.box, mat, opt);
    Grains& g = e.grains();
    g.omega[1] = -1.0 / kR2;  // contact point of b slides at ~1 m/s
    for (int k = 0; k < 5; ++k) e.step();
    ASSERT_NE(e.network().ft[0], 0.0);
    const double bx = e.box().dx(g.x[0], g.x[1]), by = e.box().dy(g.y[0], g.y[1]);
    const double moment = g.torque[0] + g.torque[1] + (bx * g.fy[1] - by * g.fx[1]);
    const double scale = std::hypot(bx, by) * std::hypot(g.fx[1], g.fy[1]);
    EXPECT_LE(std::abs(moment), 1e-12 * scale)
        << "theta " << theta << ": net moment " << moment << " N m = " << moment / scale
        << " r|F|; f_t = " << e.network().ft[0] << " N, −2 w f_t = " << -2.0 * 5e-7 * e.network().ft[0]
        << " N m";
  }
}

// A contact that opens drops its tangential history (DESIGN §3): close it again and f_t
// starts from zero.
TEST(Engine, OpeningAContactDropsTheHistory) {
  Material mat = glass();
  const double w = 5e-7;
  TwoGrains tg(w, 0.0, true);
  make_scripted(tg.g, 1);
  EngineOptions opt;
  opt.friction = true;
  opt.dt = 1e-8;
  Engine e(tg.g, tg.box, mat, opt);
  Grains& g = e.grains();
  g.omega[1] = -1e-3 / kR2;
  for (int k = 0; k < 3; ++k) e.step();
  ASSERT_NE(e.neighbors().ft[0], 0.0);
  g.vx[1] = g.vy[1] = g.omega[1] = 0.0;
  g.x[1] = kR1 + kR2 + 1e-9;  // apart, still within the skin
  e.step();
  EXPECT_EQ(e.neighbors().ft[0], 0.0);
  EXPECT_EQ(e.network().ft[0], 0.0);
  EXPECT_EQ(g.fx[1], 0.0);
  g.x[1] = tg.r;  // touching again, at rest (clearing the ~1e-38 leftovers of the kicks)
  g.vx[1] = g.vy[1] = g.omega[1] = 0.0;
  e.step();
  EXPECT_EQ(e.network().ft[0], 0.0);
  EXPECT_GT(e.network().fn[0], 0.0);
}

// Constructing an engine evaluates the forces once; that evaluation must not count as a step
// of slip. Reference: no time has passed, so the tangential springs are unloaded (f_t = 0)
// however the grains move. (Seen on the first version: with dt derived, the first evaluation ran
// with dt = 1 s and loaded each moving contact straight to the Coulomb cap; with dt given, one
// step's worth of slip that never happened.)
TEST(Engine, ConstructionDoesNotLoadTheTangentialSprings) {
  Material mat = glass();
  for (double dt : {0.0, 1e-8}) {
    TwoGrains tg(5e-7, 0.0, false);
    tg.g.vy[1] = 1e-3;  // sliding at 1 mm/s when the engine is built
    EngineOptions opt;
    opt.friction = true;
    opt.dt = dt;
    Engine e(tg.g, tg.box, mat, opt);
    EXPECT_EQ(e.neighbors().ft[0], 0.0) << "dt = " << dt << ": f_t = " << e.neighbors().ft[0]
                                         << " N, μ f_n = " << mat.friction * e.network().fn[0] << " N";
    EXPECT_EQ(e.grains().torque[1], 0.0) << "dt = " << dt;
  }
}

// Forces are a function of the state (positions, velocities, spring history): evaluating them
// twice without a step gives the same forces and leaves the history alone. Reference: the first
// evaluation, compared with ==, on a frictional packing in motion with loaded springs.
TEST(Engine, ComputeForcesIsIdempotent) {
  SingleThread one;
  const Packing& pk = small_packing(120);
  Grains g = pk.grains;
  EngineOptions opt;
  opt.friction = true;
  Engine e(g, pk.box, glass(), opt);
  randomize_velocities(e.grains(), 0.3, 8, true);
  e.run(50, 0, [](long) {});
  const std::vector<double> ft = e.neighbors().ft, fx = g.fx, tq = g.torque;
  e.compute_forces();
  e.compute_forces();
  EXPECT_TRUE(e.neighbors().ft == ft);
  EXPECT_TRUE(g.fx == fx);
  EXPECT_TRUE(g.torque == tq);
}

// The minimisers' net-force kernel against the full one. Reference: compute_forces, whose forces
// the two-grain tests check by hand. compute_net_forces forms f_n / r with one division where
// compute_forces forms n = b / r with two, so each pair force differs by ≤ 2 roundings (ε
// relative) and a grain's sum by ≤ 2ε Σ|f_pair| over its pairs; tolerance 4ε Σ|f_pair|. A jammed
// packing squeezed by 0.3 % and jiggled has closing, touching and open pairs in its list, an
// external force and a wall grain.
TEST(Engine, NetForcesAreTheFullKernelsToRoundOff) {
  SingleThread one;
  const Packing& pk = small_packing(200);
  Grains g = pk.grains;
  Random rng(5);
  for (std::size_t a = 0; a < g.size(); ++a) {
    g.x[a] = pk.box.wrap_x(g.x[a] * 0.997 + (rng.uniform() - 0.5) * 2e-6);
    g.y[a] = pk.box.wrap_y(g.y[a] * 0.997 + (rng.uniform() - 0.5) * 2e-6);
  }
  g.is_wall[3] = 1;
  Box box = pk.box;
  box.lx *= 0.997;
  box.ly *= 0.997;
  EngineOptions opt;
  opt.friction = false;
  opt.dt = 1e-9;
  Engine e(g, box, glass(), opt);
  e.set_point_forces({{7, 1e-3, -2e-3}});
  e.compute_forces();
  long open = 0, touching = 0;
  for (double w : e.network().w) (w > 0.0 ? touching : open)++;
  ASSERT_GT(open, 0);
  ASSERT_GT(touching, 0);
  const std::vector<double> fx = g.fx, fy = g.fy;
  std::vector<double> scale(g.size(), 0.0);  // Σ |f_pair| per grain [N]
  for (std::size_t p = 0; p < e.neighbors().size(); ++p) {
    scale[e.neighbors().i[p]] += e.network().fn[p];
    scale[e.neighbors().j[p]] += e.network().fn[p];
  }
  std::fill(g.fx.begin(), g.fx.end(), 0.0);
  std::fill(g.fy.begin(), g.fy.end(), 0.0);
  e.compute_net_forces();
  int loaded = 0;
  for (std::size_t a = 0; a < g.size(); ++a) {
    EXPECT_NEAR(g.fx[a], fx[a], 4 * kEps * scale[a]) << "grain " << a;
    EXPECT_NEAR(g.fy[a], fy[a], 4 * kEps * scale[a]) << "grain " << a;
    loaded += scale[a] > 0.0;
  }
  EXPECT_GT(loaded, 100);
  EngineOptions fopt = opt;
  fopt.friction = true;
  Engine frictional(g, box, glass(), fopt);
  EXPECT_THROW(frictional.compute_net_forces(), std::logic_error);
}

namespace {

/// Σ over pairs of the magnitude of the pair force: the scale of the terms that must cancel.
double pair_force_scale(const Engine& e) {
  double s = 0.0;
  const ContactNetwork& pf = e.network();
  for (std::size_t p = 0; p < pf.fn.size(); ++p) s += std::hypot(pf.fn[p], pf.ft[p]);
  return s;
}

}  // namespace

// Newton's third law: the net force over all grains of a dense frictional packing whose grains
// move (sliding and sticking contacts, rotating grains) vanishes. Reference: exact zero; each
// pair adds +F to one grain and −F to the other, so only round-off of the sums remains,
// ≲ (2 N_pairs) ε Σ|F_pair| in the worst case ≈ 1e-13 Σ|F_pair|; tolerance 1e-12 Σ|F_pair|.
TEST(Engine, NewtonsThirdLawOnADenseFrictionalPacking) {
  SingleThread one;
  const Packing& pk = small_packing(120);
  Grains g = pk.grains;
  Material mat = glass();
  EngineOptions opt;
  opt.friction = true;
  Engine e(g, pk.box, mat, opt);
  randomize_velocities(e.grains(), 0.3, 7, true);  // fast enough to slide
  int sliding = 0;
  for (int block = 0; block < 6; ++block) {
    e.run(50, 0, [](long) {});
    double fx = 0.0, fy = 0.0;
    for (std::size_t a = 0; a < g.size(); ++a) {
      fx += g.fx[a];
      fy += g.fy[a];
    }
    const double scale = pair_force_scale(e);
    ASSERT_GT(scale, 0.0);
    EXPECT_LE(std::abs(fx), 1e-12 * scale) << "after " << e.steps() << " steps";
    EXPECT_LE(std::abs(fy), 1e-12 * scale) << "after " << e.steps() << " steps";
    const ContactNetwork& pf = e.network();
    for (std::size_t p = 0; p < pf.fn.size(); ++p)
      sliding += pf.fn[p] > 0.0 && std::abs(pf.ft[p]) >= mat.friction * pf.fn[p] * (1 - 1e-12);
  }
  EXPECT_GT(sliding, 0) << "the test should exercise the Coulomb cap too";
}

namespace {

/// Total energy (kinetic + elastic) along a run of `steps` at timestep dt; returns the largest
/// |E(t) − E(0)| divided by the initial kinetic energy.
double max_energy_error(const Packing& pk, double dt, long steps) {
  Grains g = pk.grains;
  Material mat = glass();
  mat.friction = 0.0;
  EngineOptions opt;
  opt.friction = false;
  opt.dt = dt;
  Engine e(g, pk.box, mat, opt);
  randomize_velocities(e.grains(), 0.05, 11, false);
  const double k0 = e.kinetic_energy();
  const double e0 = k0 + e.potential_energy();
  double worst = 0.0;
  e.run(steps, 1, [&](long) { worst = std::max(worst, std::abs(e.kinetic_energy() + e.potential_energy() - e0)); });
  return worst / k0;
}

}  // namespace

// Energy with damping off, frictionless, no dashpot: velocity Verlet conserves a shadow energy,
// so E = K + U oscillates about E(0) with an amplitude ∝ (ω dt)², ω the fastest contact
// frequency, and does not drift. Reference: E(0). The random velocities (0.05 m/s) move grains by
// ~v/ω ≈ 5e-9 m ≪ w ≈ 5e-7 m, so the dynamic energy is the kinetic energy K(0) and the error is
// measured against it. Stated bound: max |E − E(0)| ≤ (ω dt)² K(0) (a harmonic oscillator gives
// (ω dt)²/4 at the turning points; 4× head-room for the anharmonic Hertz springs and for the
// contacts that open and close). Order: the same physical time (≈32 periods of the fastest
// contact) at dt and dt/2; the error must shrink by 4 (accepted 3–5.3).
TEST(Engine, EnergyConservedToSecondOrderInDt) {
  SingleThread one;
  const Packing& pk = small_packing(120);
  Grains g = pk.grains;
  EngineOptions opt;
  opt.friction = false;
  Material mat = glass();
  mat.friction = 0.0;
  Engine probe(g, pk.box, mat, opt);
  const double omega_max = probe.max_pair_frequency();
  const double dt0 = 0.1 * 2.0 * M_PI / omega_max;
  const double dt1 = 0.4 * dt0;  // ω dt = 0.25
  const long steps1 = 800;
  const double e1 = max_energy_error(pk, dt1, steps1);
  const double e2 = max_energy_error(pk, 0.5 * dt1, 2 * steps1);
  const double bound1 = std::pow(omega_max * dt1, 2);
  EXPECT_LT(e1, bound1) << "ω dt = " << omega_max * dt1;
  EXPECT_LT(e2, 0.25 * bound1) << "ω dt = " << 0.5 * omega_max * dt1;
  const double ratio = e1 / e2;
  EXPECT_GT(ratio, 3.0) << "error(dt) = " << e1 << ", error(dt/2) = " << e2;
  EXPECT_LT(ratio, 5.3) << "error(dt) = " << e1 << ", error(dt/2) = " << e2;
  RecordProperty("energy_error_dt", granwave::test::sci(e1));
  RecordProperty("energy_error_dt_half", granwave::test::sci(e2));
}

namespace {

struct Momentum {
  double px = 0.0, py = 0.0, scale = 0.0;  // Σ m v [kg m/s], Σ m |v|
};
Momentum momentum(const Grains& g) {
  Momentum m;
  for (std::size_t a = 0; a < g.size(); ++a) {
    m.px += g.mass[a] * g.vx[a];
    m.py += g.mass[a] * g.vy[a];
    m.scale += g.mass[a] * std::hypot(g.vx[a], g.vy[a]);
  }
  return m;
}

void check_linear_momentum(bool friction) {
  SingleThread one;
  const Packing& pk = small_packing(120);
  Grains g = pk.grains;
  Material mat = glass();
  if (!friction) mat.friction = 0.0;
  EngineOptions opt;
  opt.friction = friction;
  Engine e(g, pk.box, mat, opt);
  randomize_velocities(e.grains(), 0.05, 3, friction);
  for (auto& v : g.vx) v += 0.02;  // a net drift, so P(0) ≠ 0
  const Momentum p0 = momentum(g);
  const long steps = 600;
  // Round-off scale: the momentum itself plus the impulses of all pair forces, each of which
  // should cancel exactly; n steps of relative round-off ε each: tolerance 10 n ε × scale.
  double impulses = 0.0;
  e.run(steps, 1, [&](long) { impulses += e.timestep() * pair_force_scale(e); });
  const Momentum p1 = momentum(g);
  const double tol = 10.0 * steps * kEps * (p0.scale + impulses);
  EXPECT_NEAR(p1.px, p0.px, tol) << "friction " << friction << ", P0 = " << p0.px;
  EXPECT_NEAR(p1.py, p0.py, tol) << "friction " << friction;
  ::testing::Test::RecordProperty(friction ? "dp_rel_friction" : "dp_rel", granwave::test::sci(std::hypot(p1.px - p0.px, p1.py - p0.py) / p0.scale));
}

/// A free cluster (a prepared periodic packing cut free and put in a box 10× larger, walls off
/// in y so nothing wraps) with random velocities, a rigid rotation and, with friction, spins.
struct Cluster {
  Grains g;
  Box box;
  double xc = 0.0, yc = 0.0;  // fixed origin for the angular momentum [m]
};
Cluster free_cluster(bool friction) {
  const Packing& pk = small_packing(120);
  Cluster c;
  c.g = pk.grains;
  c.box.lx = 10.0 * pk.box.lx;
  c.box.ly = 10.0 * pk.box.ly;
  c.box.periodic_y = false;
  c.xc = 0.5 * c.box.lx;
  c.yc = 0.5 * c.box.ly;
  for (std::size_t a = 0; a < c.g.size(); ++a) {
    c.g.x[a] += c.xc - 0.5 * pk.box.lx;
    c.g.y[a] += c.yc - 0.5 * pk.box.ly;
  }
  randomize_velocities(c.g, 0.05, 5, friction);
  const double spin = 0.05 / pk.box.lx;  // rigid rotation [rad/s], ~0.05 m/s at the rim
  for (std::size_t a = 0; a < c.g.size(); ++a) {
    c.g.vx[a] += -spin * (c.g.y[a] - c.yc);
    c.g.vy[a] += spin * (c.g.x[a] - c.xc);
  }
  return c;
}

struct AngularMomentum {
  double l = 0.0, scale = 0.0;  // Σ m (x v_y − y v_x) + I ω [kg m²/s], Σ of |terms|
};
AngularMomentum angular_momentum(const Cluster& c) {
  AngularMomentum m;
  const Grains& g = c.g;
  for (std::size_t a = 0; a < g.size(); ++a) {
    const double x = g.x[a] - c.xc, y = g.y[a] - c.yc;
    const double orbit = g.mass[a] * (x * g.vy[a] - y * g.vx[a]);
    const double spin = g.inertia[a] * g.omega[a];
    m.l += orbit + spin;
    m.scale += g.mass[a] * std::hypot(g.x[a], g.y[a]) * std::hypot(g.vx[a], g.vy[a]) + std::abs(spin);
  }
  return m;
}

struct Drift {
  double dl;     ///< L(T) − L(0) [kg m²/s]
  double tol;    ///< round-off bound [kg m²/s]
  double lever;  ///< Σ dt Σ_contacts (r − R_a − R_b) f_t: the change lever arms R_i would cause
};
/// Runs the free cluster for 600 steps.
Drift angular_momentum_drift(bool friction) {
  SingleThread one;
  Cluster c = free_cluster(friction);
  Material mat = glass();
  if (!friction) mat.friction = 0.0;
  EngineOptions opt;
  opt.friction = friction;
  std::vector<double> vx = c.g.vx, vy = c.g.vy, om = c.g.omega;
  for (auto* v : {&c.g.vx, &c.g.vy, &c.g.omega}) std::fill(v->begin(), v->end(), 0.0);
  Engine e(c.g, c.box, mat, opt);  // built at rest (see ConstructionDoesNotLoad…)
  c.g.vx = vx;
  c.g.vy = vy;
  c.g.omega = om;
  const AngularMomentum l0 = angular_momentum(c);
  const long steps = 600;
  // Round-off scale: the terms of L in absolute coordinates (where positions are rounded) plus
  // the moments of all pair impulses about the box origin; 10 n ε of that.
  double moments = 0.0;
  const double arm = std::hypot(c.box.lx, c.box.ly);
  double lever = 0.0;  // what lever arms R_a, R_b (adding up to r + 2w) would create [kg m²/s]
  e.run(steps, 1, [&](long) {
    moments += e.timestep() * pair_force_scale(e) * arm;
    const ContactNetwork& pf = e.network();
    const NeighborList& nl = e.neighbors();
    for (std::size_t p = 0; p < pf.fn.size(); ++p)
      if (pf.fn[p] > 0.0) lever += e.timestep() * (pf.r[p] - c.g.radius[nl.i[p]] - c.g.radius[nl.j[p]]) * pf.ft[p];
  });
  const AngularMomentum l1 = angular_momentum(c);
  return {l1.l - l0.l, 10.0 * steps * kEps * (l0.scale + l1.scale + moments), lever};
}

}  // namespace

// Linear momentum, periodic box, no walls, no damping. Reference: P(0) exactly (pairwise equal
// and opposite forces; velocity Verlet changes P by dt Σ F = 0). Tolerance: round-off, see above.
TEST(Engine, LinearMomentumConservedFrictionless) { check_linear_momentum(false); }
TEST(Engine, LinearMomentumConservedWithFriction) { check_linear_momentum(true); }

// Angular momentum about z including spin, L = Σ m (x v_y − y v_x) + I ω, for a free cluster.
// Reference: L(0) exactly. Central forces have no moment about the pair's line, and velocity
// Verlet's kick and drift each leave L unchanged, so only round-off remains.
TEST(Engine, AngularMomentumConservedFrictionless) {
  const Drift d = angular_momentum_drift(false);
  EXPECT_LE(std::abs(d.dl), d.tol);
}

// With friction the same must hold: the tangential force on b, f_t t, and its reaction act at
// one contact point, so their moments about the centres, τ_a + τ_b, must equal −r f_t (the
// moment of the pair force about a's centre with the opposite sign). The engine uses lever
// arms R_a and R_b, which add up to r + 2w, so each touching contact creates L at the rate
// −2 w f_t. Tolerance: the round-off bound above.
TEST(Engine, AngularMomentumConservedWithFriction) {
  const Drift d = angular_momentum_drift(true);
  EXPECT_LE(std::abs(d.dl), d.tol) << "ΔL = " << d.dl << " kg m²/s, round-off bound " << d.tol
                                   << "; lever arms R_i would give " << d.lever << " kg m²/s";
}

// The pair list and every sum over it have a fixed order (neighbor_list.h), so a frictional
// run is bit-identical on 1 and 2 threads. Reference: the 1-thread run, compared with ==.
TEST(Engine, BitIdenticalForAnyThreadCount) {
  const Packing& pk = small_packing(120);
  auto run = [&](int threads) {
    const int saved = omp_get_max_threads();
    omp_set_num_threads(threads);
    Grains g = pk.grains;
    EngineOptions opt;
    opt.friction = true;
    opt.damping = 2e4;
    Engine e(g, pk.box, glass(), opt);
    randomize_velocities(e.grains(), 0.3, 13, true);
    e.run(200, 0, [](long) {});
    omp_set_num_threads(saved);
    return g;
  };
  const Grains one = run(1), two = run(2);
  int differ = 0;
  for (std::size_t a = 0; a < one.size(); ++a)
    differ += !(one.x[a] == two.x[a] && one.y[a] == two.y[a] && one.omega[a] == two.omega[a] &&
                one.fx[a] == two.fx[a] && one.torque[a] == two.torque[a]);
  EXPECT_EQ(differ, 0);
}

// The derived timestep must be stable for every dt_safety a scene may set (run.dt_safety ≤
// 0.32, run/scene.cpp), with and without friction. Velocity Verlet is stable for ω dt < 2 in
// every mode of the network; a mode beyond that grows by |λ| > 1 per step. Reference: near
// equilibrium, with no damping, the kinetic energy cannot exceed the initial K(0) (elastic
// energy only grows from its minimum; sliding only dissipates); allowed 2 K(0). Contacts must
// not reach the Coulomb cap either: the velocities (1 mm/s) slip contacts by ~1e-10 m ≪ the
// slip at the cap (~0.5 w ≈ 2e-7 m), so a capped contact is a runaway mode chattering at the cap.
TEST(Engine, DerivedTimestepIsStableForEveryAllowedSafety) {
  SingleThread one;
  const Packing& pk = small_packing(120);
  for (bool friction : {false, true}) {
    for (double safety : {0.1, 0.2, 0.25, 0.32}) {
      Grains g = pk.grains;
      Material mat = glass();
      if (!friction) mat.friction = 0.0;
      EngineOptions opt;
      opt.friction = friction;
      opt.dt_safety = safety;
      Engine e(g, pk.box, mat, opt);
      randomize_velocities(e.grains(), 1e-3, 21, friction);
      const double k0 = e.kinetic_energy();
      double kmax = 0.0;
      long capped = 0;
      e.run(1500, 10, [&](long) {
        kmax = std::max(kmax, e.kinetic_energy());
        const ContactNetwork& pf = e.network();
        for (std::size_t p = 0; p < pf.fn.size(); ++p)
          capped += friction && pf.fn[p] > 0.0 && std::abs(pf.ft[p]) >= mat.friction * pf.fn[p] * (1 - 1e-12);
      });
      EXPECT_LE(kmax, 2.0 * k0) << "friction " << friction << ", dt_safety " << safety << ": K grew to "
                                << kmax / k0 << " K(0)";
      EXPECT_EQ(capped, 0) << "friction " << friction << ", dt_safety " << safety;
    }
  }
}
