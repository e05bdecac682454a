#include "analysis/paper_report.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <utility>

#include "core/errors.h"

namespace granwave::analysis {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

const char* to_string(Agreement a) {
  switch (a) {
    case Agreement::yes: return "yes";
    case Agreement::no: return "**no**";
    case Agreement::unknown: break;
  }
  return "n/a";
}

Agreement agree(const Measured& paper, const Measured& ours, double k) {
  if (!std::isfinite(paper.value) || !std::isfinite(ours.value)) return Agreement::unknown;
  const double pe = std::isfinite(paper.error) ? paper.error : 0.0;
  const double oe = std::isfinite(ours.error) ? ours.error : 0.0;
  const double band = k * std::sqrt(pe * pe + oe * oe);
  return std::abs(paper.value - ours.value) <= band ? Agreement::yes : Agreement::no;
}

double quoted_precision(const std::string& text) {
  std::size_t used = 0;
  try {
    (void)std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size()) throw InputError("'" + text + "' is not a number");
  const std::size_t e = text.find_first_of("eE");
  const std::string mantissa = text.substr(0, e);
  const int exponent = e == std::string::npos ? 0 : std::stoi(text.substr(e + 1));
  const std::size_t dot = mantissa.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(mantissa.size() - dot - 1);
  return 0.5 * std::pow(10.0, exponent - decimals);
}

Measured mean_error(const std::vector<double>& values) {
  const std::size_t n = values.size();
  if (n == 0) return {kNaN, kNaN};
  double mean = 0.0;
  for (double v : values) mean += v / static_cast<double>(n);
  if (n == 1) return {mean, 0.0};
  double ss = 0.0;
  for (double v : values) ss += (v - mean) * (v - mean);
  return {mean, std::sqrt(ss / static_cast<double>(n - 1) / static_cast<double>(n))};
}

LineFit fit_power_law(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& sigma) {
  std::vector<double> lx, ly, lw;
  for (std::size_t i = 0; i < x.size() && i < y.size(); ++i) {
    if (!(x[i] > 0.0) || !(y[i] > 0.0) || !std::isfinite(x[i]) || !std::isfinite(y[i])) continue;
    lx.push_back(std::log(x[i]));
    ly.push_back(std::log(y[i]));
    if (!sigma.empty()) {
      const double s = std::max(sigma[i], 1e-300) / y[i];
      lw.push_back(1.0 / (s * s));
    }
  }
  if (lx.size() < 2) {
    LineFit f;
    f.intercept = f.slope = f.intercept_error = f.slope_error = kNaN;
    f.points = static_cast<long>(lx.size());
    return f;
  }
  return sigma.empty() ? fit_line(lx, ly) : fit_line(lx, ly, lw);
}

namespace {
/// χ² of a weighted fit from its residual variance (relative weights 1/σ²: s² = χ²/(n − 2)).
double chi2_of(const LineFit& f) {
  return f.points > 2 ? f.residual_variance * static_cast<double>(f.points - 2) : 0.0;
}
}  // namespace

OffsetPowerFit fit_offset_power_law(const std::vector<double>& x, const std::vector<double>& y,
                                    const std::vector<double>& sigma, double lo, double hi) {
  auto at = [&](double c) {
    std::vector<double> d(y.size());
    for (std::size_t i = 0; i < y.size(); ++i) d[i] = y[i] - c;
    return fit_power_law(x, d, sigma);
  };
  constexpr int steps = 400;
  auto scan = [&](double a, double b, OffsetPowerFit& best) {
    best.chi2 = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= steps; ++i) {
      const double c = a + (b - a) * i / steps;
      const LineFit f = at(c);
      const double chi2 = chi2_of(f);
      if (f.points == static_cast<long>(y.size()) && std::isfinite(f.slope) && chi2 < best.chi2)
        best.fit = f, best.offset = c, best.chi2 = chi2;
    }
  };
  OffsetPowerFit out;
  out.offset = kNaN;
  scan(lo, hi, out);
  if (!std::isfinite(out.offset)) return out;
  const double step = (hi - lo) / steps;
  scan(std::max(lo, out.offset - step), std::min(hi, out.offset + step), out);
  // Δχ² = 1 after scaling the errors so that χ²/dof = 1 at the minimum (if the scatter is larger).
  const long dof = out.fit.points - 3;
  const double per_unit = dof > 0 ? std::max(1.0, out.chi2 / static_cast<double>(dof)) : 1.0;
  const double limit = out.chi2 + per_unit;
  double down = out.offset, up = out.offset;
  const double fine = step / 20.0;
  auto inside = [&](double c) {
    const LineFit f = at(c);
    return f.points == static_cast<long>(y.size()) && chi2_of(f) <= limit;
  };
  while (down - fine >= lo && inside(down - fine)) down -= fine;
  while (up + fine <= hi && inside(up + fine)) up += fine;
  out.offset_error = 0.5 * (up - down);
  return out;
}

