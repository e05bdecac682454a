#include "analysis/trade.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/errors.h"

namespace granwave::analysis {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

double relative(double v, double ref) {
  if (!std::isfinite(v) || !std::isfinite(ref) || ref == 0.0) return nan;
  return std::abs(v - ref) / std::abs(ref);
}

/// The largest of the finite values, NaN if none.
double max_finite(const std::vector<double>& v) {
  double m = nan;
  for (double x : v)
    if (std::isfinite(x)) m = std::isfinite(m) ? std::max(m, x) : x;
  return m;
}

/// Index i with a[i] <= v <= a[i+1] in ascending `a`, −1 if outside.
int bracket(const std::vector<double>& a, double v) {
  if (a.size() < 2 || v < a.front() || v > a.back()) return -1;
  const auto it = std::upper_bound(a.begin(), a.end(), v);
  return std::min(static_cast<int>(it - a.begin()) - 1, static_cast<int>(a.size()) - 2);
}

}  // namespace

TradeMeasure trade_measure(const Analysis& a) {
  TradeMeasure m;
  const double l = a.info.cell;  // [m]
  m.width_slope = a.statics.slope_below.slope_origin;
  m.speed = a.waves ? a.waves->front.speed : nan;
  if (a.waves)
    for (const ProbeWaves& p : a.waves->probes) {
      double ta = nan, tb = nan;
      for (const EventCheck& c : p.checks) {
        if (c.kind == "A" && c.stored_found) ta = c.stored_time;
        if (c.kind == "B" && c.stored_found) tb = c.stored_time;
      }
      m.a_time.push_back(ta);
      m.b_time.push_back(tb);
      m.probe_x.push_back(p.x * l);
      m.probe_y.push_back(p.y * l);
    }
  for (double x : a.statics.x) m.col_x.push_back(x * l);
  for (const RowProfile& r : a.statics.rows) {
    if (r.y >= 0.0) continue;
    m.row_y.push_back(r.y * l);
    for (std::size_t k = 0; k < r.yy.size() && k < m.col_x.size(); ++k) {
      m.x.push_back(m.col_x[k]);
      m.y.push_back(r.y * l);
      m.yy.push_back(r.yy[k] / l);  // σ·l/f [1/l] → σ/f [1/m]
    }
  }
  return m;
}

double interpolate_below(const TradeMeasure& m, double x, double y) {
  const int iy = bracket(m.row_y, y), ix = bracket(m.col_x, x);
  if (iy < 0 || ix < 0) return nan;
  const std::size_t nc = m.col_x.size();
  auto at = [&](int r, int c) { return m.yy[static_cast<std::size_t>(r) * nc + static_cast<std::size_t>(c)]; };
  const double sy = (y - m.row_y[iy]) / (m.row_y[iy + 1] - m.row_y[iy]);
  const double sx = (x - m.col_x[ix]) / (m.col_x[ix + 1] - m.col_x[ix]);
  return (1 - sy) * ((1 - sx) * at(iy, ix) + sx * at(iy, ix + 1)) + sy * ((1 - sx) * at(iy + 1, ix) + sx * at(iy + 1, ix + 1));
}

double TradeError::of(const std::string& quantity) const {
  if (quantity == "W") return width_slope;
  if (quantity == "profile") return profile;
  if (quantity == "arrival") return std::isfinite(a_time) && std::isfinite(b_time) ? std::max(a_time, b_time) : nan;
  if (quantity == "speed") return speed;
  throw InputError("--quantity '" + quantity + "': one of W, profile, arrival, speed");
}

TradeError trade_error(const TradeMeasure& test, const TradeMeasure& reference) {
  TradeError e;
  e.width_slope = relative(test.width_slope, reference.width_slope);
  e.speed = relative(test.speed, reference.speed);
  double d2 = 0.0, r2 = 0.0;
  for (std::size_t k = 0; k < test.yy.size(); ++k) {
    const double r = interpolate_below(reference, test.x[k], test.y[k]);
    if (!std::isfinite(r)) continue;
    d2 += (test.yy[k] - r) * (test.yy[k] - r);
    r2 += r * r;
  }
  e.profile = r2 > 0.0 ? std::sqrt(d2 / r2) : nan;
  const bool same_probes = test.probe_x == reference.probe_x && test.probe_y == reference.probe_y;
  std::vector<double> ra, rb;
  for (std::size_t p = 0; same_probes && p < test.a_time.size(); ++p) {
    e.a_time_s.push_back(test.a_time[p] - reference.a_time[p]);
    e.b_time_s.push_back(test.b_time[p] - reference.b_time[p]);
    ra.push_back(relative(test.a_time[p], reference.a_time[p]));
    rb.push_back(relative(test.b_time[p], reference.b_time[p]));
  }
  e.a_time = max_finite(ra);
  e.b_time = max_finite(rb);
  return e;
}

namespace {

/// Mean and standard deviation of the finite values (NaN with fewer than two).
std::pair<double, double> mean_sd(const std::vector<double>& v) {
  double s = 0.0;
  int n = 0;
  for (double x : v)
    if (std::isfinite(x)) s += x, ++n;
  if (n < 2) return {nan, nan};
  const double mean = s / n;
  double q = 0.0;
  for (double x : v)
    if (std::isfinite(x)) q += (x - mean) * (x - mean);
  return {mean, std::sqrt(q / (n - 1))};
}

/// σ/√n over |mean| of one quantity across the realisations.
double se_relative(const std::vector<double>& v, int n) {
  const auto [mean, sd] = mean_sd(v);
  return std::isfinite(mean) && mean != 0.0 ? sd / std::sqrt(static_cast<double>(n)) / std::abs(mean) : nan;
}

}  // namespace

