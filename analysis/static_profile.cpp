#include "analysis/static_profile.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/errors.h"

namespace granwave::analysis {

void check_samples(const std::vector<double>& x, const std::vector<double>& v, const char* what) {
  if (x.size() != v.size() || x.size() < 2) {
    throw InputError(std::string(what) + ": x and values must have the same size >= 2");
  }
  for (std::size_t i = 0; i + 1 < x.size(); ++i) {
    if (!(x[i + 1] > x[i])) throw InputError(std::string(what) + ": x must be strictly increasing");
  }
}

// --- profile shape -----------------------------------------------------------------------------

Fwhm fwhm(const std::vector<double>& x, const std::vector<double>& v) {
  check_samples(x, v, "fwhm");
  Fwhm out;
  const auto imax = static_cast<std::size_t>(std::max_element(v.begin(), v.end()) - v.begin());
  out.peak_x = x[imax];
  out.peak_value = v[imax];
  if (!(v[imax] > 0) || !std::isfinite(v[imax])) return out;
  const double half = 0.5 * v[imax];
  auto cross = [&](std::size_t outer, std::size_t inner) {
    return x[outer] + (half - v[outer]) * (x[inner] - x[outer]) / (v[inner] - v[outer]);
  };
  for (std::size_t i = imax; i-- > 0;) {
    if (v[i] < half) {
      out.left = cross(i, i + 1);
      break;
    }
  }
  for (std::size_t i = imax + 1; i < v.size(); ++i) {
    if (v[i] < half) {
      out.right = cross(i, i - 1);
      break;
    }
  }
  out.bounded = std::isfinite(out.left) && std::isfinite(out.right);
  if (out.bounded) out.width = out.right - out.left;
  return out;
}

std::vector<Peak> find_peaks(const std::vector<double>& x, const std::vector<double>& v,
                             double prominence_fraction) {
  check_samples(x, v, "find_peaks");
  std::vector<Peak> peaks;
  const double vmax = *std::max_element(v.begin(), v.end());
  if (!(vmax > 0)) return peaks;
  const double threshold = prominence_fraction * vmax;
  const std::size_t n = v.size();
  for (std::size_t i = 1; i + 1 < n; ++i) {
    if (!(v[i] > v[i - 1])) continue;
    std::size_t j = i;  // end of a flat top
    while (j + 1 < n && v[j + 1] == v[i]) ++j;
    if (j + 1 >= n || !(v[j + 1] < v[i])) {
      i = j;
      continue;
    }
    double left_base = v[i];
    for (std::size_t k = i; k-- > 0;) {
      if (v[k] > v[i]) break;
      left_base = std::min(left_base, v[k]);
    }
    double right_base = v[i];
    for (std::size_t k = j + 1; k < n; ++k) {
      if (v[k] > v[i]) break;
      right_base = std::min(right_base, v[k]);
    }
    const double prominence = v[i] - std::max(left_base, right_base);
    if (prominence >= threshold) {
      const std::size_t mid = i + (j - i) / 2;
      peaks.push_back({mid, x[mid], v[mid], prominence});
    }
    i = j;
  }
  return peaks;
}

int count_peaks(const std::vector<double>& x, const std::vector<double>& v,
                double prominence_fraction) {
  return static_cast<int>(find_peaks(x, v, prominence_fraction).size());
}

// --- width and symmetry ------------------------------------------------------------------------

WidthSlope width_slope(const std::vector<double>& depths, const std::vector<double>& widths) {
  if (depths.size() != widths.size()) throw InputError("width_slope: size mismatch");
  std::vector<double> y, w;
  for (std::size_t i = 0; i < depths.size(); ++i) {
    if (std::isfinite(depths[i]) && std::isfinite(widths[i])) {
      y.push_back(depths[i]);
      w.push_back(widths[i]);
    }
  }
  WidthSlope out;
  out.n = static_cast<int>(y.size());
  const double n = static_cast<double>(y.size());
  if (y.empty()) return out;
  double syy = 0, syw = 0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    syy += y[i] * y[i];
    syw += y[i] * w[i];
  }
  if (syy > 0) {
    out.slope_origin = syw / syy;
    if (y.size() >= 2) {
      double rss = 0;
      for (std::size_t i = 0; i < y.size(); ++i) {
        const double r = w[i] - out.slope_origin * y[i];
        rss += r * r;
      }
      out.slope_origin_error = std::sqrt(rss / (n - 1.0) / syy);
    }
  }
  if (y.size() >= 2) {
    double my = 0, mw = 0;
    for (std::size_t i = 0; i < y.size(); ++i) {
      my += y[i];
      mw += w[i];
    }
    my /= n;
    mw /= n;
    double sxx = 0, sxw = 0;
    for (std::size_t i = 0; i < y.size(); ++i) {
      sxx += (y[i] - my) * (y[i] - my);
      sxw += (y[i] - my) * (w[i] - mw);
    }
    if (sxx > 0) {
      out.slope = sxw / sxx;
      out.intercept = mw - out.slope * my;
      if (y.size() >= 3) {
        double rss = 0;
        for (std::size_t i = 0; i < y.size(); ++i) {
          const double r = w[i] - out.intercept - out.slope * y[i];
          rss += r * r;
        }
        const double s2 = rss / (n - 2.0);
        out.slope_error = std::sqrt(s2 / sxx);
        out.intercept_error = std::sqrt(s2 * (1.0 / n + my * my / sxx));
      }
    }
  }
  return out;
}

double symmetry(const std::vector<double>& below, const std::vector<double>& above, Parity parity) {
  if (below.size() != above.size() || below.empty()) {
    throw InputError("symmetry: profiles must have the same, non-zero size");
  }
  const double p = parity == Parity::odd ? -1.0 : 1.0;
  double num = 0, den = 0;
  for (std::size_t i = 0; i < below.size(); ++i) {
    const double d = below[i] - p * above[i];
    num += d * d;
    den += below[i] * below[i];
  }
  return den > 0 ? std::sqrt(num / den) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace granwave::analysis
