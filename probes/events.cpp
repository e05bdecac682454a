#include "probes/events.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/errors.h"

namespace granwave::probes {

EventRules event_rules(const EventSpec& spec, double force, double cell) {
  EventRules r;
  r.arrival_fraction = spec.arrival_fraction;
  r.noise_factor = spec.noise_factor;
  r.min_amplitude = spec.threshold * force / cell;
  r.peak_window = spec.peak_window;
  r.settle_window = spec.settle_window;
  r.smooth_window = spec.smooth_window;
  r.rise_fraction = spec.rise_fraction;
  r.arrival_tolerance = spec.arrival_tolerance;
  return r;
}
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string num(double v) {
  std::ostringstream out;
  out.precision(6);
  out << v;
  return out.str();
}

void require(bool ok, const std::string& what) {
  if (!ok) throw InputError("event rules: " + what);
}

bool finite_or_nan(double v) { return std::isfinite(v) || std::isnan(v); }

/// Rule 1: does deviation r fire the front trigger?
bool triggers(double r, int sign, double threshold) {
  return sign == 0 ? std::abs(r) > threshold : sign * r > threshold;
}

std::string sign_text(int sign) { return sign > 0 ? "+(σ − σ(t0))" : "−(σ − σ(t0))"; }

std::string threshold_text(const detail::EventSetup& s, const EventRules& r) {
  const std::string inflation = s.baseline_samples > 0
                                    ? " × √(1 + 1/p), p = " + std::to_string(s.baseline_samples) +
                                          " samples averaged into σ(t0)"
                                    : std::string();
  return "θ = " + num(s.threshold) + " N/m (max of noise_factor = " + num(r.noise_factor) +
         " × noise = " + num(s.noise) + " N/m" + inflation +
         ", min_amplitude = " + num(r.min_amplitude) +
         " N/m, relative_floor × |σ(t0)| = " + num(r.relative_floor) + " × " +
         num(std::abs(s.base)) + " N/m)";
}

/// Linear interpolation of the upward crossing of `level` by s between samples i and i + 1.
double crossing_time(double ti, double tj, double si, double sj, double level) {
  return sj > si ? ti + (level - si) / (sj - si) * (tj - ti) : tj;
}

/// Rules 3 and 5 (front, front'): last upward crossing of `level` before `peak`, searching
/// back to `lower` (inclusive). `s` maps a sample index to sign·(σ − σ(t0)).
template <class S>
ResponseEvent front_event(const std::string& kind, const double* t, S s, long peak, long lower,
                          double level, double base, int sign, const std::string& rule) {
  long i = peak;
  while (i > lower && s(i - 1) >= level) --i;
  ResponseEvent e;
  e.kind = kind;
  e.sample = i;
  // Either s(i − 1) < level ≤ s(i), or every sample from `lower` on is at or above the level.
  e.time = i > lower ? crossing_time(t[i - 1], t[i], s(i - 1), s(i), level) : t[i];
  e.value = base + sign * level;
  e.rule = rule;
  return e;
}

/// The shared computation of everything that rules 1-6 need before the first analysed sample.
/// `p` samples have t ≤ t0 (p < n); t[0], t[1] give dt.
detail::EventSetup make_setup(const double* t, const double* x, long p, const ResponseContext& c,
                              const EventRules& r) {
  detail::EventSetup s;
  s.dt = t[1] - t[0];
  double mean = x[0];
  if (p > 0) {
    double sum = 0.0;
    for (long i = 0; i < p; ++i) sum += x[i];
    mean = sum / p;
  }
  s.base = std::isfinite(c.sigma_t0) ? c.sigma_t0 : mean;
  s.noise = c.noise;
  if (p >= 2) {
    double ss = 0.0;
    for (long i = 0; i < p; ++i) ss += (x[i] - mean) * (x[i] - mean);
    s.noise = std::max(s.noise, std::sqrt(ss / (p - 1)));
  }
  // r = σ − σ(t0) carries the noise of σ and that of σ(t0) when it is estimated from p samples
  // (one, the first sample, if none precedes t0): its standard deviation is noise·√(1 + 1/p).
  s.baseline_samples = std::isfinite(c.sigma_t0) ? 0 : std::max(p, 1L);
  const double inflation =
      s.baseline_samples > 0 ? std::sqrt(1.0 + 1.0 / double(s.baseline_samples)) : 1.0;
  s.threshold = std::max(
      {r.noise_factor * s.noise * inflation, r.min_amplitude, r.relative_floor * std::abs(s.base)});
  s.n_peak = std::max(1L, std::lround(r.peak_window / s.dt));
  s.n_settle = std::max(1L, std::lround(r.settle_window / s.dt));
  s.half = std::max(0L, std::lround(r.smooth_window / (2.0 * s.dt)));
  const bool speed = std::isfinite(c.wave_speed);
  if (speed && std::isfinite(c.distance)) {
    s.travel_time = c.distance / c.wave_speed;
    s.arm_front = c.t0 + (1.0 - r.arrival_tolerance) * s.travel_time;
  }
  if (std::isfinite(c.t_reflection_expected)) {
    s.t_reflection = c.t_reflection_expected;
  } else if (speed && std::isfinite(c.distance) && std::isfinite(c.wall_distance)) {
    s.t_reflection = c.t0 + (c.distance + 2.0 * c.wall_distance) / c.wave_speed;
  }
  if (std::isfinite(s.t_reflection))
    s.arm_reflect = c.t0 + (1.0 - r.arrival_tolerance) * (s.t_reflection - c.t0);
  return s;
}

std::string front_rule(const detail::EventSetup& s, const EventRules& r, int sign, bool sign_given,
                       double t_trig) {
  std::string rule = "front: last upward crossing before A of the level arrival_fraction = " +
                     num(r.arrival_fraction) + " × s_A by s = " + sign_text(sign) +
                     ", linearly interpolated; the front was triggered at t = " + num(t_trig) +
                     " s, the first sample with " + (sign_given ? sign_text(sign) : "|σ − σ(t0)|") +
                     " > " + threshold_text(s, r);
  if (std::isfinite(s.arm_front))
    rule += ", not before t = " + num(s.arm_front) +
            " s ((1 − arrival_tolerance = " + num(r.arrival_tolerance) +
            ") × distance/c = " + num(s.travel_time) + " s after t0)";
  return rule;
}

std::string reflected_front_rule(const EventRules& r) {
  return "front': last upward crossing before A' of s_B + arrival_fraction = " +
         num(r.arrival_fraction) + " × (s_A' − s_B), linearly interpolated, not before B";
}

std::string peak_rule(const std::string& kind, const detail::EventSetup& s, const EventRules& r,
                      int sign, const std::string& trigger, double t_trig) {
  return kind + ": first running maximum of s = " + sign_text(sign) + " after the " + trigger +
         " trigger at t = " + num(t_trig) +
         " s that no sample exceeds during the next n_peak = " + std::to_string(s.n_peak) +
         " samples (peak_window = " + num(r.peak_window) + " s, dt = " + num(s.dt) +
         " s); σ(t0) = " + num(s.base) + " N/m";
}

std::string level_rule(const std::string& kind, const detail::EventSetup& s, const EventRules& r,
                       double arm, double t_rise) {
  const std::string after = kind == "B" ? "A" : "A'";
  std::string rule =
      kind + ": minimum of the moving mean m over 2h + 1 = " + std::to_string(2 * s.half + 1) +
      " samples (smooth_window = " + num(r.smooth_window) +
      " s) from n_settle = " + std::to_string(s.n_settle) +
      " samples (settle_window = " + num(r.settle_window) + " s) after " + after;
  if (std::isnan(t_rise)) {
    rule += " to the end of the series (no rise of m by more than max(rise_fraction = " +
            num(r.rise_fraction) + " × (s_" + after + " − min), θ = " + num(s.threshold) + " N/m))";
  } else {
    rule +=
        " until m rose above its minimum by more than max(rise_fraction = " + num(r.rise_fraction) +
        " × (s_" + after + " − min), θ = " + num(s.threshold) + " N/m) at t = " + num(t_rise) +
        " s (" + (kind == "B" ? "the reflected front" : "a later front") + ")";
    if (std::isfinite(arm))
      rule += ", not looked for before t = " + num(arm) +
              " s ((1 − arrival_tolerance = " + num(r.arrival_tolerance) +
              ") × (t_R − t0), t_R = " + num(s.t_reflection) + " s)";
  }
  return rule + "; value: the smoothed level σ(t0) + sign·m";
}

void validate_series(const double* t, const double* x, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(t[i]) || !std::isfinite(x[i]))
      throw InputError("event detection: sample " + std::to_string(i) + " is not finite");
    if (i > 0 && !(t[i] > t[i - 1]))
      throw InputError("event detection: time does not increase at sample " + std::to_string(i));
  }
}

}  // namespace

