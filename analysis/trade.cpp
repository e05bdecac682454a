#include "analysis/trade.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/errors.h"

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
  m.width_slope = a.estimates.width_slope_below.value;  // as analyze and green state it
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
      m.yy.push_back(r.yy[k] / l);  // σ·l/f [1] → σ/f [1/m]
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

/// The mean of the finite values of v[first, first + count) (NaN if none).
double mean_of(const std::vector<double>& v, std::size_t first, std::size_t count) {
  double s = 0.0;
  int n = 0;
  for (std::size_t i = first; i < first + count && i < v.size(); ++i)
    if (std::isfinite(v[i])) s += v[i], ++n;
  return n > 0 ? s / n : nan;
}

/// The standard error of the mean of the same values, relative to |mean| (NaN with fewer than two).
double se_relative(const std::vector<double>& v, std::size_t first, std::size_t count) {
  const auto [mean, sd] = mean_sd(std::vector<double>(v.begin() + first, v.begin() + first + count));
  int n = 0;
  for (std::size_t i = first; i < first + count; ++i) n += std::isfinite(v[i]);
  return std::isfinite(mean) && mean != 0.0 ? sd / std::sqrt(static_cast<double>(n)) / std::abs(mean) : nan;
}

/// √(mean of the squares) of the finite values (NaN if none).
double rms_finite(const std::vector<double>& v) {
  double s = 0.0;
  int n = 0;
  for (double x : v)
    if (std::isfinite(x)) s += x * x, ++n;
  return n > 0 ? std::sqrt(s / n) : nan;
}

/// What one group of realisations gives: its relative error against all of them and its own
/// stated relative error, per quantity.
struct GroupErrors {
  TradeError measured, stated;
};

/// The group [first, first + k) of `runs` against all of them. `all_w` is the W/y estimate of all;
/// `cells` every run's σ_yy/f at the first run's cells (cells[run][cell]).
GroupErrors group_errors(const std::vector<TradeMeasure>& runs, std::size_t first, std::size_t k,
                         const WidthEstimator& width, double all_w, const std::vector<std::vector<double>>& cells) {
  const std::size_t n = runs.size();
  GroupErrors g;
  std::vector<double> w, c;
  for (const auto& r : runs) w.push_back(r.width_slope), c.push_back(r.speed);
  if (width) {
    const GroupEstimate e = width(first, k);
    g.measured.width_slope = relative(e.value, all_w);
    g.stated.width_slope = e.value != 0.0 ? e.error / std::abs(e.value) : nan;
  } else {
    g.measured.width_slope = relative(mean_of(w, first, k), all_w);
    g.stated.width_slope = se_relative(w, first, k);
  }
  g.measured.speed = relative(mean_of(c, first, k), mean_of(c, 0, n));
  g.stated.speed = se_relative(c, first, k);
  // Arrivals: per probe (the realisations share the probes' places in l), the largest over them.
  std::vector<double> ma, mb, sa, sb;
  for (std::size_t p = 0; p < runs.front().a_time.size(); ++p) {
    std::vector<double> a, b;
    for (const auto& r : runs) {
      a.push_back(p < r.a_time.size() ? r.a_time[p] : nan);
      b.push_back(p < r.b_time.size() ? r.b_time[p] : nan);
    }
    const double ga = mean_of(a, first, k), gb = mean_of(b, first, k);
    ma.push_back(relative(ga, mean_of(a, 0, n)));
    mb.push_back(relative(gb, mean_of(b, 0, n)));
    g.measured.a_time_s.push_back(ga - mean_of(a, 0, n));
    g.measured.b_time_s.push_back(gb - mean_of(b, 0, n));
    sa.push_back(se_relative(a, first, k));
    sb.push_back(se_relative(b, first, k));
  }
  g.measured.a_time = max_finite(ma);
  g.measured.b_time = max_finite(mb);
  g.stated.a_time = max_finite(sa);
  g.stated.b_time = max_finite(sb);
  // The profile: the group's mean field against all's, and its standard error, relative L2.
  // (A cell some realisations do not reach counts where two of the group have it.)
  double d2 = 0.0, a2 = 0.0, se2 = 0.0, g2 = 0.0;
  for (std::size_t cell = 0; cell < cells.front().size(); ++cell) {
    std::vector<double> v;
    for (std::size_t r = 0; r < n; ++r) v.push_back(cells[r][cell]);
    const double all = mean_of(v, 0, n), mine = mean_of(v, first, k);
    if (!std::isfinite(all) || !std::isfinite(mine)) continue;
    d2 += (mine - all) * (mine - all);
    a2 += all * all;
    const auto [m, sd] = mean_sd(std::vector<double>(v.begin() + first, v.begin() + first + k));
    if (!std::isfinite(sd)) continue;
    int have = 0;
    for (std::size_t r = first; r < first + k; ++r) have += std::isfinite(v[r]);
    se2 += sd * sd / have;
    g2 += m * m;
  }
  g.measured.profile = a2 > 0.0 ? std::sqrt(d2 / a2) : nan;
  g.stated.profile = k > 1 && g2 > 0.0 ? std::sqrt(se2 / g2) : nan;
  return g;
}

}  // namespace

