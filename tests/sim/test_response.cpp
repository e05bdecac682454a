// The response engine and the static solve (sim/response.h, sim/static_solve.h): the accuracy
// of the response for tiny forces, force balance, symmetry, and the lattice sound speed.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>

#include "probes/coarse_grain.h"
#include "probes/response_stress.h"
#include "sim/prepare.h"
#include "sim/response.h"
#include "sim/static_solve.h"
#include "sim_test_util.h"

namespace granwave {
namespace {

/// A triangular crystal of equal discs (radius r, spacing a < 2r), periodic in x, with the top
/// and bottom rows frozen into walls. Exactly in equilibrium by symmetry.
struct Crystal {
  Grains g;
  Box box;
  int centre = -1;
};

Crystal make_crystal(int nx, int ny, double r, double a, double density) {
  Crystal c;
  c.box.lx = nx * a;
  c.box.ly = ny * a * std::sqrt(3.0) / 2.0;
  c.box.periodic_y = true;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) c.g.add((i + 0.5 * (j % 2) + 0.25) * a, (j + 0.5) * a * std::sqrt(3.0) / 2.0, r, density);
  freeze_walls(c.g, c.box, 0.6 * a);  // exactly the bottom and top rows
  double best = 1e300;
  for (std::size_t k = 0; k < c.g.size(); ++k) {
    const double d = std::hypot(c.g.x[k] - 0.5 * c.box.lx, c.g.y[k] - 0.5 * c.box.ly);
    if (!c.g.is_wall[k] && d < best) {
      best = d;
      c.centre = static_cast<int>(k);
    }
  }
  return c;
}

Packing small_packing(int n, std::uint64_t seed) {
  PackingSpec s;
  s.n_grains = n;
  s.pressure = 2e3;
  s.seed = seed;
  s.start_fraction = 0.86;
  return prepare_packing(s, Material{});
}

const Packing& shared_packing() {
  static const Packing p = small_packing(400, 7);
  return p;
}

/// Static response by the direct solve, loaded into a response engine that evaluates its forces
/// and dyads to first order over the solve's network.
ResponseEngine static_engine(const Packing& pk, double fy, bool friction) {
  Material m;
  m.friction = friction ? 0.3 : 0.0;
  EngineOptions o;
  o.friction = friction;
  const int c = test::central_grain(pk);
  PointForce f{c, 0.0, fy};
  StaticSolution s = solve_static_response(pk.grains, pk.box, m, friction, f, pk.rattler);
  ResponseEngine e(pk.grains, pk.box, m, o);
  e.set_point_force(f);
  e.set_linear_response(s);
  return e;
}

double mean_force(const Packing& pk) { return pk.stats.mean_force; }

// Reference: Newton's third law and static equilibrium. At equilibrium the mobile grains carry no
// net force, so everything the point force pushes must arrive in the two walls: their vertical
// forces add up to f. The forces are the linear ones of the refined solve, so the balance holds
// to round-off (~1e-16 cond(K)), far inside the 1e-10 f bound.
TEST(StaticResponse, WallForcesAddUpToTheAppliedForce) {
  const Packing& pk = shared_packing();
  for (bool friction : {false, true}) {
    const double f = 1e-6 * mean_force(pk);
    ResponseEngine e = static_engine(pk, -f, friction);
    double bfx, bfy, tfx, tfy;
    e.wall_forces(bfx, bfy, tfx, tfy);
    EXPECT_NEAR(bfy + tfy, -f, 1e-10 * f) << "friction " << friction;
    EXPECT_NEAR(bfx + tfx, 0.0, 1e-10 * f);
    EXPECT_LT(e.max_residual_force(), 1e-10 * f);
    // Both walls take part: the force splits between compression below and relief above.
    EXPECT_LT(bfy, 0.0);
    EXPECT_LT(tfy, 0.0);
  }
}

// Reference: force balance of a slab. The integral of σ_yy over a horizontal line equals the
// vertical force transmitted through it (per unit depth, 2D): with y up and compression
// positive, ∫σ_yy dx below the force minus the same above equals f. Coarse-graining cells split
// branch vectors exactly, so the balance holds per row of cells to the same 1e-6.
TEST(StaticResponse, StressIntegralAcrossRowsBalancesTheForce) {
  const Packing& pk = shared_packing();
  const double f = 1e-6 * mean_force(pk);
  ResponseEngine e = static_engine(pk, -f, true);
  const int c = test::central_grain(pk);
  const double l = 0.5e-3;
  auto grid = probes::make_periodic_grid(pk.grains.x[c], pk.grains.y[c], l, pk.box.lx, 0.0, pk.box.ly);
  // σ^per − σ^ref, as the recorder computes it (probes/response_stress.h).
  probes::ResponseStress rs(grid, {}, e);
  const auto field = rs.field(e);
  auto band = [&](int iy0, int iy1) {
    double s = 0.0;
    for (int iy = iy0; iy <= iy1; ++iy)
      for (int ix = grid.ix_min; ix < grid.ix_min + grid.nx; ++ix) s += field.at(ix, iy).yy * grid.area(ix, iy);
    return s / ((iy1 - iy0 + 1) * l);
  };
  // Rows 1..2 on each side: clear of the forced grain's own contacts (within row 0) and of the
  // wall layers (the box is ~7.8 l high, walls 0.44 l thick).
  const double below = band(-2, -1), above = band(1, 2);
  // Each band lies wholly between the force and one wall, where the transmitted force is constant.
  EXPECT_NEAR(below - above, f, 1e-6 * f);
  EXPECT_GT(below, 0.0);
  EXPECT_LT(above, 0.0);
}

// Reference: the response of a linear(ised) system is proportional to the force. The response
// engine evaluates force changes without cancellation, so the coarse-grained σ_yy field per unit
// force, mid-transient, is the same for f = 1e-10 … 1e-7 <f> to 1e-6 of its peak (the digits do
// not depend on f), and exactly zero for f = 0. Above, what differs is the Hertz law's own
// nonlinearity, first order in f: the per-unit-force difference from f = 1e-6 <f> grows in
// proportion to f (within a factor 2 of the line through the 1e-3 <f> difference, plus the 1e-6
// floor), and stays below 1e-4 of the peak at 1e-3 <f>. How large it is depends on the weakest
// contacts on the load path of the realisation; that it is linear in f does not.
TEST(ResponseEngine, ResponsePerUnitForceIsIndependentOfAmplitude) {
  const Packing& pk = shared_packing();
  Material m;
  EngineOptions o;
  o.friction = true;
  o.damping = 2e5;
  o.damping_rot = 2e5;
  const int c = test::central_grain(pk);
  const double l = 0.5e-3;
  const auto grid = probes::make_periodic_grid(pk.grains.x[c], pk.grains.y[c], l, pk.box.lx, 0.0, pk.box.ly);
  std::vector<double> ref;
  double peak = 0.0;
  std::vector<std::pair<double, double>> diffs;  // (f / <f>, max difference / peak)
  for (double amp : {1e-6, 1e-10, 1e-8, 1e-7, 1e-5, 1e-4, 1e-3, 0.0}) {
    const double f = amp * mean_force(pk);
    ResponseEngine e(pk.grains, pk.box, m, o);
    e.set_point_force({c, 0.0, -f});
    for (int s = 0; s < 3000; ++s) e.step();
    if (amp == 0.0) {
      for (std::size_t a = 0; a < pk.grains.size(); ++a) {
        ASSERT_EQ(e.ux[a], 0.0);
        ASSERT_EQ(e.uy[a], 0.0);
      }
      double bfx, bfy, tfx, tfy;
      e.wall_forces(bfx, bfy, tfx, tfy);
      EXPECT_EQ(bfy, 0.0);
      EXPECT_EQ(e.kinetic_energy(), 0.0);
      continue;
    }
    probes::ResponseStress rs(grid, {}, e);
    std::vector<double> per_unit = rs.field(e).yy;
    for (double& v : per_unit) v /= f;
    if (ref.empty()) {
      ref = per_unit;
      for (double v : ref) peak = std::max(peak, std::abs(v));
      ASSERT_GT(peak, 0.0);
      continue;
    }
    double diff = 0.0;
    for (std::size_t k = 0; k < ref.size(); ++k) diff = std::max(diff, std::abs(per_unit[k] - ref[k]));
    diffs.emplace_back(amp, diff / peak);
    RecordProperty("per_unit_diff_" + test::sci(amp), test::sci(diff / peak));
  }
  const double at_1e3 = diffs.back().second;  // f = 1e-3 <f>, the last before f = 0
  ASSERT_EQ(diffs.back().first, 1e-3);
  EXPECT_LE(at_1e3, 1e-4);
  for (const auto& [amp, d] : diffs) {
    if (amp <= 1e-7)
      EXPECT_LE(d, 1e-6) << "f = " << amp << " <f> against 1e-6 <f>: digits lost";
    else
      EXPECT_LE(d, 1e-6 + 2.0 * (amp / 1e-3) * at_1e3) << "f = " << amp << " <f>: not first order in f";
  }
}

// Reference: the three ways to the static response agree in the linear regime (DESIGN §3): the
// damped nonlinear dynamics run to equilibrium equals the direct solve K u = f. The dynamics stop
// at a residual of 1e-8 f, so the displacement agrees to ~1e-5 of its largest value.
TEST(ResponseEngine, DynamicsReachTheStaticSolution) {
  const Packing& pk = shared_packing();
  const double f = 1e-6 * mean_force(pk);
  ResponseEngine stat = static_engine(pk, -f, false);
  Material m;
  m.friction = 0.0;
  EngineOptions o;
  o.friction = false;
  o.damping = 3e5;  // about critical for the slowest modes of this small box: fastest settling
  ResponseEngine dyn(pk.grains, pk.box, m, o);
  const int c = test::central_grain(pk);
  dyn.set_point_force({c, 0.0, -f});
  for (int s = 0; s < 400000 && (s < 100 || dyn.max_residual_force() > 1e-8 * f); ++s) dyn.step();
  ASSERT_LT(dyn.max_residual_force(), 1e-8 * f);
  double umax = 0.0, diff = 0.0;
  for (std::size_t a = 0; a < pk.grains.size(); ++a) {
    if (pk.rattler[a]) continue;
    umax = std::max(umax, std::hypot(stat.ux[a], stat.uy[a]));
    diff = std::max(diff, std::hypot(stat.ux[a] - dyn.ux[a], stat.uy[a] - dyn.uy[a]));
  }
  EXPECT_LT(diff, 1e-4 * umax);
}

// Reference: symmetry. A triangular crystal loaded on a grain of a mirror line x = x_c responds
// mirror-symmetrically: u_x(x_c + s) = −u_x(x_c − s), u_y(x_c + s) = u_y(x_c − s), to round-off.
TEST(ResponseEngine, MirrorSymmetricCrystalGivesMirrorSymmetricResponse) {
  const double r = 0.1e-3, a = 2 * r * (1 - 2e-3);
  Crystal cr = make_crystal(16, 16, r, a, 2500.0);
  Material m;
  EngineOptions o;
  o.friction = true;
  o.damping = 1e4;
  ResponseEngine e(cr.g, cr.box, m, o);
  e.set_point_force({cr.centre, 0.0, -1e-7});
  for (int s = 0; s < 1500; ++s) e.step();
  const double xc = cr.g.x[cr.centre];
  double umax = 0.0;
  for (double v : e.uy) umax = std::max(umax, std::abs(v));
  int pairs = 0;
  for (std::size_t p = 0; p < cr.g.size(); ++p)
    for (std::size_t q = 0; q < cr.g.size(); ++q) {
      if (std::abs(cr.g.y[p] - cr.g.y[q]) > 1e-12 * a) continue;
      if (std::abs(cr.box.dx(xc, cr.g.x[p]) + cr.box.dx(xc, cr.g.x[q])) > 1e-9 * a) continue;
      EXPECT_NEAR(e.uy[p], e.uy[q], 1e-9 * umax);
      EXPECT_NEAR(e.ux[p], -e.ux[q], 1e-9 * umax);
      ++pairs;
    }
  EXPECT_GT(pairs, 100);
}

// Reference: the longitudinal sound speed of a triangular lattice of springs k between masses m
// at spacing a is c_L = a √(9k / 8m) (λ = μ = √3 k / 4, ρ = 2m / (√3 a²)); k = −df_n/dr of the
// Hertz contact at the lattice overlap. The prestress term −f/r changes the moduli by
// f/(k a) ≈ 1e-3, negligible. The front is timed where |u_y| of the grains straight below the
// force first reaches 1e-3 of the forced grain's displacement, which the lattice's dispersive
// precursor brings forward by a roughly constant lag: the slope of arrival time against
// distance gives c_L within 10 %.
TEST(ResponseEngine, FrontInTriangularCrystalTravelsAtTheLongitudinalSoundSpeed) {
  const double r = 0.1e-3, a = 2 * r * (1 - 2e-3);
  Crystal cr = make_crystal(40, 70, r, a, 2500.0);
  Material m;
  EngineOptions o;
  o.friction = false;
  ResponseEngine e(cr.g, cr.box, m, o);
  e.set_point_force({cr.centre, 0.0, -1e-7});
  const HertzMindlin law(m);
  const double w = 0.5 * (2 * r - a);
  const double k = law.normal_stiffness_r(w, r);
  const double mass = cr.g.mass[cr.centre];
  const double cl = a * std::sqrt(9.0 * k / (8.0 * mass));
  // Grains on the vertical line below the force, every second row (same x).
  std::vector<int> line;
  std::vector<double> dist;
  for (std::size_t q = 0; q < cr.g.size(); ++q) {
    const double dx = std::abs(cr.box.dx(cr.g.x[cr.centre], cr.g.x[q]));
    const double dy = cr.g.y[cr.centre] - cr.g.y[q];
    if (dx < 1e-9 * a && dy > 3 * a && dy < 25 * a && !cr.g.is_wall[q]) {
      line.push_back(static_cast<int>(q));
      dist.push_back(dy);
    }
  }
  ASSERT_GE(line.size(), 4u);
  std::vector<double> arrival(line.size(), -1.0);
  const double tmax = 40 * a / cl;
  while (e.time() < tmax) {
    e.step();
    const double ref = std::abs(e.uy[cr.centre]);
    for (std::size_t k2 = 0; k2 < line.size(); ++k2)
      if (arrival[k2] < 0 && std::abs(e.uy[line[k2]]) > 1e-3 * ref) arrival[k2] = e.time();
  }
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const int n = static_cast<int>(line.size());
  for (int k2 = 0; k2 < n; ++k2) {
    ASSERT_GT(arrival[k2], 0.0) << "no arrival at distance " << dist[k2];
    sx += dist[k2];
    sy += arrival[k2];
    sxx += dist[k2] * dist[k2];
    sxy += dist[k2] * arrival[k2];
  }
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  EXPECT_NEAR(1.0 / slope, cl, 0.10 * cl) << "c_L = " << cl << " m/s";
}

}  // namespace
}  // namespace granwave
