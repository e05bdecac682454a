#include "analysis/paper_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include "sim/errors.h"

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

std::string rows_markdown(const std::vector<PaperRow>& rows) {
  std::string out = "| figure | quantity | paper | granwave ± error | agree? | note |\n| --- | --- | --- | --- | --- | --- |\n";
  for (const PaperRow& r : rows)
    out += "| " + r.figure + " | " + r.quantity + " | " + r.paper_text + " | " + (r.ours_text.empty() ? format_measured(r.ours) : r.ours_text) + " | " +
           to_string(r.agreement) + " | " + r.note + " |\n";
  return out;
}

}  // namespace granwave::analysis
