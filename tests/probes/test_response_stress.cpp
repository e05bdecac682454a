// The response stress at probes (probes/response_stress.h): the fast probe sample, which walks
// only the contacts near the probes, against the whole field at the probe cells.
#include "probes/response_stress.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <vector>

#include "sim/static_solve.h"
#include "tests/sim/sim_test_util.h"

// Counts every allocation of this test binary, for the "a sample allocates nothing" test.
namespace {
std::atomic<long> g_allocations{0};
}  // namespace
void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace granwave {
namespace {

namespace gp = probes;

constexpr double kCell = 0.25e-3;  // [m] l: a few cells across the 400-grain box

const Packing& packing() { return test::small_packing(400, 3, true); }

gp::CellGrid grid_on(const Packing& pk, int grain) {
  return gp::make_periodic_grid(pk.grains.x[grain], pk.grains.y[grain], kCell, pk.box.lx, 0.0, pk.box.ly);
}

/// Single cells below and beside the force, and one probe of three cells.
std::vector<gp::Probe> some_probes() {
  return {{{0, -1}}, {{1, -2}}, {{-1, 1}}, {{0, 2}}, {{-1, -1}, {0, -1}, {1, -1}}};
}

ResponseEngine dynamic_engine(const Packing& pk, double amplitude, double skin = 0.0) {
  Material m;
  EngineOptions o;
  o.friction = true;
  o.damping = 2e5;
  o.damping_rot = 2e5;
  o.skin = skin;
  ResponseEngine e(pk.grains, pk.box, m, o);
  e.set_point_force({test::central_grain(pk), 0.0, -amplitude * pk.stats.mean_force});
  return e;
}

double max_displacement(const ResponseEngine& e) {
  double u = 0.0;
  for (std::size_t a = 0; a < e.ux.size(); ++a) u = std::max(u, std::hypot(e.ux[a], e.uy[a]));
  return u;
}

/// The fast probes against the whole field averaged over the probe cells. Both evaluate the same
/// terms and differ only in summation order. The dyad changes then agree to a few ε of the
/// response; the convective part, computed by difference of reference sums of size σ_ref at a
/// displacement step of h = max(|u|max, 1e-6 l) (1e-6 l for a linear response), to a few
/// ε·σ_ref·u_max/h per contact summed; 1e-12 σ_ref u_max/h covers ~50 contacts of a cell with a
/// factor 100 to spare, and 1e-9 of the response anything else.
void expect_probes_equal_field(gp::ResponseStress& rs, const ResponseEngine& e, const std::vector<gp::Probe>& probes,
                               const std::vector<gp::Stress>& reference, const char* what) {
  const std::vector<gp::Stress> fast = rs.probes(e);
  const gp::StressField field = rs.field(e);
  ASSERT_EQ(fast.size(), probes.size());
  const double umax = max_displacement(e);
  const double h = e.linear() ? 1e-6 * kCell : std::max(umax, 1e-6 * kCell);
  double scale = 0.0, sref = 0.0;
  std::vector<gp::Stress> want;
  for (std::size_t p = 0; p < probes.size(); ++p) {
    want.push_back(gp::probe_stress(rs.grid(), field, probes[p]));
    scale = std::max({scale, std::abs(want[p].xx), std::abs(want[p].yy), std::abs(want[p].xy)});
    sref = std::max({sref, std::abs(reference[p].xx), std::abs(reference[p].yy)});
  }
  ASSERT_GT(scale, 0.0) << what << ": no response at the probes to compare";
  const double tol = 1e-9 * scale + 1e-12 * sref * umax / h;
  for (std::size_t p = 0; p < probes.size(); ++p) {
    EXPECT_NEAR(fast[p].xx, want[p].xx, tol) << what << ", probe " << p;
    EXPECT_NEAR(fast[p].yy, want[p].yy, tol) << what << ", probe " << p;
    EXPECT_NEAR(fast[p].xy, want[p].xy, tol) << what << ", probe " << p;
  }
}

/// σ_ref averaged over each probe's cells [N/m], for the tolerance.
std::vector<gp::Stress> reference_at(const gp::CellGrid& grid, const ResponseEngine& e,
                                     const std::vector<gp::Probe>& probes) {
  const auto ref = gp::reference_dyads(e, false);
  const gp::ProbeSampler sampler(grid, probes);
  return sampler.sample(ref.data(), ref.size());
}

// Reference: the whole field of the linear (static) response, at the probe cells.
TEST(ResponseStressProbes, LinearResponseEqualsTheFieldAtTheProbeCells) {
  test::SingleThread one;
  const Packing& pk = packing();
  const int c = test::central_grain(pk);
  Material m;
  EngineOptions o;
  o.friction = true;
  const PointForce f{c, 0.0, -1e-6 * pk.stats.mean_force};
  ResponseEngine e(pk.grains, pk.box, m, o);
  e.set_point_force(f);
  const auto probes = some_probes();
  gp::ResponseStress rs(grid_on(pk, c), probes, e);
  e.set_linear_response(solve_static_response(pk.grains, pk.box, m, true, f, pk.rattler));
  expect_probes_equal_field(rs, e, probes, reference_at(rs.grid(), e, probes), "linear");
}

// Reference: the whole field during a small (f = 1e-6 <f>, |u| << 1e-6 l) nonlinear transient,
// sampled as the run does; and the sample walks a minority of the contacts (the point of it).
TEST(ResponseStressProbes, SmallTransientEqualsTheFieldAndWalksFewContacts) {
  test::SingleThread one;
  const Packing& pk = packing();
  ResponseEngine e = dynamic_engine(pk, 1e-6);
  const std::vector<gp::Probe> probes{{{0, -2}}};
  gp::ResponseStress rs(grid_on(pk, test::central_grain(pk)), probes, e);
  const auto ref = reference_at(rs.grid(), e, probes);
  for (int s = 1; s <= 600; ++s) {
    e.step();
    if (s % 150 == 0) expect_probes_equal_field(rs, e, probes, ref, "f = 1e-6 <f>");
  }
  ASSERT_LT(max_displacement(e), 1e-6 * kCell);
  std::vector<DyadChange> all;
  e.dyad_changes(all);
  const std::size_t total = all.size() + gp::reference_dyads(e, false).size();
  EXPECT_LT(rs.walked(), total / 3) << "walked " << rs.walked() << " of " << total << " contacts";
}

// Reference: the whole field when the displacement exceeds 1e-6 l (the convective part at u
// itself, not as a derivative), at f = 1e-2 <f>.
TEST(ResponseStressProbes, LargerDisplacementEqualsTheField) {
  test::SingleThread one;
  const Packing& pk = packing();
  ResponseEngine e = dynamic_engine(pk, 1e-2);
  const auto probes = some_probes();
  gp::ResponseStress rs(grid_on(pk, test::central_grain(pk)), probes, e);
  const auto ref = reference_at(rs.grid(), e, probes);
  for (int s = 0; s < 400; ++s) e.step();
  ASSERT_GT(max_displacement(e), 1e-6 * kCell);
  expect_probes_equal_field(rs, e, probes, ref, "f = 1e-2 <f>");
}

// Reference: a rigid translation of the whole packing, walls included, by half a cell. The
// contact forces do not change, the stress field moves with the grains: the response is
// σ_ref(x − d) − σ_ref(x), of the size of σ_ref. The contacts near the probes are not those near
// them before the move, so the sample must find them again (the grains moved beyond its margin).
TEST(ResponseStressProbes, FindsTheContactsAgainAfterALargeMove) {
  test::SingleThread one;
  const Packing& pk = packing();
  ResponseEngine e = dynamic_engine(pk, 0.0);
  const auto probes = some_probes();
  gp::ResponseStress rs(grid_on(pk, test::central_grain(pk)), probes, e);
  const auto ref = reference_at(rs.grid(), e, probes);
  for (double d : {0.5, 1.3}) {
    for (std::size_t a = 0; a < e.ux.size(); ++a) {
      e.ux[a] = d * kCell;
      e.uy[a] = -0.4 * d * kCell;
    }
    e.compute_forces();
    expect_probes_equal_field(rs, e, probes, ref, d == 0.5 ? "moved by 0.5 l" : "moved by 1.3 l");
  }
}

// Reference: the whole field over a transient in which the engine rebuilds its pair list many
// times (a skin of 1e-5 R_min, ~1e-9 m, against displacements of several times that at f = 0.1 <f>): the rebuilds
// renumber the pairs, and grains move beyond the sample's margin (the skin).
TEST(ResponseStressProbes, EqualsTheFieldAcrossPairListRebuilds) {
  test::SingleThread one;
  const Packing& pk = packing();
  const double rmin = *std::min_element(pk.grains.radius.begin(), pk.grains.radius.end());
  ResponseEngine e = dynamic_engine(pk, 0.1, 1e-5 * rmin);
  const auto probes = some_probes();
  gp::ResponseStress rs(grid_on(pk, test::central_grain(pk)), probes, e);
  const auto ref = reference_at(rs.grid(), e, probes);
  const int* pairs = e.neighbors().i.data();
  int rebuilds = 0;
  for (int s = 1; s <= 600; ++s) {
    e.step();
    if (e.neighbors().i.data() != pairs) ++rebuilds, pairs = e.neighbors().i.data();
    if (s % 100 == 0) expect_probes_equal_field(rs, e, probes, ref, "across rebuilds");
  }
  EXPECT_GT(rebuilds, 2);
  EXPECT_GT(max_displacement(e), 1e-5 * rmin);
}

// Reference: linearity, as for the field (tests/sim/test_response.cpp): the probes' response per
// unit force mid-transient is the same for f = 1e-12 and 1e-8 <f> as for 1e-10 <f> to 1e-6 of
// its peak (the convective part keeps ~1e-10 of its digits whatever f). The amplitudes stay
// below the weakest contacts of a realisation: at 1e-6 <f> this packing's response already
// differs by 1.4e-5 of the peak (1e-10 and 1e-8 agree to 1e-8): the Hertz nonlinearity of its
// weakest contacts, not lost digits.
TEST(ResponseStressProbes, ResponsePerUnitForceIsIndependentOfAmplitude) {
  test::SingleThread one;
  const Packing& pk = packing();
  const auto probes = some_probes();
  std::vector<std::vector<double>> series;  // σ_yy / f at every probe every 50 steps
  for (double amp : {1e-10, 1e-12, 1e-8}) {
    ResponseEngine e = dynamic_engine(pk, amp);
    gp::ResponseStress rs(grid_on(pk, test::central_grain(pk)), probes, e);
    std::vector<double> s;
    for (int k = 1; k <= 800; ++k) {
      e.step();
      if (k % 50 == 0)
        for (const auto& v : rs.probes(e)) s.push_back(v.yy / (amp * pk.stats.mean_force));
    }
    series.push_back(s);
  }
  double peak = 0.0;
  for (double v : series[0]) peak = std::max(peak, std::abs(v));
  ASSERT_GT(peak, 0.0);
  for (std::size_t r = 1; r < series.size(); ++r) {
    double diff = 0.0;
    for (std::size_t k = 0; k < series[0].size(); ++k) diff = std::max(diff, std::abs(series[r][k] - series[0][k]));
    EXPECT_LE(diff, 1e-6 * peak) << "amplitude " << (r == 1 ? "1e-12" : "1e-8") << " <f> against 1e-10";
  }
}

// Behaviour: once warm, a probe sample allocates nothing (it runs every few steps of a run).
TEST(ResponseStressProbes, ASampleAllocatesNothing) {
  test::SingleThread one;
  const Packing& pk = packing();
  ResponseEngine e = dynamic_engine(pk, 1e-6);
  const auto probes = some_probes();
  gp::ResponseStress rs(grid_on(pk, test::central_grain(pk)), probes, e);
  for (int s = 0; s < 200; ++s) e.step();
  rs.probes(e);  // warms the buffers
  long allocations = 0;
  for (int k = 0; k < 5; ++k) {
    for (int s = 0; s < 10; ++s) e.step();
    const long before = g_allocations.load();
    rs.probes(e);
    allocations += g_allocations.load() - before;
  }
  EXPECT_EQ(allocations, 0);
}

}  // namespace
}  // namespace granwave