Measured with_systematic(const Measured& m, double s) {
  const double e = std::isfinite(m.error) ? m.error : 0.0;
  return {m.value, std::sqrt(e * e + s * s)};
}

Backbone backbone(std::size_t n, const std::vector<int>& i, const std::vector<int>& j, int min_contacts) {
  std::vector<std::uint8_t> out(n, 0);
  std::vector<int> deg(n, 0);
  for (bool changed = true; changed;) {
    changed = false;
    std::fill(deg.begin(), deg.end(), 0);
    for (std::size_t k = 0; k < i.size() && k < j.size(); ++k) {
      const auto a = static_cast<std::size_t>(i[k]), b = static_cast<std::size_t>(j[k]);
      if (a >= n || b >= n || out[a] || out[b]) continue;
      ++deg[a], ++deg[b];
    }
    for (std::size_t a = 0; a < n; ++a)
      if (!out[a] && deg[a] < min_contacts) out[a] = 1, changed = true;
  }
  long ends = 0, kept = 0;
  for (std::size_t a = 0; a < n; ++a)
    if (!out[a]) ends += deg[a], ++kept;
  return {kept ? static_cast<double>(ends) / static_cast<double>(kept) : kNaN,
          n ? static_cast<double>(n - static_cast<std::size_t>(kept)) / static_cast<double>(n) : kNaN};
}

double half_plane_width_slope(const std::vector<double>& depths, double load_width, double step) {
  double wd = 0.0, dd = 0.0;
  for (double d : depths) {
    if (!(d > 0.0)) continue;
    const double half = 4.0 * d + 8.0 * load_width;
    std::vector<double> x, s;
    for (double v = -half; v <= half + 1e-12; v += step) x.push_back(v);
    auto flamant = [d](double u) { return (2.0 / M_PI) / d / std::pow(1.0 + (u / d) * (u / d), 2.0); };
    for (double v : x) {
      if (!(load_width > 0.0)) {
        s.push_back(flamant(v));
        continue;
      }
      // ∫ Q(u) σ(v − u) du, Q the unit Gaussian of standard deviation s, by the midpoint rule on ±8 s.
      const int m = 400;
      const double h = 16.0 * load_width / m;
      double acc = 0.0;
      for (int k = 0; k < m; ++k) {
        const double u = -8.0 * load_width + (k + 0.5) * h;
        acc += std::exp(-0.5 * (u / load_width) * (u / load_width)) * flamant(v - u) * h;
      }
      s.push_back(acc / (std::sqrt(2.0 * M_PI) * load_width));
    }
    // FWHM by linear interpolation of the half-maximum crossings (elastic::fwhm's rule).
    const std::size_t top = static_cast<std::size_t>(std::max_element(s.begin(), s.end()) - s.begin());
    const double h = 0.5 * s[top];
    double left = kNaN, right = kNaN;
    for (std::size_t k = top; k > 0; --k)
      if (s[k - 1] < h) { left = x[k - 1] + (h - s[k - 1]) / (s[k] - s[k - 1]) * step; break; }
    for (std::size_t k = top; k + 1 < s.size(); ++k)
      if (s[k + 1] < h) { right = x[k] + (s[k] - h) / (s[k] - s[k + 1]) * step; break; }
    if (std::isfinite(left) && std::isfinite(right)) wd += (right - left) * d, dd += d * d;
  }
  return dd > 0.0 ? wd / dd : kNaN;
}

