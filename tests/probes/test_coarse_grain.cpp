// Coarse-grained stress (probes/coarse_grain.h) against hand computation, invariants and the
// analytic stress of a triangular lattice.
#include "probes/coarse_grain.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "core/errors.h"

namespace gp = granwave::probes;

namespace {

constexpr double kL = 0.5e-3;  // [m] the paper's cell size

/// Expected σ (N/m) of a piece of a contact: fraction·T/A.
gp::Stress piece(double fraction, const gp::ContactForce& c, double area) {
  return {fraction * c.fx * c.bx / area, fraction * c.fy * c.by / area,
          fraction * 0.5 * (c.fx * c.by + c.fy * c.bx) / area};
}

/// Compares a whole field with a list of expected non-zero cells; everything else must be 0.
void expect_field(const gp::CellGrid& g, const gp::StressField& f,
                  const std::vector<std::pair<gp::CellIndex, gp::Stress>>& expected, double tol) {
  for (int iy = g.iy_min; iy < g.iy_min + g.ny; ++iy) {
    for (int ix = g.ix_min; ix < g.ix_min + g.nx; ++ix) {
      gp::Stress want;
      for (const auto& e : expected) {
        if (e.first.ix == ix && e.first.iy == iy) want = e.second;
      }
      const gp::Stress got = f.at(ix, iy);
      EXPECT_NEAR(got.xx, want.xx, tol) << "cell " << ix << "," << iy;
      EXPECT_NEAR(got.yy, want.yy, tol) << "cell " << ix << "," << iy;
      EXPECT_NEAR(got.xy, want.xy, tol) << "cell " << ix << "," << iy;
    }
  }
}

gp::ContactForce contact(double xa, double ya, double bx, double by, double fx, double fy) {
  gp::ContactForce c;
  c.xa = xa;
  c.ya = ya;
  c.bx = bx;
  c.by = by;
  c.fx = fx;
  c.fy = fy;
  return c;
}

/// Random contacts inside y ∈ [−3l, 3l] ± 1.5 l, anywhere (and beyond one period) in x.
std::vector<gp::ContactForce> random_contacts(std::size_t n, double lx, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(-lx, 2.0 * lx), uy(-3 * kL, 3 * kL);
  std::uniform_real_distribution<double> ub(-1.5 * kL, 1.5 * kL), uf(-2.0, 2.0);
  std::vector<gp::ContactForce> c(n);
  for (auto& k : c) k = contact(ux(rng), uy(rng), ub(rng), ub(rng), uf(rng), uf(rng));
  return c;
}

}  // namespace

// Reference: the definition σ = f⊗b / A for a branch entirely inside one cell. Tolerance:
// round-off on values of order 10⁷ N/m.
TEST(CoarseGrain, ContactInsideOneCellGivesDyadOverArea) {
  const auto g = gp::make_grid(0.0, 0.0, kL, -2, 5, -2, 5);
  const auto c = contact(0.1 * kL, -0.2 * kL, 0.3 * kL, 0.25 * kL, 2.0, 1.5);
  const auto f = gp::coarse_grain(g, {c});
  const gp::Stress want = piece(1.0, c, kL * kL);
  expect_field(g, f, {{{0, 0}, want}}, 1e-9 * std::abs(want.xx));
  // f not parallel to b: σ_xy is the symmetrised ½(f_x b_y + f_y b_x).
  EXPECT_NEAR(f.at(0, 0).xy, 0.5 * (2.0 * 0.25 + 1.5 * 0.3) * kL / (kL * kL), 1e-6);
}

