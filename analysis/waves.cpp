#include "analysis/waves.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "analysis/number_text.h"
#include "core/errors.h"

namespace granwave::analysis {

using detail::num;

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

WaveSpeed nan_speed() {
  WaveSpeed w;
  w.speed = w.speed_error = w.delay = w.delay_error = kNan;
  w.fit.intercept = w.fit.slope = w.fit.intercept_error = w.fit.slope_error = kNan;
  w.fit.points = 0;
  return w;
}

std::vector<double> derivative(const std::vector<double>& x, double dt) {
  const std::size_t n = x.size();
  std::vector<double> d(n, 0.0);
  if (n < 2) return d;
  d[0] = (x[1] - x[0]) / dt;
  d[n - 1] = (x[n - 1] - x[n - 2]) / dt;
  for (std::size_t i = 1; i + 1 < n; ++i) d[i] = (x[i + 1] - x[i - 1]) / (2 * dt);
  return d;
}

/// Linear interpolation of (t, x) at the times u (t increasing; clamped at the ends).
std::vector<double> interpolate(const std::vector<double>& t, const std::vector<double>& x, const std::vector<double>& u) {
  std::vector<double> out(u.size());
  std::size_t j = 0;
  for (std::size_t i = 0; i < u.size(); ++i) {
    while (j + 2 < t.size() && t[j + 1] < u[i]) ++j;
    const double a = std::clamp((u[i] - t[j]) / (t[j + 1] - t[j]), 0.0, 1.0);
    out[i] = x[j] + a * (x[j + 1] - x[j]);
  }
  return out;
}

/// c from arrival times; NaN speed (with a note) if fewer than two distinct distances.
WaveSpeed speed_from(const std::vector<double>& distance, const std::vector<double>& time, const std::string& what,
                     std::vector<std::string>& notes) {
  std::vector<double> d, t;
  for (std::size_t i = 0; i < distance.size(); ++i)
    if (std::isfinite(distance[i]) && std::isfinite(time[i])) d.push_back(distance[i]), t.push_back(time[i]);
  try {
    if (d.size() < 2) throw InputError("fewer than two probes with an arrival");
    return wave_speed_from_arrivals(d, t);
  } catch (const InputError& e) {
    notes.push_back("wave speed (" + what + "): not computed: " + e.what());
    return nan_speed();
  }
}

/// The probe times on a uniform step [s]: the run's own, or, when they are not uniform, a grid on
/// the median interval (robust to a stray short one) onto which the series are interpolated
/// (`w.resampled`, with a note). `dt` receives the step [s].
std::vector<double> uniform_times(const std::vector<double>& time, double& dt, WaveAnalysis& w) {
  std::vector<double> t = time;
  const std::size_t T = t.size();
  dt = (t.back() - t.front()) / double(T - 1);
  double worst = 0;
  for (std::size_t i = 0; i < T; ++i) worst = std::max(worst, std::abs(t[i] - (t.front() + double(i) * dt)));
  if (worst > 1e-3 * dt) {
    std::vector<double> steps;
    for (std::size_t i = 1; i < T; ++i) steps.push_back(t[i] - t[i - 1]);
    std::nth_element(steps.begin(), steps.begin() + long(steps.size() / 2), steps.end());
    const double step = steps[steps.size() / 2];
    const std::size_t n = static_cast<std::size_t>(std::floor((t.back() - t.front()) / step)) + 1;
    std::vector<double> uniform(n);
    for (std::size_t i = 0; i < n; ++i) uniform[i] = t.front() + double(i) * step;
    dt = step;
    w.resampled = true;
    w.notes.push_back("probe times are not uniform (worst deviation " + num(worst) + " s): series interpolated linearly "
                      "onto a uniform step of " + num(step) + " s");
    t = std::move(uniform);
  }
  return t;
}

/// Probe p's waves on the times `t` (step dt [s], `first` the first sample after the force):
/// its spectrum and dominant frequencies, its envelope arrival and its offline events.
/// `rate_series` receives dσ_yy/dt after the force [N/(m·s)], for the cross-correlation.
ProbeWaves probe_waves(const RunData& run, std::size_t p, const std::vector<double>& t, std::size_t first, double dt,
                       bool resampled, const AnalysisOptions& o, std::vector<double>& rate_series) {
  const RunInfo& in = run.info;
  ProbeWaves pw;
  pw.x = run.probe_x[p];
  pw.y = run.probe_y[p];
  pw.distance = std::hypot(pw.x, pw.y) * in.cell;
  pw.wall_distance = (pw.y < 0 ? pw.y - in.wall_bottom
                      : pw.y > 0 ? in.wall_top - pw.y
                                 : std::min(-in.wall_bottom, in.wall_top)) * in.cell;
  const std::vector<double> s = resampled ? interpolate(run.time, run.sigma_yy[p], t) : run.sigma_yy[p];
  double base = 0;
  if (first > 0) {
    for (std::size_t i = 0; i < first; ++i) base += s[i];
    base /= double(first);
  } else {
    base = s[0];
  }
  std::vector<double> r(s.begin() + long(first), s.end());
  for (double& v : r) v -= base;

  // The final value, from the run's static field at the probe cell: a hybrid (or linear) run
  // stops recording at B' and takes its final state from the solve, so its series has not
  // reached it (the last tenth's mean was 21 and 26 % off it at the two probes of
  // tests/cli/test_run_stage's hybrid scene); a dynamic run's static field is its last state.
  // A series without a static field: the last tenth's mean.
  const int cx = static_cast<int>(std::lround(pw.x)), cy = static_cast<int>(std::lround(pw.y));
  SpectrumOptions so;
  so.window = o.window;
  so.baseline = SpectralBaseline::final_value;
  if (run.field.contains(cx, cy) && run.field.index(cx, cy) < run.field.yy.size()) {
    pw.final_from_static = true;
    so.static_value = run.field.yy[run.field.index(cx, cy)] * in.force() / in.cell - base;
  }
  pw.spectrum = amplitude_spectrum(r, dt, so);
  pw.final_value = pw.spectrum.baseline;
  // Peaks ranked in the spectrum of dσ/dt, |X(f)|·2πf: a step's 1/f background and the ripple
  // the echo adds at low frequency would otherwise outrank the oscillations.
  Spectrum rate = pw.spectrum;
  for (std::size_t k = 0; k < rate.amplitude.size(); ++k) rate.amplitude[k] *= rate.frequency[k];
  pw.dominant = dominant_frequencies(rate, o.dominant_count);
  for (SpectralPeak& pk : pw.dominant) pk.amplitude = pk.frequency > 0 ? pk.amplitude / pk.frequency : kNan;

  rate_series = derivative(r, dt);
  pw.arrival_envelope = envelope_arrival_time(rate_series, dt, t[first], o.envelope_fraction);

  // Offline events with what the run knew (as the recorder sets it up): the force at t0 = 0, a
  // response of exactly 0 before it, the probe's distances, and the sign of the response from
  // the force's direction: compression below a downward force, dilatation above it.
  probes::ResponseContext ctx;
  ctx.t0 = 0.0;
  ctx.sigma_t0 = 0.0;
  ctx.distance = pw.distance;
  if (pw.wall_distance > 0) ctx.wall_distance = pw.wall_distance;
  const bool down = in.force_y < 0;
  ctx.sign = (pw.y < 0) == down ? 1 : -1;
  pw.offline = probes::detect_events(t, s, ctx, o.rules);
  pw.arrival_front = pw.offline.front ? pw.offline.front->time : kNan;
  return pw;
}

/// Cross-correlation with the probe nearest the force, over the direct passage only (from the
/// force to two peak windows after the latest A), so the reverberations that follow do not
/// decide the lag; the whole series if no probe has an A. `deriv`: each probe's dσ_yy/dt after
/// the force, cut to the window here.
void correlate_arrivals(WaveAnalysis& w, std::vector<std::vector<double>>& deriv, const std::vector<double>& distance,
                        const std::vector<double>& t, std::size_t first, double dt, const AnalysisOptions& o) {
  const std::size_t P = w.probes.size();
  w.reference_probe = static_cast<int>(std::min_element(distance.begin(), distance.end()) - distance.begin());
  const ProbeWaves& ref = w.probes[static_cast<std::size_t>(w.reference_probe)];
  double last_a = -std::numeric_limits<double>::infinity();
  for (const ProbeWaves& pw : w.probes)
    for (const probes::ResponseEvent& ev : pw.offline.events)
      if (ev.kind == "A") last_a = std::max(last_a, ev.time);
  std::size_t window = deriv.front().size();
  if (std::isfinite(last_a)) {
    w.correlation_window = last_a + 2 * o.rules.peak_window - t[first];
    window = std::min(window, static_cast<std::size_t>(std::ceil(w.correlation_window / dt)) + 1);
  } else {
    w.correlation_window = t.back() - t[first];
  }
  for (auto& d : deriv) d.resize(std::min(d.size(), window));
  for (std::size_t p = 0; p < P; ++p) {
    ProbeWaves& pw = w.probes[p];
    if (static_cast<int>(p) == w.reference_probe) {
      pw.arrival_correlation = pw.arrival_envelope;
      pw.correlation_coefficient = 1.0;
      continue;
    }
    try {
      const CorrelationLag lag =
          correlation_lag(deriv[static_cast<std::size_t>(w.reference_probe)], deriv[p], dt, w.correlation_window);
      pw.arrival_correlation = ref.arrival_envelope + lag.lag;
      pw.correlation_coefficient = lag.coefficient;
    } catch (const InputError& e) {
      pw.arrival_correlation = pw.correlation_coefficient = kNan;
      w.notes.push_back("probe " + std::to_string(p) + ": no cross-correlation: " + e.what());
    }
  }
}

/// c from each of the three arrival sets.
void wave_speeds(WaveAnalysis& w, const std::vector<double>& distance) {
  std::vector<double> te, tc, tf;
  for (const ProbeWaves& pw : w.probes) {
    te.push_back(pw.arrival_envelope);
    tc.push_back(pw.arrival_correlation);
    tf.push_back(pw.arrival_front);
  }
  w.envelope = speed_from(distance, te, "envelope", w.notes);
  w.correlation = speed_from(distance, tc, "cross-correlation", w.notes);
  w.front = speed_from(distance, tf, "event front", w.notes);
}

/// Probe p's offline event of `kind` against the stored one (match: both within `tol` [s], or neither found).
EventCheck check_event(ProbeWaves& pw, std::size_t p, const std::string& kind, const RunData& run, double tol) {
  EventCheck c;
  c.kind = kind;
  c.offline_time = c.stored_time = c.offline_value = c.stored_value = c.delta = kNan;
  for (const probes::ResponseEvent& ev : pw.offline.events)
    if (ev.kind == kind) {
      c.offline_found = true;
      c.offline_time = ev.time;
      c.offline_value = ev.value;
      break;
    }
  for (const StoredEvent& ev : run.events)
    if (ev.probe == static_cast<int>(p) && ev.kind == kind) {
      c.stored_found = true;
      c.stored_time = ev.time;
      c.stored_value = ev.value;
      pw.has_stored = true;
      break;
    }
  if (c.offline_found && c.stored_found) c.delta = c.offline_time - c.stored_time;
  c.match = c.offline_found == c.stored_found && (!c.offline_found || std::abs(c.delta) <= tol);
  return c;
}

/// Offline events against the stored ones, within `event_tolerance` samples of dt [s].
void compare_events(WaveAnalysis& w, const RunData& run, double dt, const AnalysisOptions& o) {
  for (const StoredEvent& e : run.events)
    if (e.probe >= 0 && std::find(kEventKinds.begin(), kEventKinds.end(), e.kind) != kEventKinds.end())
      w.has_stored_events = true;
  const double tol = o.event_tolerance * dt;
  bool all = w.has_stored_events;
  for (std::size_t p = 0; p < w.probes.size(); ++p) {
    ProbeWaves& pw = w.probes[p];
    bool ok = true;
    for (const std::string& kind : kEventKinds) {
      EventCheck c = check_event(pw, p, kind, run, tol);
      ok = ok && c.match;
      pw.checks.push_back(c);
    }
    pw.events_match = w.has_stored_events && ok;
    all = all && ok;
  }
  w.events_match = all;
  if (!w.has_stored_events) w.notes.push_back("the run stored no A/B/A'/B' events: nothing to compare with");
}

}  // namespace