void EventRules::validate() const {
  require(arrival_fraction > 0.0 && arrival_fraction < 1.0, "arrival_fraction must be in (0, 1)");
  require(noise_factor >= 0.0 && std::isfinite(noise_factor), "noise_factor must be >= 0");
  require(min_amplitude >= 0.0 && std::isfinite(min_amplitude), "min_amplitude must be >= 0 N/m");
  require(relative_floor >= 0.0 && std::isfinite(relative_floor), "relative_floor must be >= 0");
  require(peak_window >= 0.0 && std::isfinite(peak_window), "peak_window must be >= 0 s");
  require(settle_window >= 0.0 && std::isfinite(settle_window), "settle_window must be >= 0 s");
  require(smooth_window >= 0.0 && std::isfinite(smooth_window), "smooth_window must be >= 0 s");
  require(rise_fraction > 0.0 && rise_fraction <= 1.0, "rise_fraction must be in (0, 1]");
  require(arrival_tolerance >= 0.0 && arrival_tolerance <= 1.0,
          "arrival_tolerance must be in [0, 1]");
}

void ResponseContext::validate() const {
  auto check = [](bool ok, const std::string& what) {
    if (!ok) throw InputError("event context: " + what);
  };
  check(std::isfinite(t0), "t0 must be finite");
  check(finite_or_nan(distance) && !(distance < 0.0), "distance must be >= 0 m or unknown");
  check(finite_or_nan(wall_distance) && !(wall_distance < 0.0),
        "wall_distance must be >= 0 m or unknown");
  check(finite_or_nan(wave_speed) && !(wave_speed <= 0.0), "wave_speed must be > 0 m/s or unknown");
  check(finite_or_nan(t_reflection_expected) && !(t_reflection_expected <= t0),
        "t_reflection_expected must be after t0 or unknown");
  check(finite_or_nan(sigma_t0), "sigma_t0 must be finite or unknown");
  check(std::isfinite(noise) && noise >= 0.0, "noise must be >= 0 N/m");
  check(sign >= -1 && sign <= 1, "sign must be -1, 0 or +1");
}

