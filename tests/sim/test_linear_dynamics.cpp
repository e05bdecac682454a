// run.method = "linear" (sim/linear_dynamics.h): the linearised transient about the reference.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "run/scene.h"
#include "run/stages.h"
#include "io/h5.h"
#include "sim/linear_dynamics.h"
#include "sim/static_solve.h"
#include "sim_test_util.h"
#include "../scratch_dir.h"

namespace granwave {
namespace {

const auto* const kScratch = test::remove_scratch_at_exit("linear_dynamics");

const char* kScene = "name = \"linear\"\nseed = 4\n[packing]\nn_grains = 1000\n[probes]\npositions = \"1,-2;0,-3\"\n";

std::string run_method(const std::string& root, const std::string& method, std::vector<std::string> sets = {}) {
  sets.push_back("run.method=\"" + method + "\"");
  const Scene scene = granwave::parse_scene(kScene, "test", sets);
  const std::string dir = root + "/" + method;
  std::filesystem::create_directories(dir);
  stage_run(scene, root + "/packing.h5", dir, true);
  return dir + "/run.h5";
}

double peak(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

// Reference: the full nonlinear dynamics at the paper's f = 1e-6 <f>, recorded over the same
// transient (to just past every probe's B'). They differ from the linearised ones by terms of
// relative order f/<f> = 1e-6, and at the reference's near-zero contacts (gaps that close under f),
// whose forces are known only to the packing's residual, 1e-10 <f> = 1e-4 f: one contact off by
// 1e-4 f moves a cell's stress by at most 1e-4 of the peak near the force. So every probe series
// (xx, yy, xy) agrees within 1e-4 of its peak, sample by sample (the same timestep, the same
// sample times), and the events A, B, A', B' fall on the same samples. The final state is the
// direct solve's (the t -> infinity limit of linear dynamics), to round-off.
TEST(LinearDynamics, FollowsTheNonlinearTransientAtASmallForceAndEndsAtTheStaticSolve) {
  const std::string root = test::fresh_dir("linear_dynamics", "against_dynamic").string();
  stage_prepare(granwave::parse_scene(kScene, "test"), root, true);
  const auto lin = h5::File::open(run_method(root, "linear"));
  const auto dyn = h5::File::open(run_method(root, "dynamic", {"run.max_time=3e-5"}));
  const auto sta = h5::File::open(run_method(root, "static"));

  const std::vector<double> tl = lin.read_doubles("/probes/time"), td = dyn.read_doubles("/probes/time");
  ASSERT_GT(tl.size(), 50u);
  ASSERT_LE(tl.size(), td.size());
  for (std::size_t k = 0; k < tl.size(); ++k) ASSERT_EQ(tl[k], td[k]);
  for (const char* c : {"/probes/sigma_xx", "/probes/sigma_yy", "/probes/sigma_xy"}) {
    const std::vector<double> a = lin.read_doubles(c), b = dyn.read_doubles(c);
    std::vector<double> head(b.begin(), b.begin() + static_cast<long>(a.size()));
    const double p = peak(head);
    ASSERT_GT(p, 0.0) << c;
    double diff = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k) diff = std::max(diff, std::abs(a[k] - head[k]));
    EXPECT_LE(diff, 1e-4 * p) << c;
  }
  // The wave events of both, in order: the same kinds at the same probes and sample times.
  auto wave = [](const h5::File& f) {
    std::vector<std::string> out;
    const auto kind = f.read_strings("/events/kind");
    const auto probe = f.read_doubles("/events/probe"), time = f.read_doubles("/events/time");
    for (std::size_t k = 0; k < kind.size(); ++k)
      if (kind[k] == "A" || kind[k] == "B" || kind[k] == "A'" || kind[k] == "B'")
        out.push_back(kind[k] + "@" + std::to_string(static_cast<int>(probe[k])) + ":" + std::to_string(time[k]));
    return out;
  };
  const auto el = wave(lin), ed = wave(dyn);
  EXPECT_EQ(std::count_if(el.begin(), el.end(), [](const std::string& e) { return e.rfind("B'", 0) == 0; }), 2);
  EXPECT_EQ(el, ed);
  // The linear run stopped once its transient was in, far before the nonlinear one's rest.
  const auto kinds = lin.read_strings("/events/kind");
  EXPECT_EQ(kinds.back(), "equilibrium");
  for (const char* c : {"/static/sigma_xx", "/static/sigma_yy", "/static/sigma_xy"}) {
    const std::vector<double> a = lin.read_doubles(c), b = sta.read_doubles(c);
    ASSERT_EQ(a.size(), b.size()) << c;
    const double p = peak(b);
    for (std::size_t k = 0; k < a.size(); ++k) EXPECT_NEAR(a[k], b[k], 1e-12 * p) << c << " cell " << k;
  }
}

/// H = ½ vᵀ M v + ½ uᵀ K u − fᵀ u of the linearised dynamics, from the engine's state alone: its
/// response force is F = f − K u, so ½ uᵀ K u − fᵀ u = −½ uᵀ (f + F) (rotations included).
double linear_energy(const ResponseEngine& e) {
  const PointForce& f = e.point_force();
  double uF = 0.0;
  for (std::size_t a = 0; a < e.ux.size(); ++a)
    uF += e.ux[a] * e.fx[a] + e.uy[a] * e.fy[a] + e.theta[a] * e.torque[a];
  const double uf = e.ux[f.grain] * f.fx + e.uy[f.grain] * f.fy;
  return e.kinetic_energy() - 0.5 * (uf + uF);
}

// Without damping the linearised dynamics are Hamiltonian with the energy H above, and velocity
// Verlet keeps it to O((ω dt)²) of its swing about H = 0 at the start, with no drift: the force
// really is −∇ of ½ uᵀ K u − fᵀ u (K symmetric, no contact opening or sliding), which the
// nonlinear dynamics with friction are not. Over 4000 steps (several crossings of the box by the
// wave) H stays within 2 % of the largest kinetic energy (at dt_safety 0.1, ω dt ≤ 0.63).
TEST(LinearDynamics, ConservesTheQuadraticEnergyWithoutDamping) {
  test::SingleThread one;
  const Packing& pk = test::small_packing(400, 3, true);
  EngineOptions opt;
  opt.friction = true;
  opt.dt_safety = 0.1;
  opt.damping = 0.0;
  opt.damping_rot = 0.0;
  ResponseEngine eng(pk.grains, pk.box, test::glass(), opt);
  const PointForce f{test::central_grain(pk), 0.0, -1e-6 * pk.stats.mean_force};
  eng.set_point_force(f);
  start_linear_dynamics(eng, solve_static_response(pk.grains, pk.box, test::glass(), true, f, pk.rattler));
  double ke_max = 0.0, h_max = 0.0;
  for (int k = 0; k < 400; ++k) {
    eng.step(10);
    ke_max = std::max(ke_max, eng.kinetic_energy());
    h_max = std::max(h_max, std::abs(linear_energy(eng)));
  }
  ASSERT_GT(ke_max, 0.0);
  RecordProperty("energy_swing_over_max_kinetic", test::sci(h_max / ke_max));
  EXPECT_LT(h_max, 0.02 * ke_max);
}

}  // namespace
}  // namespace granwave
