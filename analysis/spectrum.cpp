#include "analysis/spectrum.h"

#include <fftw3.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <memory>
#include <mutex>
#include <new>
#include <numeric>
#include <string>

#include "core/errors.h"

namespace granwave::analysis {
namespace {

constexpr double kPi = 3.14159265358979323846;

// ---- FFTW ownership ---------------------------------------------------------------------------
// The planner is not thread-safe; creation and destruction of plans go through one mutex.

std::mutex& planner_mutex() {
  static std::mutex m;
  return m;
}

struct FftwFree {
  void operator()(void* p) const noexcept { fftw_free(p); }
};
template <class T>
using FftwArray = std::unique_ptr<T[], FftwFree>;

template <class T>
FftwArray<T> allocate(std::size_t n) {
  void* p = fftw_malloc(sizeof(T) * std::max<std::size_t>(n, 1));
  if (p == nullptr) throw std::bad_alloc();
  return FftwArray<T>(static_cast<T*>(p));
}

/// An FFTW plan destroyed with its owner.
class Plan {
 public:
  template <class Make>
  explicit Plan(Make make) {
    std::lock_guard<std::mutex> lock(planner_mutex());
    plan_ = make();
    if (plan_ == nullptr) throw NumericalError("FFTW could not create a plan");
  }
  ~Plan() {
    std::lock_guard<std::mutex> lock(planner_mutex());
    fftw_destroy_plan(plan_);
  }
  Plan(const Plan&) = delete;
  Plan& operator=(const Plan&) = delete;
  void execute() const { fftw_execute(plan_); }