ResponseEvents detect_events(const std::vector<double>& time, const std::vector<double>& sigma,
                             const ResponseContext& context, const EventRules& rules) {
  rules.validate();
  context.validate();
  if (time.size() != sigma.size())
    throw InputError("event detection: time and sigma have different lengths");
  validate_series(time.data(), sigma.data(), time.size());
  ResponseEvents out;
  const long n = static_cast<long>(time.size());
  if (n < 2) return out;
  const double* t = time.data();
  const double* x = sigma.data();
  const long p = std::upper_bound(time.begin(), time.end(), context.t0) - time.begin();
  if (p == n) return out;
  const detail::EventSetup su = make_setup(t, x, p, context, rules);
  const long first = p > 0 ? p : 0;

  // Prefix sums of r over the analysed samples, for the moving mean m.
  std::vector<double> cumulative(1, 0.0);
  for (long i = first; i < n; ++i) cumulative.push_back(cumulative.back() + (x[i] - su.base));

  // Rule 1: front trigger.
  long trigger = -1;
  for (long i = first; i < n && trigger < 0; ++i)
    if (t[i] >= su.arm_front && triggers(x[i] - su.base, context.sign, su.threshold)) trigger = i;
  if (trigger < 0) return out;
  const int sign = context.sign != 0 ? context.sign : (x[trigger] - su.base > 0.0 ? 1 : -1);
  auto s = [&](long i) { return sign * (x[i] - su.base); };
  auto m = [&](long j) {
    const long lo = std::max(first, j - su.half), hi = std::min(n - 1, j + su.half);
    return sign * (cumulative[hi + 1 - first] - cumulative[lo - first]) / double(hi - lo + 1);
  };
  // Rules 2 and 5: the first running maximum that stands for n_peak samples.
  auto find_peak = [&](long from) -> long {
    long candidate = from;
    for (long i = from + 1; i < n; ++i) {
      if (s(i) > s(candidate))
        candidate = i;
      else if (i - candidate >= su.n_peak)
        return candidate;
    }
    return -1;
  };
  // Rules 4 and 6: minimum of m after the settle window until m rises; {argmin, rise or -1}.
  auto find_level = [&](long peak, double arm) -> std::pair<long, long> {
    long argmin = -1;
    double min = 0.0;
    for (long j = peak + su.n_settle; j < n; ++j) {
      const double mj = m(j);
      if (argmin >= 0 && t[j] >= arm &&
          mj - min > std::max(rules.rise_fraction * (s(peak) - min), su.threshold))
        return {argmin, j};
      if (argmin < 0 || mj < min) {
        argmin = j;
        min = mj;
      }
    }
    return {argmin, -1};
  };
  auto level_event = [&](const std::string& kind, long argmin, long rise, double arm) {
    return ResponseEvent{kind, argmin, t[argmin], su.base + sign * m(argmin),
                         level_rule(kind, su, rules, arm, rise >= 0 ? t[rise] : std::nan(""))};
  };
  auto peak_event = [&](const std::string& kind, long peak, const std::string& trig, long from) {
    return ResponseEvent{kind, peak, t[peak], x[peak],
                         peak_rule(kind, su, rules, sign, trig, t[from])};
  };

  const long a = find_peak(trigger);
  if (a < 0) return out;
  out.front = front_event("front", t, s, a, first, rules.arrival_fraction * s(a), su.base, sign,
                          front_rule(su, rules, sign, context.sign != 0, t[trigger]));
  out.events.push_back(peak_event("A", a, "front", trigger));

  const auto [b, rise] = find_level(a, su.arm_reflect);
  if (b < 0) return out;
  out.events.push_back(level_event("B", b, rise, su.arm_reflect));
  if (rise < 0) return out;

  const long a2 = find_peak(rise);
  if (a2 < 0) return out;
  const double sb = m(b);
  out.reflected_front =
      front_event("front'", t, s, a2, b, sb + rules.arrival_fraction * (s(a2) - sb), su.base, sign,
                  reflected_front_rule(rules));
  out.events.push_back(peak_event("A'", a2, "reflected-front", rise));

  const auto [b2, rise2] = find_level(a2, -kInf);
  if (b2 < 0) return out;
  out.events.push_back(level_event("B'", b2, rise2, -kInf));
  return out;
}