WaveAnalysis analyze_waves(const RunData& run, const AnalysisOptions& o) {
  WaveAnalysis w;
  w.envelope = w.correlation = w.front = nan_speed();
  const std::size_t P = run.probe_x.size();
  if (P == 0 || run.time.size() < 8) {
    w.notes.push_back(P == 0 ? "the run has no probes" : "the probe series has fewer than 8 samples");
    return w;
  }
  double dt = 0;
  const std::vector<double> t = uniform_times(run.time, dt, w);
  w.dt = dt;
  const std::size_t first = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), -1e-9 * dt) - t.begin());
  if (first >= t.size() || t.size() - first < 8) {
    w.notes.push_back("fewer than 8 samples after the force was switched on");
    return w;
  }
  w.duration = t.back() - std::max(0.0, t[first]);

  std::vector<std::vector<double>> deriv(P);
  std::vector<double> distance(P);
  for (std::size_t p = 0; p < P; ++p) {
    w.probes.push_back(probe_waves(run, p, t, first, dt, w.resampled, o, deriv[p]));
    distance[p] = w.probes.back().distance;
  }
  correlate_arrivals(w, deriv, distance, t, first, dt, o);
  wave_speeds(w, distance);
  compare_events(w, run, dt, o);
  return w;
}

}  // namespace granwave::analysis