std::vector<int> realisation_counts(int largest) {
  std::vector<int> out;
  for (int k = 1; k < largest; k *= 2) out.push_back(k);
  out.push_back(largest);
  return out;
}

TradeError realisation_error(const std::vector<TradeMeasure>& runs, int k, const WidthEstimator& width,
                             TradeError* stated) {
  if (runs.empty() || k < 1 || static_cast<std::size_t>(k) > runs.size())
    throw InputError("realisation_error: needs 1 <= k <= the number of realisations");
  const std::size_t n = runs.size(), groups = std::max<std::size_t>(1, n / k);
  std::vector<double> w;
  for (const auto& r : runs) w.push_back(r.width_slope);
  const double all_w = width ? width(0, n).value : mean_of(w, 0, n);
  const TradeMeasure& first = runs.front();
  std::vector<std::vector<double>> cells(n);
  for (std::size_t r = 0; r < n; ++r)
    for (std::size_t c = 0; c < first.yy.size(); ++c) cells[r].push_back(interpolate_below(runs[r], first.x[c], first.y[c]));
  std::vector<GroupErrors> gs;
  for (std::size_t g = 0; g < groups; ++g) gs.push_back(group_errors(runs, g * k, k, width, all_w, cells));
  auto rms = [&](auto field) {
    std::vector<double> v;
    for (const auto& g : gs) v.push_back(field(g));
    return rms_finite(v);
  };
  TradeError e;
  e.width_slope = rms([](const GroupErrors& g) { return g.measured.width_slope; });
  e.profile = rms([](const GroupErrors& g) { return g.measured.profile; });
  e.a_time = rms([](const GroupErrors& g) { return g.measured.a_time; });
  e.b_time = rms([](const GroupErrors& g) { return g.measured.b_time; });
  e.speed = rms([](const GroupErrors& g) { return g.measured.speed; });
  for (std::size_t p = 0; p < first.a_time.size(); ++p) {
    e.a_time_s.push_back(rms([&](const GroupErrors& g) { return g.measured.a_time_s[p]; }));
    e.b_time_s.push_back(rms([&](const GroupErrors& g) { return g.measured.b_time_s[p]; }));
  }
  if (stated) {
    TradeError& s = *stated;
    s = TradeError{};
    s.width_slope = rms([](const GroupErrors& g) { return g.stated.width_slope; });
    s.profile = rms([](const GroupErrors& g) { return g.stated.profile; });
    s.a_time = rms([](const GroupErrors& g) { return g.stated.a_time; });
    s.b_time = rms([](const GroupErrors& g) { return g.stated.b_time; });
    s.speed = rms([](const GroupErrors& g) { return g.stated.speed; });
  }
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
    // The realisation sweep, fewest first; its last row is the reference (all K, error 0), so only
    // the rows before it are measured errors.
    std::vector<const TradePoint*> rows;
    for (const auto& p : table)
      if (p.knob == "realizations") rows.push_back(&p);
    if (rows.size() < 2) throw InputError("the trade table has no realisation sweep: cannot size the ensemble");
    const TradePoint* ref = rows.back();
    rows.pop_back();
    const TradePoint* pick = nullptr;
    const TradePoint* largest = nullptr;  // the largest k with a measured error
    for (const TradePoint* p : rows) {
      const double e = p->error.of(quantity);
      if (!std::isfinite(e)) continue;
      largest = p;
      if (e < target) {
        pick = p;
        break;
      }
    }
    if (!largest) throw InputError("the trade table's realisation sweep measures no error in " + quantity + ": cannot size the ensemble");
    if (pick) {
      // Two at least, so that the ensemble states its own error.
      c.realizations = std::max(2, std::stoi(pick->value));
      c.realization_error = pick->error.of(quantity);
      std::snprintf(line, sizeof line,
                    "realizations = %d: the fewest whose measured error in %s, %.3g (their estimate against that of "
                    "all %s realisations of the trade), is below %.3g",
                    c.realizations, quantity.c_str(), c.realization_error, ref->value.c_str(), target);
    } else {
      const int k = std::stoi(largest->value);
      const double e = largest->error.of(quantity);
      c.realizations = std::max(k + 1, static_cast<int>(std::ceil(k * std::pow(e / target, 2.0))));
      c.realization_error = e * std::sqrt(static_cast<double>(k) / c.realizations);
      std::snprintf(line, sizeof line,
                    "realizations = %d: no count of the trade's sweep is below %.3g in %s (%d realisations: measured "
                    "%.3g against all %s), so %d scaled as noise, which assumes the bias is gone by then",
                    c.realizations, target, quantity.c_str(), k, e, ref->value.c_str(), k);
    }
    c.why.push_back(line);
  }
  return c;
}

}  // namespace granwave::analysis