// Reference: hand-computed crossing parameters t of the cell edges (cells span (i ± ½) l).
// Tolerance: round-off.
TEST(CoarseGrain, SplitsInProportionToLengthAcrossEdgesAndCorners) {
  const auto g = gp::make_grid(0.0, 0.0, kL, -2, 5, -2, 5);
  const double a = kL * kL;
  {  // vertical edge x = l/2 at t = 0.25
    const auto c = contact(0.4 * kL, 0.0, 0.4 * kL, 0.1 * kL, 1.0, 0.3);
    expect_field(g, gp::coarse_grain(g, {c}),
                 {{{0, 0}, piece(0.25, c, a)}, {{1, 0}, piece(0.75, c, a)}}, 1e-6);
  }
  {  // horizontal edge y = l/2 at t = 1/3
    const auto c = contact(0.0, 0.3 * kL, 0.1 * kL, 0.6 * kL, 0.2, 1.0);
    expect_field(g, gp::coarse_grain(g, {c}),
                 {{{0, 0}, piece(1.0 / 3, c, a)}, {{0, 1}, piece(2.0 / 3, c, a)}}, 1e-6);
  }
  {  // exactly through the corner (l/2, l/2): half and half, nothing in the side cells
    const auto c = contact(0.25 * kL, 0.25 * kL, 0.5 * kL, 0.5 * kL, 1.0, 1.0);
    const auto pieces = gp::clip_segment(g, c.xa, c.ya, c.bx, c.by);
    ASSERT_EQ(pieces.size(), 2u);
    expect_field(g, gp::coarse_grain(g, {c}),
                 {{{0, 0}, piece(0.5, c, a)}, {{1, 1}, piece(0.5, c, a)}}, 1e-6);
  }
  {  // three cells: x edge at t = 0.25, y edge at t = 0.5
    const auto c = contact(0.4 * kL, 0.1 * kL, 0.4 * kL, 0.8 * kL, 0.5, 1.0);
    const std::vector<std::pair<gp::CellIndex, gp::Stress>> want{
        {{0, 0}, piece(0.25, c, a)}, {{1, 0}, piece(0.25, c, a)}, {{1, 1}, piece(0.5, c, a)}};
    expect_field(g, gp::coarse_grain(g, {c}), want, 1e-6);
    // The same contact seen from grain b (b → −b, f → −f) gives the same stress.
    const auto r = contact(c.xa + c.bx, c.ya + c.by, -c.bx, -c.by, -c.fx, -c.fy);
    expect_field(g, gp::coarse_grain(g, {r}), want, 1e-6);
    const auto pieces = gp::clip_segment(g, r.xa, r.ya, r.bx, r.by);
    ASSERT_EQ(pieces.size(), 3u);
    EXPECT_EQ(pieces[0].cell.ix, 1);
    EXPECT_EQ(pieces[0].cell.iy, 1);
    EXPECT_NEAR(pieces[0].fraction, 0.5, 1e-12);
  }
  {  // negative cell indices: the grid origin is at the centre of cell (0,0), not a corner
    const auto c = contact(-0.9 * kL, -0.7 * kL, 0.1 * kL, 0.1 * kL, 1.0, 1.0);
    expect_field(g, gp::coarse_grain(g, {c}), {{{-1, -1}, piece(1.0, c, a)}}, 1e-6);
  }
}