 private:
  fftw_plan plan_ = nullptr;
};

int fft_length(std::size_t n) {
  if (n == 0 || n > static_cast<std::size_t>(INT_MAX))
    throw InputError("FFT length " + std::to_string(n) + " out of range");
  return static_cast<int>(n);
}

/// X_k = Σ_n x_n e^{−2πikn/n_fft}, k = 0 … n_fft/2, x zero-padded to n_fft.
std::vector<std::complex<double>> forward_real(const std::vector<double>& x, std::size_t n_fft) {
  const int n = fft_length(n_fft);
  auto in = allocate<double>(n_fft);
  auto out = allocate<fftw_complex>(n_fft / 2 + 1);
  const Plan plan([&] { return fftw_plan_dft_r2c_1d(n, in.get(), out.get(), FFTW_ESTIMATE); });
  std::fill(in.get(), in.get() + n_fft, 0.0);
  std::copy(x.begin(), x.begin() + std::min(x.size(), n_fft), in.get());
  plan.execute();
  std::vector<std::complex<double>> result(n_fft / 2 + 1);
  for (std::size_t k = 0; k < result.size(); ++k) result[k] = {out[k][0], out[k][1]};
  return result;
}

/// Inverse of forward_real (normalised by 1/n_fft) from the n_fft/2 + 1 half spectrum.
std::vector<double> backward_real(const std::vector<std::complex<double>>& half,
                                  std::size_t n_fft) {
  const int n = fft_length(n_fft);
  auto in = allocate<fftw_complex>(n_fft / 2 + 1);
  auto out = allocate<double>(n_fft);
  const Plan plan([&] { return fftw_plan_dft_c2r_1d(n, in.get(), out.get(), FFTW_ESTIMATE); });
  for (std::size_t k = 0; k < n_fft / 2 + 1; ++k) {
    in[k][0] = half[k].real();
    in[k][1] = half[k].imag();
  }
  plan.execute();
  std::vector<double> result(out.get(), out.get() + n_fft);
  for (double& v : result) v /= static_cast<double>(n_fft);
  return result;
}

/// Inverse complex DFT normalised by 1/n.
std::vector<std::complex<double>> backward_complex(const std::vector<std::complex<double>>& z) {
  const int n = fft_length(z.size());
  auto in = allocate<fftw_complex>(z.size());
  auto out = allocate<fftw_complex>(z.size());
  const Plan plan(
      [&] { return fftw_plan_dft_1d(n, in.get(), out.get(), FFTW_BACKWARD, FFTW_ESTIMATE); });
  for (std::size_t k = 0; k < z.size(); ++k) {
    in[k][0] = z[k].real();
    in[k][1] = z[k].imag();
  }
  plan.execute();
  std::vector<std::complex<double>> result(z.size());
  for (std::size_t k = 0; k < z.size(); ++k)
    result[k] = std::complex<double>(out[k][0], out[k][1]) / static_cast<double>(z.size());
  return result;
}

/// Smallest 2^a 3^b 5^c 7^d ≥ n: sizes FFTW transforms fastest.
std::size_t good_size(std::size_t n) {
  for (std::size_t m = std::max<std::size_t>(n, 1);; ++m) {
    std::size_t r = m;
    for (std::size_t f : {2, 3, 5, 7})
      while (r % f == 0) r /= f;
    if (r == 1) return m;
  }
}

void require(bool ok, const std::string& what) {
  if (!ok) throw InputError(what);
}

void require_finite(const std::vector<double>& v, const char* name) {
  for (std::size_t i = 0; i < v.size(); ++i)
    require(std::isfinite(v[i]), std::string(name) + "[" + std::to_string(i) + "] is not finite");
}

/// Vertex offset of the parabola through (−1, a), (0, b), (1, c); 0 if degenerate.
double parabola_offset(double a, double b, double c) {
  const double curvature = a - 2.0 * b + c;
  return curvature < 0.0 ? 0.5 * (a - c) / curvature : 0.0;
}

LineFit weighted_fit(const std::vector<double>& x, const std::vector<double>& y,
                     const std::vector<double>* weights) {
  const std::size_t n = x.size();
  require(y.size() == n, "line fit: x and y have different lengths");
  require(weights == nullptr || weights->size() == n, "line fit: weights have the wrong length");
  require(n >= 2, "line fit: at least two points are needed");
  require_finite(x, "line fit: x");
  require_finite(y, "line fit: y");
  auto w = [&](std::size_t i) { return weights ? (*weights)[i] : 1.0; };
  double sw = 0.0, swx = 0.0, swy = 0.0, swxx = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    require(std::isfinite(w(i)) && w(i) > 0.0,
            "line fit: weight " + std::to_string(i) + " must be finite and > 0");
    sw += w(i);
    swx += w(i) * x[i];
    swy += w(i) * y[i];
    swxx += w(i) * x[i] * x[i];
  }
  const double xm = swx / sw, ym = swy / sw;
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    sxx += w(i) * (x[i] - xm) * (x[i] - xm);
    sxy += w(i) * (x[i] - xm) * (y[i] - ym);
  }
  require(sxx > 1e-24 * swxx, "line fit: all x are equal");
  LineFit f;
  f.points = static_cast<long>(n);
  f.slope = sxy / sxx;
  f.intercept = ym - f.slope * xm;
  double chi2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = y[i] - f.intercept - f.slope * x[i];
    chi2 += w(i) * r * r;
  }
  f.residual_variance =
      n > 2 ? chi2 / static_cast<double>(n - 2) : std::numeric_limits<double>::quiet_NaN();
  f.slope_error = std::sqrt(f.residual_variance / sxx);
  f.intercept_error = std::sqrt(f.residual_variance * (1.0 / sw + xm * xm / sxx));
  f.covariance = -xm * f.residual_variance / sxx;
  return f;
}

WaveSpeed speed_from_fit(const LineFit& fit) {
  WaveSpeed w;
  w.fit = fit;
  w.delay = fit.intercept;
  w.delay_error = fit.intercept_error;
  if (fit.slope > 0.0) {
    w.speed = 1.0 / fit.slope;
    w.speed_error = fit.slope_error / (fit.slope * fit.slope);
  } else {
    w.speed = w.speed_error = std::numeric_limits<double>::quiet_NaN();
  }
  return w;
}

}  // namespace

// ---- Amplitude spectrum ----------------------------------------------------------------------

std::vector<double> window_coefficients(SpectralWindow window, std::size_t n) {
  std::vector<double> w(n, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double phase = 2.0 * kPi * static_cast<double>(i) / static_cast<double>(n);
    switch (window) {
      case SpectralWindow::rectangular:
        break;
      case SpectralWindow::hann:
        w[i] = 0.5 - 0.5 * std::cos(phase);
        break;
      case SpectralWindow::hamming:
        w[i] = 0.54 - 0.46 * std::cos(phase);
        break;
      case SpectralWindow::blackman:
        w[i] = 0.42 - 0.5 * std::cos(phase) + 0.08 * std::cos(2.0 * phase);
        break;
    }
  }
  return w;
}

