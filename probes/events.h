#pragma once
/// Events of one probe's stress response to a step force (DESIGN §4 "Events"; paper §"Wave
/// Propagation and Stress Distribution" and Fig. 3a): the direct front passes and gives the
/// first maximum A, a rapid oscillation and a slow relaxation lead to the level B reached just
/// before the reflected front arrives, which gives a second, smaller maximum A' and a second
/// relaxation to B'. `equilibrium` and `unstable` are detected by the engine, not here.
///
/// Input: the series σ(t_i) of one probe [N/m], uniformly sampled, strictly increasing t [s].
/// Notation: σ(t0) is the value before the force, given in the context or else the mean of the
/// samples with t ≤ t0 (or the first sample if there are none); r_i = σ_i − σ(t0);
/// s_i = sign · r_i, sign = +1 or −1 the sign of the response (given, e.g. that of the static
/// response, or else that of r at the front trigger), so that A and A' are maxima of s.
/// dt = t_1 − t_0 and every window is converted once to a whole number of samples:
///   n_peak = max(1, round(peak_window/dt)), n_settle = max(1, round(settle_window/dt)),
///   h = round(smooth_window/(2 dt)); m_j = sign · mean of r over samples [j−h, j+h] (clipped
///   to the series after t0) is the smoothed signal.
/// Threshold θ = max(noise_factor · noise · √(1 + 1/p), min_amplitude, relative_floor · |σ(t0)|),
/// where noise is the larger of the given noise level and the standard deviation of the
/// samples with t ≤ t0 (when there are at least two), and p the number of samples σ(t0) was
/// averaged from (1 for the first sample; the factor is 1 when σ(t0) is given): the noise of
/// r = σ − σ(t0) includes that of the estimated σ(t0).
///
/// The rules, in order (each event carries the sentence of its rule with the values used):
///  1. Front trigger: the first sample after t0 (and, when the wave speed c is known, not
///     before t0 + (1 − arrival_tolerance)·distance/c) with |r| > θ (s > θ if the sign is
///     given). This only *finds* the front; the arrival time reported is fixed by rule 3.
///  2. A: starting at the trigger, the first running maximum of s that no later sample
///     exceeds during the next n_peak samples (it is certain n_peak samples after the peak).
///  3. Front arrival (`front`, in ResponseEvents::front): the last upward crossing of
///     s = arrival_fraction · s_A before A, linearly interpolated between samples. Measuring
///     it against the confirmed peak, rather than against a running maximum (which equals
///     the current sample when it first rises), makes it independent of the amplitude, of the
///     threshold and of the noise before the front; the search back from A only reads the
///     rising edge.
///  4. B: from n_settle samples after A (past the rapid oscillation), follow the running
///     minimum of m; the reflected front is triggered at the first sample j, not before
///     t0 + (1 − arrival_tolerance)·(t_R − t0) when the reflection time t_R is known, with
///     m_j − min > max(rise_fraction · (s_A − min), θ). B is the sample of that minimum (the
///     level just before the reflected front) and its value is the smoothed level
///     σ(t0) + sign·m_B. t_R is `t_reflection_expected` if set, else t0 +
///     (distance + 2·wall_distance)/c (the path force → wall → probe for a probe on the line
///     from the force to the wall) when c and wall_distance are known. If the series ends
///     before a rise, B is the minimum up to the end.
///  5. A': rule 2 starting at the reflected-front trigger; `front'` (ResponseEvents::
///     reflected_front) is the last upward crossing before A' of s_B + arrival_fraction ·
///     (s_A' − s_B), searched back no further than B.
///  6. B': rule 4 after A', relative to A', with no arming time; the minimum of m up to the
///     next rise (a later reflection, which is not analysed further) or to the end.
/// A peak is only reported once its whole window has been seen; a level at the end of the
/// series is reported by finish() (online) or at the end of detect_events (offline).
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "probes/probe_spec.h"

namespace granwave::probes {

/// Thresholds of the event rules; every one has a unit and a default the scene may override.
/// The default windows suit the paper's scale (grains of R = 0.1 mm, waves of a few hundred m/s:
/// a grain is crossed in ≈ 1 µs); set them to a few periods of the rapid oscillation.
struct EventRules {
  double arrival_fraction = 0.1;   ///< [1] front arrival: fraction of the peak deviation (0, 1)
  double noise_factor = 5.0;       ///< [1] threshold θ in units of the noise standard deviation
  double min_amplitude = 0.0;      ///< [N/m] lower bound of θ (a deviation smaller is no front)
  double relative_floor = 1e-9;    ///< [1] lower bound of θ as a fraction of |σ(t0)| (round-off)
  double peak_window = 2e-6;       ///< [s] a maximum must stand this long (≈ a few oscillations)
  double settle_window = 4e-6;     ///< [s] skipped after a maximum before following the relaxation
  double smooth_window = 2e-6;     ///< [s] width of the moving mean m used for B, B' and the rise
  double rise_fraction = 0.2;      ///< [1] reflected front: rise of m above its minimum, in units
                                   ///<     of (peak − minimum) (0, 1]
  double arrival_tolerance = 0.3;  ///< [1] with a known speed, fronts are not looked for before
                                   ///<     (1 − tolerance) × the predicted travel time [0, 1]