// Reference: hand computation on a period lx = 5.3 l, which does not tile into odd whole cells,
// so columns ±3 are clipped to width 0.15 l at the seam (x − x0 = ±2.65 l). Tolerance: round-off.
TEST(CoarseGrain, PeriodicWrapAcrossTheSeamWithClippedColumns) {
  const double lx = 5.3 * kL, x0 = 1.0e-3;
  const auto g = gp::make_periodic_grid(x0, 0.0, kL, lx, -2 * kL, 2 * kL);
  EXPECT_EQ(g.ix_min, -3);
  EXPECT_EQ(g.nx, 7);
  EXPECT_EQ(g.iy_min, -2);
  EXPECT_EQ(g.ny, 5);
  double total = 0;
  for (int ix = g.ix_min; ix < g.ix_min + g.nx; ++ix) total += g.column_width(ix);
  EXPECT_NEAR(total, lx, 1e-15);
  EXPECT_NEAR(g.column_width(3), 0.15 * kL, 1e-15);
  EXPECT_NEAR(g.column_width(-3), 0.15 * kL, 1e-15);
  EXPECT_NEAR(g.centre_x(3), 2.575, 1e-12);
  EXPECT_NEAR(g.centre_x(0), 0.0, 1e-12);

  // From x − x0 = 2.6 l rightwards by 0.3 l: 0.05 l in column 3, then across the seam 0.15 l in
  // column −3 and 0.1 l in column −2.
  const double aw = 0.15 * kL * kL, a = kL * kL;
  const auto c = contact(x0 + 2.6 * kL, 0.0, 0.3 * kL, 0.0, 1.0, 0.0);
  const std::vector<std::pair<gp::CellIndex, gp::Stress>> want{
      {{3, 0}, piece(1.0 / 6, c, aw)}, {{-3, 0}, piece(0.5, c, aw)}, {{-2, 0}, piece(1.0 / 3, c, a)}};
  expect_field(g, gp::coarse_grain(g, {c}), want, 1e-6);
  // Positions are taken modulo the period, and the walk wraps in the other direction too.
  auto shifted = c;
  shifted.xa += 3 * lx;
  expect_field(g, gp::coarse_grain(g, {shifted}), want, 1e-6);
  const auto back = contact(c.xa + c.bx - lx, 0.0, -c.bx, 0.0, -c.fx, 0.0);
  expect_field(g, gp::coarse_grain(g, {back}), want, 1e-6);

  // periodic_cell_size picks an l with lx/l odd, so the columns are whole.
  const double l2 = gp::periodic_cell_size(lx, kL);
  EXPECT_NEAR(lx / l2, 7.0, 1e-12);
  const auto g2 = gp::make_periodic_grid(x0, 0.0, l2, lx, -kL, kL);
  EXPECT_EQ(g2.nx, 7);
  EXPECT_NEAR(g2.column_width(3), l2, 1e-15);
  EXPECT_NEAR(g2.column_width(-3), l2, 1e-15);
}

// Invariant: Σ_cells σ A = Σ_c f⊗b when every branch lies in the grid, for random contacts
// spanning up to four cells and crossing the seam. Tolerance: round-off of ~2000 terms.
TEST(CoarseGrain, ConservesTheTotalDyad) {
  const double lx = 8.7 * kL;
  const auto g = gp::make_periodic_grid(0.3e-3, -0.1e-3, kL, lx, -5 * kL, 5 * kL);
  const auto contacts = random_contacts(2000, lx, 7u);
  auto f = gp::StressField::zeros(g);
  const double outside = gp::accumulate_stress(g, contacts.data(), contacts.size(), f);
  EXPECT_EQ(outside, 0.0);
  double want_xx = 0, want_yy = 0, want_xy = 0, scale = 0;
  for (const auto& c : contacts) {
    want_xx += c.fx * c.bx;
    want_yy += c.fy * c.by;
    want_xy += 0.5 * (c.fx * c.by + c.fy * c.bx);
    scale += std::abs(c.fx * c.bx) + std::abs(c.fy * c.by);
  }
  double got_xx = 0, got_yy = 0, got_xy = 0;
  for (int iy = g.iy_min; iy < g.iy_min + g.ny; ++iy) {
    for (int ix = g.ix_min; ix < g.ix_min + g.nx; ++ix) {
      const auto s = f.at(ix, iy);
      got_xx += s.xx * g.area(ix, iy);
      got_yy += s.yy * g.area(ix, iy);
      got_xy += s.xy * g.area(ix, iy);
    }
  }
  EXPECT_NEAR(got_xx, want_xx, 1e-12 * scale);
  EXPECT_NEAR(got_yy, want_yy, 1e-12 * scale);
  EXPECT_NEAR(got_xy, want_xy, 1e-12 * scale);

  // A grid too short in y drops the excess and says how much.
  const auto short_grid = gp::make_periodic_grid(0.3e-3, -0.1e-3, kL, lx, -kL, kL);
  auto fs = gp::StressField::zeros(short_grid);
  EXPECT_GT(gp::accumulate_stress(short_grid, contacts.data(), contacts.size(), fs), 100.0);
}