std::string gap_words(const Measured& a, const Measured& b) {
  const double ea = std::isfinite(a.error) ? a.error : 0.0, eb = std::isfinite(b.error) ? b.error : 0.0;
  const double sigma = std::sqrt(ea * ea + eb * eb), gap = std::abs(a.value - b.value);
  if (!std::isfinite(a.value) || !std::isfinite(b.value)) return "not comparable (a value is missing)";
  char buf[160];
  const int decimals = sigma > 0.0 ? std::max(0, 1 - static_cast<int>(std::floor(std::log10(2.0 * sigma)))) : 4;
  if (agree(a, b) == Agreement::yes)
    std::snprintf(buf, sizeof buf, "within the error (|Δ| = %.*f ≤ 2σ = %.*f)", decimals, gap, decimals, 2.0 * sigma);
  else if (sigma > 0.0)
    std::snprintf(buf, sizeof buf, "|Δ| = %.*f, %.1f σ", decimals, gap, gap / sigma);
  else
    std::snprintf(buf, sizeof buf, "|Δ| = %.4g, both exact", gap);
  return buf;
}

PaperRow make_row(std::string figure, std::string quantity, std::string paper_text, const Measured& paper,
                  const Measured& ours, std::string note) {
  PaperRow r{std::move(figure), std::move(quantity), std::move(paper_text), paper, ours, "", Agreement::unknown,
             std::move(note)};
  r.agreement = agree(paper, ours);
  return r;
}

PaperRow make_yes_no_row(std::string figure, std::string quantity, bool paper, std::optional<bool> ours,
                         std::string note) {
  PaperRow r{std::move(figure), std::move(quantity), paper ? "yes" : "no", {paper ? 1.0 : 0.0, 0.0},
             {ours ? (*ours ? 1.0 : 0.0) : kNaN, 0.0}, ours ? (*ours ? "yes" : "no") : "n/a", Agreement::unknown,
             std::move(note)};
  r.agreement = agree(r.paper, r.ours);
  return r;
}

PaperRow make_bound_row(std::string figure, std::string quantity, std::string paper_text, const Measured& ours,
                        const std::string& symbol, std::string note) {
  PaperRow r{std::move(figure), std::move(quantity), std::move(paper_text), {kNaN, 0.0}, ours, "", Agreement::unknown,
             std::move(note)};
  if (!std::isfinite(ours.value) || !std::isfinite(ours.error)) {
    r.ours_text = "n/a";
    return r;
  }
  const double bound = std::abs(ours.value) + 2.0 * ours.error;
  r.ours_text = "|" + symbol + "| < " + format_measured({bound, 0.0}) + " (2σ; " + format_measured(ours) + ")";
  r.agreement = std::abs(ours.value) <= 2.0 * ours.error ? Agreement::yes : Agreement::no;
  return r;
}

std::string format_measured(const Measured& m) {
  if (!std::isfinite(m.value)) return "n/a";
  char buf[96];
  if (!(m.error > 0.0) || !std::isfinite(m.error)) {
    std::snprintf(buf, sizeof buf, "%.4g", m.value);
    return buf;
  }
  // The error to two significant digits, the value to the same decimal place.
  const int place = static_cast<int>(std::floor(std::log10(m.error))) - 1;
  const int decimals = std::max(0, -place);
  if (std::abs(m.value) >= 1e5 || std::abs(m.value) < 1e-3)
    std::snprintf(buf, sizeof buf, "%.3g ± %.2g", m.value, m.error);
  else
    std::snprintf(buf, sizeof buf, "%.*f ± %.*f", decimals, m.value, decimals, m.error);
  return buf;
}

std::string row_sentence(const PaperRow& r) {
  return "**" + r.quantity + "**: " + (r.ours_text.empty() ? format_measured(r.ours) : r.ours_text) +
         " against the paper's " + r.paper_text + ", " + gap_words(r.ours, r.paper);
}

std::string rows_markdown(const std::vector<PaperRow>& rows) {
  std::string out = "| figure | quantity | paper | granwave ± error | agree? | note |\n| --- | --- | --- | --- | --- | --- |\n";
  for (const PaperRow& r : rows)
    out += "| " + r.figure + " | " + r.quantity + " | " + r.paper_text + " | " + (r.ours_text.empty() ? format_measured(r.ours) : r.ours_text) + " | " +
           to_string(r.agreement) + " | " + r.note + " |\n";
  return out;
}

}  // namespace granwave::analysis