// ---------------------------------------------------------------------------------------------
// Online detector: the same rules as detect_events, as a state machine with one cursor that
// resumes where the data ran out. A stage that needs m_j waits for sample j + h.

OnlineEventDetector::OnlineEventDetector(ResponseContext context, EventRules rules)
    : context_(context), rules_(rules) {
  rules_.validate();
  context_.validate();
}

std::vector<ResponseEvent> OnlineEventDetector::push(double t, double sigma) {
  if (finished_) throw std::logic_error("OnlineEventDetector::push after finish()");
  if (!std::isfinite(t) || !std::isfinite(sigma))
    throw InputError("event detection: sample " + std::to_string(t_.size()) + " is not finite");
  if (!t_.empty() && !(t > t_.back()))
    throw InputError("event detection: time does not increase at sample " +
                     std::to_string(t_.size()));
  t_.push_back(t);
  x_.push_back(sigma);
  fresh_.clear();
  if (stage_ == Stage::baseline) {
    if (t_.size() >= 2 && t_.back() > context_.t0) start();
  } else {
    cumulative_.push_back(cumulative_.back() + (sigma - setup_.base));
  }
  advance(false);
  return fresh_;
}

std::vector<ResponseEvent> OnlineEventDetector::finish() {
  fresh_.clear();
  if (!finished_) {
    finished_ = true;
    advance(true);
    stage_ = Stage::done;
  }
  return fresh_;
}

void OnlineEventDetector::start() {
  const long n = static_cast<long>(t_.size());
  const long p = std::upper_bound(t_.begin(), t_.end(), context_.t0) - t_.begin();
  setup_ = make_setup(t_.data(), x_.data(), p, context_, rules_);
  first_ = p > 0 ? p : 0;
  cumulative_.assign(1, 0.0);
  for (long i = first_; i < n; ++i)
    cumulative_.push_back(cumulative_.back() + (x_[i] - setup_.base));
  stage_ = Stage::front;
  cursor_ = first_;
}