// Reference: a triangular lattice of spacing d with repulsive force F on every contact. Each
// grain owns 3 contacts, at 0°, 60°, 120°: Σ F d n⊗n = (3/2) F d I per grain, over the area
// (√3/2) d² per grain, so σ_xx = σ_yy = √3 F / d and σ_xy = 0.
// The lattice is chosen with row spacing h = √3 d/2 = l/3 and rows off the cell edges, so a
// full-width row of cells holds exactly three strips of the contact network: its mean stress is
// the analytic value to round-off. The contacts form three families of straight lines; over a
// block of 8 rows of cells (24 lattice rows) the inclined families shift sideways by 12 d, a whole
// number of line spacings, so a 9 × 8 block of interior cells is exact to round-off as well.
// Single cells (about 7 grains) are not commensurate with the lines and deviate by a few percent
// (3.2% measured); they are held to 5%, which still catches a wrong area or a lost piece.
TEST(CoarseGrain, TriangularLatticeUnderIsotropicCompression) {
  const double h = kL / 3.0, d = 2.0 * h / std::sqrt(3.0), force = 0.37;  // [m], [m], [N]
  const int nper = 61;                                                     // grains per row
  const double lx = nper * d;
  const int k_lo = -45, k_hi = 44;  // lattice rows y = (k + 1/4) h: y ∈ [−15 l, 15 l]
  std::vector<gp::ContactForce> contacts;
  for (int k = k_lo; k <= k_hi; ++k) {
    const double y = (k + 0.25) * h, shift = (k % 2 == 0) ? 0.0 : 0.5 * d;
    for (int i = 0; i < nper; ++i) {
      const double x = i * d + shift;
      contacts.push_back(contact(x, y, d, 0.0, force, 0.0));
      if (k == k_hi) continue;
      for (double dx : {0.5 * d, -0.5 * d}) {
        contacts.push_back(contact(x, y, dx, h, force * dx / d, force * h / d));
      }
    }
  }
  const auto g = gp::make_periodic_grid(0.0, 0.0, kL, lx, -16 * kL, 16 * kL);
  const auto f = gp::coarse_grain(g, contacts);
  const double want = std::sqrt(3.0) * force / d;  // [N/m]

  for (int iy = -12; iy <= 12; ++iy) {  // every interior row of cells, full width
    double sxx = 0, syy = 0, sxy = 0, area = 0;
    for (int ix = g.ix_min; ix < g.ix_min + g.nx; ++ix) {
      const auto s = f.at(ix, iy);
      const double a = g.area(ix, iy);
      sxx += s.xx * a;
      syy += s.yy * a;
      sxy += s.xy * a;
      area += a;
    }
    EXPECT_NEAR(sxx / area, want, 1e-10 * want) << "row " << iy;
    EXPECT_NEAR(syy / area, want, 1e-10 * want) << "row " << iy;
    EXPECT_NEAR(sxy / area, 0.0, 1e-10 * want) << "row " << iy;
  }
  gp::Probe block;
  for (int iy = -4; iy <= 3; ++iy) {
    for (int ix = -4; ix <= 4; ++ix) block.push_back({ix, iy});
  }
  const auto s = gp::probe_stress(g, f, block);
  EXPECT_NEAR(s.xx, want, 1e-10 * want);
  EXPECT_NEAR(s.yy, want, 1e-10 * want);
  EXPECT_NEAR(s.xy, 0.0, 1e-10 * want);
  for (const auto& c : block) {  // single cells: discreteness only (measured ≤ 3.2%)
    EXPECT_NEAR(f.at(c.ix, c.iy).xx, want, 0.05 * want) << c.ix << "," << c.iy;
    EXPECT_NEAR(f.at(c.ix, c.iy).yy, want, 0.05 * want) << c.ix << "," << c.iy;
  }
}