Spectrum amplitude_spectrum(const std::vector<double>& x, double dt,
                            const SpectrumOptions& options) {
  const std::size_t n = x.size();
  require(n >= 2, "spectrum: at least two samples are needed");
  require(std::isfinite(dt) && dt > 0.0, "spectrum: dt must be > 0 s");
  require_finite(x, "spectrum: x");
  const std::size_t n_fft = options.fft_size == 0 ? n : options.fft_size;
  require(n_fft >= n, "spectrum: fft_size must be 0 or at least the series length");
  require(options.tail_fraction > 0.0 && options.tail_fraction <= 1.0,
          "spectrum: tail_fraction must be in (0, 1]");

  double baseline = 0.0;
  if (options.baseline == SpectralBaseline::mean) {
    baseline = std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(n);
  } else if (options.baseline == SpectralBaseline::final_value) {
    if (std::isfinite(options.static_value)) {
      baseline = options.static_value;
    } else {
      const std::size_t tail = std::max<std::size_t>(
          1, static_cast<std::size_t>(std::ceil(options.tail_fraction * static_cast<double>(n))));
      baseline = std::accumulate(x.end() - static_cast<long>(tail), x.end(), 0.0) /
                 static_cast<double>(tail);
    }
  }
  const std::vector<double> w = window_coefficients(options.window, n);
  std::vector<double> y(n);
  double sum_w = 0.0, sum_w2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    y[i] = (x[i] - baseline) * w[i];
    sum_w += w[i];
    sum_w2 += w[i] * w[i];
  }
  const std::vector<std::complex<double>> X = forward_real(y, n_fft);

  Spectrum s;
  s.resolution = 1.0 / (static_cast<double>(n_fft) * dt);
  s.baseline = baseline;
  s.coherent_gain = sum_w / static_cast<double>(n);
  s.noise_bandwidth = static_cast<double>(n) * sum_w2 / (sum_w * sum_w);
  s.frequency.resize(X.size());
  s.amplitude.resize(X.size());
  for (std::size_t k = 0; k < X.size(); ++k) {
    const bool single = k == 0 || (n_fft % 2 == 0 && k == n_fft / 2);
    s.frequency[k] = static_cast<double>(k) * s.resolution;
    s.amplitude[k] = std::abs(X[k]) * (single ? 1.0 : 2.0) / sum_w;
  }
  return s;
}

RefinedMaximum refine_maximum(const std::vector<double>& a, std::size_t k) {
  require(k > 0 && k + 1 < a.size(),
          "peak refinement: bin " + std::to_string(k) + " has no two neighbours");
  RefinedMaximum r;
  if (a[k - 1] > 0.0 && a[k] > 0.0 && a[k + 1] > 0.0) {
    const double l0 = std::log(a[k - 1]), l1 = std::log(a[k]), l2 = std::log(a[k + 1]);
    const double d = parabola_offset(l0, l1, l2);
    r.bin = static_cast<double>(k) + d;
    r.value = std::exp(l1 - 0.25 * (l0 - l2) * d);
  } else {
    const double d = parabola_offset(a[k - 1], a[k], a[k + 1]);
    r.bin = static_cast<double>(k) + d;
    r.value = a[k] - 0.25 * (a[k - 1] - a[k + 1]) * d;
  }
  return r;
}

std::vector<SpectralPeak> dominant_frequencies(const Spectrum& spectrum, std::size_t count) {
  const std::vector<double>& a = spectrum.amplitude;
  std::vector<SpectralPeak> peaks;
  for (std::size_t k = 1; k + 1 < a.size(); ++k) {
    if (!(a[k] > a[k - 1] && a[k] >= a[k + 1])) continue;
    const RefinedMaximum r = refine_maximum(a, k);
    SpectralPeak p;
    p.bin = r.bin;
    p.amplitude = r.value;
    p.frequency = p.bin * spectrum.resolution;
    peaks.push_back(p);
  }
  std::stable_sort(peaks.begin(), peaks.end(), [](const SpectralPeak& l, const SpectralPeak& r) {
    return l.amplitude > r.amplitude;
  });
  if (peaks.size() > count) peaks.resize(count);
  return peaks;
}