TradeError realisation_error(const std::vector<TradeMeasure>& runs, int n) {
  if (runs.size() < 2 || n < 1) throw InputError("realisation_error: needs two realisations or more and n >= 1");
  TradeError e;
  std::vector<double> w, c;
  for (const auto& r : runs) w.push_back(r.width_slope), c.push_back(r.speed);
  e.width_slope = se_relative(w, n);
  e.speed = se_relative(c, n);
  // Arrivals: per probe (realisations share the probes' places in l).
  std::vector<double> ra, rb;
  for (std::size_t p = 0; p < runs.front().a_time.size(); ++p) {
    std::vector<double> a, b;
    for (const auto& r : runs) {
      a.push_back(p < r.a_time.size() ? r.a_time[p] : nan);
      b.push_back(p < r.b_time.size() ? r.b_time[p] : nan);
    }
    const auto [ma, sa] = mean_sd(a);
    const auto [mb, sb] = mean_sd(b);
    e.a_time_s.push_back(sa / std::sqrt(static_cast<double>(n)));
    e.b_time_s.push_back(sb / std::sqrt(static_cast<double>(n)));
    ra.push_back(se_relative(a, n));
    rb.push_back(se_relative(b, n));
  }
  e.a_time = max_finite(ra);
  e.b_time = max_finite(rb);
  // The profile: every realisation's field at the first one's cells.
  const TradeMeasure& first = runs.front();
  double se2 = 0.0, m2 = 0.0;
  for (std::size_t k = 0; k < first.yy.size(); ++k) {
    std::vector<double> v;
    for (const auto& r : runs) v.push_back(interpolate_below(r, first.x[k], first.y[k]));
    const auto [mean, sd] = mean_sd(v);
    if (!std::isfinite(mean) || !std::isfinite(sd)) continue;
    se2 += sd * sd / n;
    m2 += mean * mean;
  }
  e.profile = m2 > 0.0 ? std::sqrt(se2 / m2) : nan;
  return e;
}

TradeChoice choose_settings(const std::vector<TradePoint>& table, double target, const std::string& quantity,
                            bool ensemble) {
  if (!(target > 0.0)) throw InputError("--target-error must be a positive relative error");
  TradeChoice c;
  const std::vector<std::string> knobs = {"dt_safety", "tolerances", "method", "every"};
  int present = 0;
  for (const auto& k : knobs)
    present += std::any_of(table.begin(), table.end(), [&](const TradePoint& p) { return p.knob == k; });
  if (present == 0) throw InputError("the trade table has none of the run knobs (dt_safety, tolerances, method, every)");
  const double share = target / present;
  char line[400];
  for (const auto& k : knobs) {
    std::vector<const TradePoint*> pts;
    for (const auto& p : table)
      if (p.knob == k) pts.push_back(&p);
    if (pts.empty()) continue;
    // The table lists a knob from cheapest to most accurate; the last is the reference (error 0).
    const TradePoint* best = pts.back();
    double err = 0.0;
    for (const TradePoint* p : pts) {
      const double e = p->failed ? std::numeric_limits<double>::infinity() : p->error.of(quantity);
      // No such quantity for this setting (a static run has no arrival): it cannot be vouched for.
      if (!(e < share)) continue;
      if (p->cpu_s < best->cpu_s) best = p, err = e;
    }
    if (best == pts.back()) err = 0.0;
    c.sets.insert(c.sets.end(), best->sets.begin(), best->sets.end());
    c.predicted_error += err;
    std::snprintf(line, sizeof line, "%s = %s: error in %s %.3g < share %.3g of the target, %.3g s CPU against %.3g s at %s",
                  k.c_str(), best->value.c_str(), quantity.c_str(), err, share, best->cpu_s, pts.back()->cpu_s,
                  pts.back()->value.c_str());
    c.why.push_back(line);
  }
  if (ensemble) {
    // σ relative of one realisation, from the sweep's largest count: error(n) · √n.
    const TradePoint* last = nullptr;
    for (const auto& p : table)
      if (p.knob == "realizations" && std::isfinite(p.error.of(quantity))) last = &p;
    if (!last) throw InputError("the trade table has no realisation sweep for " + quantity + ": cannot size the ensemble");
    const double sigma = last->error.of(quantity) * std::sqrt(std::stod(last->value));
    c.realizations = std::max(2, static_cast<int>(std::floor(std::pow(sigma / target, 2.0))) + 1);  // SE strictly below
    c.realization_error = sigma / std::sqrt(static_cast<double>(c.realizations));
    std::snprintf(line, sizeof line,
                  "realizations = %d: one realisation scatters by %.3g (relative, in %s, from %s realisations of the "
                  "trade), so %d give a standard error %.3g < %.3g",
                  c.realizations, sigma, quantity.c_str(), last->value.c_str(), c.realizations, c.realization_error,
                  target);
    c.why.push_back(line);
  }
  return c;
}

}  // namespace granwave::analysis