// Reference: the full field. The probe sampler must give the same numbers at its cells, with
// and without a cached subset, for forces and for dyads. Tolerance: summation-order round-off.
TEST(CoarseGrain, ProbesEqualTheFullFieldAtTheirCells) {
  const double lx = 8.7 * kL;
  const auto g = gp::make_periodic_grid(0.3e-3, -0.1e-3, kL, lx, -5 * kL, 5 * kL);
  auto contacts = random_contacts(3000, lx, 11u);
  std::vector<gp::Probe> probes{{{0, 0}}, {{0, -2}}, {{4, 1}}, {{-4, 1}}, {{2, -4}},
                                {{-1, -1}, {0, -1}, {1, -1}, {-1, 0}, {1, 0}, {4, 0}}};
  const gp::ProbeSampler sampler(g, probes);
  auto check = [&](const std::vector<gp::Stress>& got, const gp::StressField& full) {
    ASSERT_EQ(got.size(), probes.size());
    for (std::size_t p = 0; p < probes.size(); ++p) {
      const auto want = gp::probe_stress(g, full, probes[p]);
      const double tol = 1e-11 * (std::abs(want.xx) + std::abs(want.yy) + 1e3);
      EXPECT_NEAR(got[p].xx, want.xx, tol) << "probe " << p;
      EXPECT_NEAR(got[p].yy, want.yy, tol) << "probe " << p;
      EXPECT_NEAR(got[p].xy, want.xy, tol) << "probe " << p;
    }
  };
  const auto full = gp::coarse_grain(g, contacts);
  check(sampler.sample(contacts.data(), contacts.size()), full);

  const double margin = 0.05 * kL;
  const auto subset = sampler.touching(contacts.data(), contacts.size(), margin);
  EXPECT_LT(subset.size(), contacts.size() / 2);  // the point of the cache
  EXPECT_GT(subset.size(), 0u);
  check(sampler.sample(contacts.data(), contacts.size(), subset), full);

  // Grains move by less than the margin: the old subset still gives the exact probe stress.
  std::mt19937_64 rng(5u);
  std::uniform_real_distribution<double> jiggle(-0.45 * margin, 0.45 * margin);
  for (auto& c : contacts) {
    const double dxa = jiggle(rng), dya = jiggle(rng), dxb = jiggle(rng), dyb = jiggle(rng);
    c.xa += dxa;
    c.ya += dya;
    c.bx += dxb - dxa;
    c.by += dyb - dya;
  }
  const auto moved = gp::coarse_grain(g, contacts);
  check(sampler.sample(contacts.data(), contacts.size(), subset), moved);

  // Dyads coarse-grain exactly like the forces they stand for.
  std::vector<gp::ContactDyad> dyads;
  for (const auto& c : contacts) {
    gp::ContactDyad t;
    t.xa = c.xa;
    t.ya = c.ya;
    t.bx = c.bx;
    t.by = c.by;
    t.txx = c.fx * c.bx;
    t.tyy = c.fy * c.by;
    t.txy = 0.5 * (c.fx * c.by + c.fy * c.bx);
    dyads.push_back(t);
  }
  check(sampler.sample(dyads.data(), dyads.size()), moved);
  auto fd = gp::StressField::zeros(g);
  gp::accumulate_stress(g, dyads.data(), dyads.size(), fd);
  for (std::size_t i = 0; i < fd.xx.size(); ++i) EXPECT_NEAR(fd.yy[i], moved.yy[i], 1e-6);
}

// Bad input is an InputError naming the problem, not a crash.
TEST(CoarseGrain, RejectsBadInput) {
  EXPECT_THROW(gp::make_grid(0, 0, 0.0, 0, 3, 0, 3), granwave::InputError);
  EXPECT_THROW(gp::make_periodic_grid(0, 0, kL, -1.0, 0, kL), granwave::InputError);
  const auto g = gp::make_grid(0, 0, kL, -1, 3, -1, 3);
  EXPECT_THROW(gp::ProbeSampler(g, {{{5, 0}}}), granwave::InputError);
  EXPECT_THROW(gp::ProbeSampler(g, {{}}), granwave::InputError);
  auto wrong = gp::StressField::zeros(gp::make_grid(0, 0, kL, -1, 4, -1, 3));
  const auto c = contact(0, 0, 0.1 * kL, 0, 1, 0);
  EXPECT_THROW(gp::accumulate_stress(g, &c, 1, wrong), granwave::InputError);
  const auto bad = contact(std::nan(""), 0, 0.1 * kL, 0, 1, 0);
  auto f = gp::StressField::zeros(g);
  EXPECT_THROW(gp::accumulate_stress(g, &bad, 1, f), granwave::NumericalError);
}