// ---- Batched transforms -----------------------------------------------------------------------

std::vector<std::complex<double>> forward_real_rows(const std::vector<double>& x, std::size_t n) {
  require(n > 0 && x.size() % n == 0, "batched transform: rows of " + std::to_string(n) +
                                          " do not divide " + std::to_string(x.size()) + " values");
  const std::size_t rows = x.size() / n, half = n / 2 + 1;
  if (rows == 0) return {};
  const int len = fft_length(n), count = fft_length(rows);
  auto in = allocate<double>(x.size());
  auto out = allocate<fftw_complex>(rows * half);
  const Plan plan([&] {
    return fftw_plan_many_dft_r2c(1, &len, count, in.get(), nullptr, 1, len, out.get(), nullptr, 1,
                                  static_cast<int>(half), FFTW_ESTIMATE);
  });
  std::copy(x.begin(), x.end(), in.get());
  plan.execute();
  std::vector<std::complex<double>> result(rows * half);
  for (std::size_t k = 0; k < result.size(); ++k) result[k] = {out[k][0], out[k][1]};
  return result;
}

std::vector<std::complex<double>> forward_complex_rows(const std::vector<std::complex<double>>& z,
                                                       std::size_t n, std::size_t n_fft) {
  require(n > 0 && z.size() % n == 0, "batched transform: rows of " + std::to_string(n) +
                                          " do not divide " + std::to_string(z.size()) + " values");
  require(n_fft >= n, "batched transform: the padded length is shorter than a row");
  const std::size_t rows = z.size() / n;
  if (rows == 0) return {};
  const int len = fft_length(n_fft), count = fft_length(rows);
  auto in = allocate<fftw_complex>(rows * n_fft);
  auto out = allocate<fftw_complex>(rows * n_fft);
  const Plan plan([&] {
    return fftw_plan_many_dft(1, &len, count, in.get(), nullptr, 1, len, out.get(), nullptr, 1, len,
                              FFTW_FORWARD, FFTW_ESTIMATE);
  });
  for (std::size_t r = 0; r < rows; ++r)
    for (std::size_t j = 0; j < n_fft; ++j) {
      const std::complex<double> v = j < n ? z[r * n + j] : 0.0;
      in[r * n_fft + j][0] = v.real();
      in[r * n_fft + j][1] = v.imag();
    }
  plan.execute();
  std::vector<std::complex<double>> result(rows * n_fft);
  for (std::size_t k = 0; k < result.size(); ++k) result[k] = {out[k][0], out[k][1]};
  return result;
}

// ---- Analytic signal and envelope -----------------------------------------------------------

std::vector<std::complex<double>> analytic_signal(const std::vector<double>& x) {
  const std::size_t n = x.size();
  require(n >= 1, "analytic signal: empty series");
  require_finite(x, "analytic signal: x");
  const std::vector<std::complex<double>> X = forward_real(x, n);
  std::vector<std::complex<double>> Z(n, 0.0);
  Z[0] = X[0];
  for (std::size_t k = 1; 2 * k < n; ++k) Z[k] = 2.0 * X[k];
  if (n % 2 == 0) Z[n / 2] = X[n / 2];
  return backward_complex(Z);
}

std::vector<double> envelope(const std::vector<double>& x) {
  const std::vector<std::complex<double>> z = analytic_signal(x);
  std::vector<double> e(z.size());
  for (std::size_t i = 0; i < z.size(); ++i) e[i] = std::abs(z[i]);
  return e;
}

