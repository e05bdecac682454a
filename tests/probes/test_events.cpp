// Event detection (probes/events.h) on synthetic responses built like the paper's Fig. 3a:
// a front (smoothed step) with a peak A, a relaxation to a plateau B, a reflected front with a
// smaller peak A' and a relaxation to B'. The references are the noiseless construction.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <stdexcept>
#include <vector>

#include "probes/events.h"
#include "core/errors.h"

namespace granwave::probes {
namespace {

constexpr double us = 1e-6;  // [s]

double logistic(double u) { return 1.0 / (1.0 + std::exp(-u)); }

/// σ(t) [N/m]: static level σ0, direct front (step P at t1, Gaussian bump G at tA, overshoot D
/// relaxing with time constant τ), reflected front (P2 at t2, bump G2 at tA2, overshoot D2).
struct Response {
  double sigma0 = 10.0, P = 1.0, G = 2.0, D = 0.5;
  double P2 = 0.5, G2 = 0.8, D2 = 0.25;
  double t1 = 20 * us, tA = 23 * us, t2 = 60 * us, tA2 = 63 * us;
  double width = 0.5 * us, bump = 1.0 * us, tau = 15 * us;
  double operator()(double t) const {
    auto front = [&](double P_, double G_, double D_, double ts, double tp) {
      return P_ * logistic((t - ts) / width) + G_ * std::exp(-0.5 * std::pow((t - tp) / bump, 2)) +
             D_ * std::exp(-(t - tp) / tau) * logistic((t - tp) / width);
    };
    return sigma0 + front(P, G, D, t1, tA) + front(P2, G2, D2, t2, tA2);
  }
};

struct Series {
  std::vector<double> t, sigma;
};

/// Samples f every dt from t_begin to t_end with Gaussian noise (fixed seed).
Series sample(const std::function<double(double)>& f, double t_begin, double t_end, double dt,
              double noise, unsigned seed = 12345) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  Series s;
  const long n = std::lround((t_end - t_begin) / dt) + 1;
  for (long i = 0; i < n; ++i) {
    const double t = t_begin + i * dt;
    s.t.push_back(t);
    s.sigma.push_back(f(t) + noise * gauss(rng));
  }
  return s;
}

/// The rules used with the synthetic response (dt = 0.1 µs): a peak must stand 3 µs (longer
/// than the noise wiggles, shorter than the bump), the relaxation is followed from 6 µs after
/// it, smoothing over 2 µs (21 samples) divides the noise on m by √21.
EventRules test_rules() {
  EventRules r;
  r.peak_window = 3 * us;
  r.settle_window = 6 * us;
  r.smooth_window = 2 * us;
  return r;
}

/// Extremum of the noiseless f on [a, b] by dense sampling (step 1 ns ≪ dt).
std::pair<double, double> extremum(const std::function<double(double)>& f, double a, double b,
                                   bool maximum) {
  double best_t = a, best = f(a);
  for (double t = a; t <= b; t += 1e-9) {
    const double v = f(t);
    if (maximum ? v > best : v < best) {
      best = v;
      best_t = t;
    }
  }
  return {best_t, best};
}

const ResponseEvent* find(const ResponseEvents& r, const std::string& kind) {
  for (const auto& e : r.events)
    if (e.kind == kind) return &e;
  return nullptr;
}

/// Feeds the series one sample at a time; `emitted_at[k]` is the push index that returned
/// event k, or −1 if it came from finish().
ResponseEvents run_online(const Series& s, const ResponseContext& c, const EventRules& r,
                          std::vector<long>* emitted_at = nullptr) {
  OnlineEventDetector detector(c, r);
  for (std::size_t i = 0; i < s.t.size(); ++i) {
    const std::size_t fresh = detector.push(s.t[i], s.sigma[i]).size();
    if (emitted_at) emitted_at->insert(emitted_at->end(), fresh, static_cast<long>(i));
  }
  const std::size_t fresh = detector.finish().size();
  if (emitted_at) emitted_at->insert(emitted_at->end(), fresh, -1L);
  return detector.result();
}

void expect_same_event(const ResponseEvent& a, const ResponseEvent& b) {
  EXPECT_EQ(a.kind, b.kind);
  EXPECT_EQ(a.sample, b.sample) << a.kind;
  EXPECT_EQ(a.time, b.time) << a.kind;  // same samples and arithmetic: bit-identical
  EXPECT_DOUBLE_EQ(a.value, b.value) << a.kind;
  EXPECT_EQ(a.rule, b.rule);
}

void expect_same(const ResponseEvents& online, const ResponseEvents& offline) {
  ASSERT_EQ(online.events.size(), offline.events.size());
  for (std::size_t k = 0; k < online.events.size(); ++k)
    expect_same_event(online.events[k], offline.events[k]);
  ASSERT_EQ(online.front.has_value(), offline.front.has_value());
  if (online.front) expect_same_event(*online.front, *offline.front);
  ASSERT_EQ(online.reflected_front.has_value(), offline.reflected_front.has_value());
  if (online.reflected_front) expect_same_event(*online.reflected_front, *offline.reflected_front);
}

TEST(EventDetection, FindsABAprimeBprimeOfSyntheticResponse) {
  const Response f;
  const double dt = 0.1 * us, noise = 0.01, T = 130 * us;
  const Series s = sample(f, 0.0, T, dt, noise);
  ResponseContext c;
  c.noise = noise;
  const EventRules rules = test_rules();
  const ResponseEvents r = detect_events(s.t, s.sigma, c, rules);
  ASSERT_EQ(r.events.size(), 4u);
  EXPECT_EQ(r.events[0].kind, "A");
  EXPECT_EQ(r.events[1].kind, "B");
  EXPECT_EQ(r.events[2].kind, "A'");
  EXPECT_EQ(r.events[3].kind, "B'");

  // The tolerances below are ≈ 4σ of the noise effect; over 500 seeds the worst deviations
  // were A 0.18 µs / 0.034 N/m, A' 0.26 µs / 0.035 N/m, B 0.006 N/m, B' 0.009 N/m, front
  // 0.08 µs, front' 0.15 µs.
  // Peaks: the noiseless maximum. Near a peak of curvature G/bump² (2 N/m per µs² for A,
  // 0.8 for A'), a noise of 0.01 N/m (up to 4σ among the top samples) moves the sampled maximum
  // by up to √(2·0.04/curvature) = 0.2 µs (A), 0.32 µs (A') and raises it by up to 0.04 N/m.
  const auto [tA, vA] = extremum(f, f.t1, f.t2, true);
  const auto [tA2, vA2] = extremum(f, f.t2, T, true);
  EXPECT_NEAR(find(r, "A")->time, tA, 0.3 * us);
  EXPECT_NEAR(find(r, "A")->value, vA, 0.04);
  EXPECT_NEAR(find(r, "A'")->time, tA2, 0.4 * us);
  EXPECT_NEAR(find(r, "A'")->value, vA2, 0.04);
  EXPECT_GT(vA - f.sigma0, vA2 - find(r, "B")->value);  // A' is the smaller peak

  // Levels: the noiseless minimum of the relaxation before the reflected front (B) and to the
  // end (B'). m averages 21 samples, σ_m = 0.01/√21 ≈ 0.002 N/m; its minimum over a few
  // hundred correlated values lies ≲ 4σ_m below: tolerance 0.01 N/m; at the end of the series
  // the window is cut to h + 1 = 11 samples (σ_m = 0.003 N/m), so 0.015 N/m for B'. The
  // plateaus are flat (slope ≈ 3e-3 N/m per µs), so the time is only required to fall where f
  // is within 0.02 N/m of its minimum.
  const double vB = extremum(f, f.tA + rules.settle_window, f.t2, false).second;
  const double vB2 = extremum(f, f.tA2 + rules.settle_window, T, false).second;
  const ResponseEvent& B = *find(r, "B");
  const ResponseEvent& B2 = *find(r, "B'");
  EXPECT_NEAR(B.value, vB, 0.01);
  EXPECT_NEAR(B2.value, vB2, 0.015);
  EXPECT_LT(f(B.time) - vB, 0.02);
  EXPECT_LT(B.time, f.t2);  // before the reflected front
  EXPECT_GT(B.time, tA);
  EXPECT_LT(f(B2.time) - vB2, 0.02);
  EXPECT_GT(B2.time, tA2);

  // Fronts: the noiseless crossing of 10 % of the peak deviation (bisection on f). The rising
  // edges have slopes ≈ 0.5 and 0.25 N/m per µs, so 0.01 N/m of noise shifts them by ≈ 0.02
  // and 0.04 µs per σ: 0.1 µs and 0.2 µs.
  auto crossing = [&](double level, double a, double b) {
    for (int k = 0; k < 60; ++k) {
      const double mid = 0.5 * (a + b);
      (f(mid) < level ? a : b) = mid;
    }
    return 0.5 * (a + b);
  };
  ASSERT_TRUE(r.front && r.reflected_front);
  EXPECT_NEAR(r.front->time, crossing(f.sigma0 + 0.1 * (vA - f.sigma0), 0.0, tA), 0.1 * us);
  EXPECT_NEAR(r.reflected_front->time, crossing(vB + 0.1 * (vA2 - vB), f.t2 - 5 * us, tA2),
              0.2 * us);
}

TEST(EventDetection, OnlineAgreesWithOfflineAndReportsAsSoonAsCertain) {
  const Response f;
  const double dt = 0.1 * us, noise = 0.01;
  const Series s = sample(f, 0.0, 130 * us, dt, noise);
  ResponseContext c;
  c.noise = noise;
  const EventRules rules = test_rules();
  std::vector<long> emitted_at;
  const ResponseEvents online = run_online(s, c, rules, &emitted_at);
  const ResponseEvents offline = detect_events(s.t, s.sigma, c, rules);
  expect_same(online, offline);
  ASSERT_EQ(emitted_at.size(), 4u);
  const long n_peak = 30;                                      // round(3 µs / 0.1 µs)
  EXPECT_EQ(emitted_at[0], online.events[0].sample + n_peak);  // A: its window just passed
  EXPECT_GT(emitted_at[1], online.events[1].sample);           // B: once the rise is seen,
  EXPECT_LT(emitted_at[1], online.events[2].sample);           //    before A'
  EXPECT_EQ(emitted_at[2], online.events[2].sample + n_peak);  // A'
  EXPECT_EQ(emitted_at[3], -1);                                // B': only the end makes it certain
}

TEST(EventDetection, OnlineAgreesWithOfflineOnVariants) {
  const double dt = 0.1 * us, noise = 0.01;
  const EventRules rules = test_rules();
  Response mirrored;  // a tensile response: every deviation reversed
  mirrored.P = -1.0, mirrored.G = -2.0, mirrored.D = -0.5;
  mirrored.P2 = -0.5, mirrored.G2 = -0.8, mirrored.D2 = -0.25;
  struct Case {
    const char* name;
    Response f;
    double t_begin, t_end;
    int sign;
    double sigma_t0 = std::nan("");
  };
  const std::vector<Case> cases = {
      {"full", Response{}, 0.0, 130 * us, 0},
      {"samples before t0", Response{}, -5 * us, 130 * us, 0},
      {"ends inside A' window", Response{}, 0.0, 63.5 * us, 0},
      {"ends before the reflection", Response{}, 0.0, 50 * us, 0},
      {"ends inside A window", Response{}, 0.0, 23.5 * us, 0},
      {"tensile, sign from the front", mirrored, 0.0, 130 * us, 0},
      {"tensile, sign given", mirrored, 0.0, 130 * us, -1},
      {"sigma(t0) given", Response{}, 0.0, 130 * us, 0, 10.0},
      {"sigma(t0) given, samples before t0", Response{}, -5 * us, 130 * us, 0, 10.0},
  };
  for (const Case& k : cases) {
    SCOPED_TRACE(k.name);
    const Series s = sample(k.f, k.t_begin, k.t_end, dt, noise, 99);
    ResponseContext c;
    c.noise = noise;
    c.sign = k.sign;
    c.sigma_t0 = k.sigma_t0;
    expect_same(run_online(s, c, rules), detect_events(s.t, s.sigma, c, rules));
  }
}

TEST(EventDetection, TensileResponseGivesMirroredEvents) {
  // Reversing every deviation about σ0 (and the noise) must give the same samples, with the
  // values mirrored: the rules only see s = sign·(σ − σ(t0)).
  const double dt = 0.1 * us, noise = 0.01;
  const Series s = sample(Response{}, 0.0, 130 * us, dt, noise);
  Series m = s;
  for (double& v : m.sigma) v = 2 * Response{}.sigma0 - v;
  ResponseContext c;
  c.noise = noise;
  const ResponseEvents up = detect_events(s.t, s.sigma, c, test_rules());
  const ResponseEvents down = detect_events(m.t, m.sigma, c, test_rules());
  ASSERT_EQ(up.events.size(), 4u);
  ASSERT_EQ(down.events.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(up.events[k].sample, down.events[k].sample);
    EXPECT_NEAR(up.events[k].value + down.events[k].value, 2 * Response{}.sigma0, 1e-9);
  }
}

TEST(EventDetection, NoEventsOnZeroConstantOrPureNoise) {
  const double dt = 0.1 * us;
  const EventRules rules = test_rules();
  ResponseContext c;
  const Series zero = sample([](double) { return 0.0; }, 0.0, 100 * us, dt, 0.0);
  const Series constant = sample([](double) { return 10.0; }, 0.0, 100 * us, dt, 0.0);
  for (const Series* s : {&zero, &constant}) {
    const ResponseEvents r = detect_events(s->t, s->sigma, c, rules);
    EXPECT_TRUE(r.events.empty());
    EXPECT_FALSE(r.front);
    EXPECT_TRUE(run_online(*s, c, rules).events.empty());
  }
  // White noise of σ = 0.01 N/m, 2000 samples, θ = 5 standard deviations of σ − σ(t0): a
  // false front in about 1 series in 1000 (1 and 2 in 2000 seeds were measured for the two
  // cases below); ten fixed seeds. First with the noise given, then estimated before t0.
  for (unsigned seed = 1; seed <= 10; ++seed) {
    SCOPED_TRACE(seed);
    const Series noisy = sample([](double) { return 10.0; }, 0.0, 200 * us, dt, 0.01, seed);
    ResponseContext given;
    given.noise = 0.01;
    EXPECT_TRUE(detect_events(noisy.t, noisy.sigma, given, rules).events.empty());
    EXPECT_TRUE(run_online(noisy, given, rules).events.empty());
    ResponseContext estimated;
    estimated.t0 = 50 * us;  // 500 samples before t0 give the noise level
    EXPECT_TRUE(detect_events(noisy.t, noisy.sigma, estimated, rules).events.empty());
  }
}

TEST(EventDetection, ExpectedSpeedBracketsTheFronts) {
  // A spike before the front: without a speed it is taken for the front; with c = 200 m/s and
  // the probe 4 mm from the force and 4 mm from the wall, the front is expected at 20 µs and
  // the reflection at (4 + 2·4) mm / c = 60 µs, which the construction matches.
  const Response f;
  auto spiked = [&](double t) { return f(t) + (std::abs(t - 5 * us) < 0.05 * us ? 3.0 : 0.0); };
  const double dt = 0.1 * us, noise = 0.01;
  const Series s = sample(spiked, 0.0, 130 * us, dt, noise);
  ResponseContext c;
  c.noise = noise;
  const EventRules rules = test_rules();
  const ResponseEvents blind = detect_events(s.t, s.sigma, c, rules);
  ASSERT_FALSE(blind.events.empty());
  EXPECT_NEAR(blind.events[0].time, 5 * us, 0.1 * us);

  c.wave_speed = 200.0;
  c.distance = 4e-3;
  c.wall_distance = 4e-3;
  const ResponseEvents r = detect_events(s.t, s.sigma, c, rules);
  ASSERT_EQ(r.events.size(), 4u);
  EXPECT_NEAR(find(r, "A")->time, f.tA, 0.3 * us);
  EXPECT_NEAR(find(r, "A'")->time, f.tA2, 0.4 * us);
  EXPECT_NE(find(r, "B")->rule.find("t_R = 6e-05 s"), std::string::npos) << find(r, "B")->rule;
  EXPECT_NE(r.front->rule.find("not before t = 1.4e-05 s"), std::string::npos) << r.front->rule;
  expect_same(run_online(s, c, rules), r);
}

TEST(EventDetection, RulesStateTheirParameterValues) {
  const Series s = sample(Response{}, 0.0, 130 * us, 0.1 * us, 0.01);
  ResponseContext c;
  c.noise = 0.01;
  const ResponseEvents r = detect_events(s.t, s.sigma, c, test_rules());
  ASSERT_EQ(r.events.size(), 4u);
  EXPECT_NE(r.events[0].rule.find("n_peak = 30 samples (peak_window = 3e-06 s"), std::string::npos)
      << r.events[0].rule;
  EXPECT_NE(r.events[1].rule.find("smooth_window = 2e-06 s"), std::string::npos);
  EXPECT_NE(r.events[1].rule.find("rise_fraction = 0.2"), std::string::npos);
  EXPECT_NE(r.events[3].rule.find("to the end of the series"), std::string::npos)
      << r.events[3].rule;
  // θ = 5 × 0.01 N/m × √2: σ(t0) is the first sample, whose own noise adds to that of σ.
  EXPECT_NE(r.front->rule.find("θ = 0.0707107 N/m"), std::string::npos) << r.front->rule;
  EXPECT_NE(r.front->rule.find("p = 1 samples"), std::string::npos) << r.front->rule;
  c.sigma_t0 = 10.0;  // known σ(t0) instead of the (noisy) first sample
  EXPECT_NE(detect_events(s.t, s.sigma, c, test_rules()).events[0].rule.find("σ(t0) = 10 N/m"),
            std::string::npos);
}

TEST(EventDetection, RejectsInvalidInput) {
  ResponseContext c;
  EventRules bad;
  bad.arrival_fraction = 1.5;
  EXPECT_THROW(detect_events({0.0, 1.0}, {0.0, 0.0}, c, bad), InputError);
  EXPECT_THROW(detect_events({0.0, 1.0, 1.0}, {0.0, 0.0, 0.0}, c), InputError);
  EXPECT_THROW(detect_events({0.0, 1.0}, {0.0}, c), InputError);
  c.wave_speed = -1.0;
  EXPECT_THROW(OnlineEventDetector{c}, InputError);
  OnlineEventDetector d(ResponseContext{});
  d.push(0.0, 1.0);
  EXPECT_THROW(d.push(0.0, 1.0), InputError);
  d.finish();
  EXPECT_THROW(d.push(1.0, 1.0), std::logic_error);
}

}  // namespace
}  // namespace granwave::probes