double OnlineEventDetector::smoothed(long j) const {
  const long n = static_cast<long>(t_.size());
  const long lo = std::max(first_, j - setup_.half), hi = std::min(n - 1, j + setup_.half);
  return sign_ * (cumulative_[hi + 1 - first_] - cumulative_[lo - first_]) / double(hi - lo + 1);
}

void OnlineEventDetector::confirm_peak(long peak) {
  auto s = [this](long i) { return sign_ * (x_[i] - setup_.base); };
  peak_ = peak;
  if (phase_ == 0) {
    result_.front = front_event(
        "front", t_.data(), s, peak, first_, rules_.arrival_fraction * s(peak), setup_.base, sign_,
        front_rule(setup_, rules_, sign_, context_.sign != 0, t_[trigger_]));
  } else {
    result_.reflected_front = front_event("front'", t_.data(), s, peak, level_sample_,
                                          level_ + rules_.arrival_fraction * (s(peak) - level_),
                                          setup_.base, sign_, reflected_front_rule(rules_));
  }
  const std::string kind = phase_ == 0 ? "A" : "A'";
  const ResponseEvent e{kind, peak, t_[peak], x_[peak],
                        peak_rule(kind, setup_, rules_, sign_,
                                  phase_ == 0 ? "front" : "reflected-front", t_[trigger_])};
  result_.events.push_back(e);
  fresh_.push_back(e);
  stage_ = Stage::level;
  cursor_ = peak + setup_.n_settle;
  argmin_ = -1;
  min_ = 0.0;
}

void OnlineEventDetector::emit_level(long argmin, long rise) {
  const std::string kind = phase_ == 0 ? "B" : "B'";
  const double arm = phase_ == 0 ? setup_.arm_reflect : -kInf;
  level_sample_ = argmin;
  level_ = smoothed(argmin);  // argmin + h is already known, as in detect_events
  const ResponseEvent e{kind, argmin, t_[argmin], setup_.base + sign_ * level_,
                        level_rule(kind, setup_, rules_, arm, rise >= 0 ? t_[rise] : std::nan(""))};
  result_.events.push_back(e);
  fresh_.push_back(e);
}

void OnlineEventDetector::advance(bool at_end) {
  const long n = static_cast<long>(t_.size());
  auto s = [this](long i) { return sign_ * (x_[i] - setup_.base); };
  while (true) {
    switch (stage_) {
      case Stage::baseline:
      case Stage::done:
        return;
      case Stage::front: {
        if (cursor_ >= n) return;
        const long i = cursor_++;
        const double r = x_[i] - setup_.base;
        if (t_[i] >= setup_.arm_front && triggers(r, context_.sign, setup_.threshold)) {
          sign_ = context_.sign != 0 ? context_.sign : (r > 0.0 ? 1 : -1);
          trigger_ = candidate_ = i;
          stage_ = Stage::peak;
        }
        break;
      }
      case Stage::peak: {
        if (cursor_ >= n) return;
        const long i = cursor_++;
        if (s(i) > s(candidate_))
          candidate_ = i;
        else if (i - candidate_ >= setup_.n_peak)
          confirm_peak(candidate_);
        break;
      }
      case Stage::level: {
        const long j = cursor_;
        if (j >= n) {
          // The series ended (or has not reached the level window yet).
          if (at_end && argmin_ >= 0) emit_level(argmin_, -1);
          if (at_end) stage_ = Stage::done;
          return;
        }
        if (!at_end && j + setup_.half > n - 1) return;  // m_j not known yet
        const double mj = smoothed(j);
        const double arm = phase_ == 0 ? setup_.arm_reflect : -kInf;
        if (argmin_ >= 0 && t_[j] >= arm &&
            mj - min_ > std::max(rules_.rise_fraction * (s(peak_) - min_), setup_.threshold)) {
          emit_level(argmin_, j);
          if (phase_ == 0) {
            phase_ = 1;
            trigger_ = candidate_ = j;
            cursor_ = j + 1;
            stage_ = Stage::peak;
          } else {
            stage_ = Stage::done;
          }
          break;
        }
        if (argmin_ < 0 || mj < min_) {
          argmin_ = j;
          min_ = mj;
        }
        ++cursor_;
        break;
      }
    }
  }
}

}  // namespace granwave::probes