double envelope_arrival_time(const std::vector<double>& x, double dt, double t_start,
                             double fraction) {
  require(std::isfinite(dt) && dt > 0.0, "envelope arrival: dt must be > 0 s");
  require(fraction > 0.0 && fraction <= 1.0, "envelope arrival: fraction must be in (0, 1]");
  const std::vector<double> e = envelope(x);
  const double top = *std::max_element(e.begin(), e.end());
  if (!(top > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  const double level = fraction * top;
  std::size_t i = 0;
  while (e[i] < level) ++i;  // terminates: e reaches top ≥ level
  if (i == 0) return t_start;
  const double u = (level - e[i - 1]) / (e[i] - e[i - 1]);
  return t_start + (static_cast<double>(i - 1) + u) * dt;
}

// ---- Cross-correlation -------------------------------------------------------------------------

std::vector<double> cross_correlation(const std::vector<double>& x, const std::vector<double>& y) {
  require(!x.empty() && !y.empty(), "cross-correlation: empty series");
  require_finite(x, "cross-correlation: x");
  require_finite(y, "cross-correlation: y");
  const std::size_t nx = x.size(), ny = y.size();
  // Zero-padding to ≥ nx + ny − 1 keeps the positive and negative lags apart (no wrap).
  const std::size_t n_fft = good_size(nx + ny - 1);
  const std::vector<std::complex<double>> X = forward_real(x, n_fft), Y = forward_real(y, n_fft);
  std::vector<std::complex<double>> C(X.size());
  for (std::size_t k = 0; k < C.size(); ++k) C[k] = std::conj(X[k]) * Y[k];
  const std::vector<double> circular = backward_real(C, n_fft);
  std::vector<double> c(nx + ny - 1);
  for (std::size_t i = 0; i < c.size(); ++i) {
    const long m = static_cast<long>(i) - static_cast<long>(nx - 1);
    c[i] = circular[static_cast<std::size_t>(m >= 0 ? m : m + static_cast<long>(n_fft))];
  }
  return c;
}

CorrelationLag correlation_lag(const std::vector<double>& x, const std::vector<double>& y,
                               double dt, double max_lag) {
  require(std::isfinite(dt) && dt > 0.0, "cross-correlation: dt must be > 0 s");
  require(max_lag >= 0.0, "cross-correlation: max_lag must be >= 0 s");
  const std::vector<double> c = cross_correlation(x, y);
  const long offset = static_cast<long>(x.size()) - 1;
  long lo = -offset, hi = static_cast<long>(y.size()) - 1;
  if (std::isfinite(max_lag)) {
    const double limit = std::floor(max_lag / dt);
    if (limit < static_cast<double>(hi)) hi = static_cast<long>(limit);
    if (-limit > static_cast<double>(lo)) lo = -static_cast<long>(limit);
  }
  long best = lo;
  for (long m = lo; m <= hi; ++m)
    if (c[m + offset] > c[best + offset]) best = m;
  const long i = best + offset;
  double d = 0.0;
  if (i > 0 && i + 1 < static_cast<long>(c.size())) d = parabola_offset(c[i - 1], c[i], c[i + 1]);
  CorrelationLag r;
  r.lag_samples = best;
  r.lag = (static_cast<double>(best) + d) * dt;
  double xx = 0.0, yy = 0.0;
  for (double v : x) xx += v * v;
  for (double v : y) yy += v * v;
  r.coefficient = xx > 0.0 && yy > 0.0 ? c[i] / std::sqrt(xx * yy) : 0.0;
  return r;
}

// ---- Line fit and wave speed ------------------------------------------------------------------

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  return weighted_fit(x, y, nullptr);
}

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y,
                 const std::vector<double>& weights) {
  return weighted_fit(x, y, &weights);
}

WaveSpeed wave_speed_from_arrivals(const std::vector<double>& distances,
                                   const std::vector<double>& times) {
  return speed_from_fit(fit_line(distances, times));
}

WaveSpeed wave_speed_from_arrivals(const std::vector<double>& distances,
                                   const std::vector<double>& times,
                                   const std::vector<double>& time_errors) {
  require(time_errors.size() == times.size(), "wave speed: time_errors have the wrong length");
  std::vector<double> w(time_errors.size());
  for (std::size_t i = 0; i < w.size(); ++i) {
    require(std::isfinite(time_errors[i]) && time_errors[i] > 0.0,
            "wave speed: time_errors[" + std::to_string(i) + "] must be > 0 s");
    w[i] = 1.0 / (time_errors[i] * time_errors[i]);
  }
  return speed_from_fit(fit_line(distances, times, w));
}

}  // namespace granwave::analysis