  /// Throws InputError naming the field if a value is out of range.
  void validate() const;
};

/// The event rules of a scene (its `events` keys) as the run applies them: the threshold is a
/// fraction of f/l, so min_amplitude = threshold · force / cell [N/m].
EventRules event_rules(const EventSpec& spec, double force, double cell);

/// What is known about the probe and the run besides its series.
struct ResponseContext {
  double t0 = 0.0;  ///< [s] time the step force switches on
  double distance = std::numeric_limits<double>::quiet_NaN();       ///< [m] probe to force
  double wall_distance = std::numeric_limits<double>::quiet_NaN();  ///< [m] probe to wall
  double wave_speed = std::numeric_limits<double>::quiet_NaN();  ///< [m/s] expected c; NaN: unknown
  double t_reflection_expected = std::numeric_limits<double>::quiet_NaN();  ///< [s] overrides c
  double sigma_t0 = std::numeric_limits<double>::quiet_NaN();  ///< [N/m] σ(t0); NaN: from samples
  double noise = 0.0;  ///< [N/m] standard deviation of the noise on σ
  int sign = 0;  ///< +1 / −1: sign of the response (e.g. of the static one); 0: from the front

  /// Throws InputError naming the field if a value is out of range.
  void validate() const;
};

/// One event of a probe's response.
struct ResponseEvent {
  std::string kind;    ///< "A", "B", "A'", "B'" (and "front", "front'" for the arrivals)
  long sample = -1;    ///< index in the series (for a front: first sample at or above the level)
  double time = 0.0;   ///< [s] (interpolated for a front)
  double value = 0.0;  ///< [N/m] σ at the event (B, B': the smoothed level)
  std::string rule;    ///< the rule that fired, with the parameter values used
};

/// Everything the rules found in one series.
struct ResponseEvents {
  std::vector<ResponseEvent> events;             ///< A, B, A', B' in this order, those found
  std::optional<ResponseEvent> front;            ///< direct front arrival (reported with A)
  std::optional<ResponseEvent> reflected_front;  ///< reflected front arrival (reported with A')
};

namespace detail {
/// Quantities derived once from the first samples; shared by the online and offline code so
/// that both apply the same numbers.
struct EventSetup {
  double base = 0.0;                        ///< σ(t0) [N/m]
  double noise = 0.0;                       ///< noise used [N/m]
  double threshold = 0.0;                   ///< θ [N/m]
  double dt = 0.0;                          ///< [s]
  long n_peak = 1, n_settle = 1, half = 0;  ///< windows in samples
  long baseline_samples = 0;                ///< p, samples averaged into σ(t0) (0: σ(t0) given)
  double arm_front = -std::numeric_limits<double>::infinity();     ///< [s]
  double arm_reflect = -std::numeric_limits<double>::infinity();   ///< [s]
  double travel_time = std::numeric_limits<double>::quiet_NaN();   ///< distance/c [s]
  double t_reflection = std::numeric_limits<double>::quiet_NaN();  ///< t_R [s]
};
}  // namespace detail

/// Offline detection over a whole series (same rules and results as OnlineEventDetector fed
/// the samples one by one and then finished). Throws InputError on mismatched sizes,
/// non-increasing times or invalid rules/context.
ResponseEvents detect_events(const std::vector<double>& time, const std::vector<double>& sigma,
                             const ResponseContext& context, const EventRules& rules = {});

/// Online detection: fed one sample at a time, it reports each event as soon as it is certain
/// (A and A' n_peak samples after the peak, B when the reflected front has risen and its
/// smoothed value is known, h samples later; B' at the next rise or at finish()).
/// Memory is O(number of samples): the whole series is kept.
class OnlineEventDetector {
 public:
  explicit OnlineEventDetector(ResponseContext context, EventRules rules = {});

  /// Adds the sample (t [s], σ [N/m]); returns the events that became certain with it.
  /// Throws InputError if t does not increase, std::logic_error after finish().
  std::vector<ResponseEvent> push(double t, double sigma);
  /// Ends the series: returns the events that the end makes certain (a pending B or B').
  std::vector<ResponseEvent> finish();
  /// All that was found so far.
  const ResponseEvents& result() const { return result_; }

 private:
  enum class Stage { baseline, front, peak, level, done };
  void start();
  void advance(bool at_end);
  double smoothed(long j) const;
  void confirm_peak(long peak);
  void emit_level(long argmin, long rise);

  ResponseContext context_;
  EventRules rules_;
  std::vector<double> t_, x_;
  std::vector<double> cumulative_;  // prefix sums of r from the first analysed sample
  ResponseEvents result_;
  std::vector<ResponseEvent> fresh_;
  bool finished_ = false;

  detail::EventSetup setup_;  // once the first sample after t0 and dt are known
  Stage stage_ = Stage::baseline;
  int phase_ = 0;  // 0: direct front, 1: reflected front
  int sign_ = 0;
  long first_ = 0;       // first analysed sample (after t0, or 0 if no sample precedes t0)
  long cursor_ = 0;      // next sample the current stage examines
  long trigger_ = -1;    // sample that triggered the current front
  long candidate_ = -1;  // running maximum of s (stage peak)
  long peak_ = -1;       // A or A' of the current phase
  long argmin_ = -1;     // running minimum of m (stage level)
  double min_ = 0.0;
  long level_sample_ = -1;  // B, the lower search bound of front'
  double level_ = 0.0;      // s at B (smoothed)
};

}  // namespace granwave::probes
