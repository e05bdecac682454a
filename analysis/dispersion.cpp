#include "analysis/dispersion.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <string>

#include "analysis/spectrum.h"
#include "core/errors.h"
#include "probes/wave_field.h"

namespace granwave::analysis {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

void require(bool ok, const std::string& what) {
  if (!ok) throw InputError(what);
}

std::string where_of(std::size_t r, std::size_t runs) {
  return runs > 1 ? "realisation " + std::to_string(r) : "the wave field";
}

/// The layout of a field (sizes, finite values, uniform times); `where` names it in the message.
void validate(const WaveField& f, const std::string& where, std::size_t min_samples) {
  const std::size_t nt = f.time.size(), ny = f.ny();
  require(nt >= min_samples, where + ": " + std::to_string(nt) + " time samples, at least " +
                                 std::to_string(min_samples) + " are needed");
  require(f.nx >= 4, where + ": " + std::to_string(f.nx) + " bins along x, at least 4 are needed");
  require(ny >= 1, where + ": no depth band");
  require(std::isfinite(f.lx) && f.lx > 0.0, where + ": the period L_x must be > 0 m");
  const std::size_t cells = ny * static_cast<std::size_t>(f.nx);
  require(f.count.size() == cells, where + ": " + std::to_string(f.count.size()) +
                                       " cell counts for " + std::to_string(cells) + " cells");
  require(f.values.size() == nt * cells * probes::wave_components,
          where + ": " + std::to_string(f.values.size()) + " values for " + std::to_string(nt) +
              " samples of " + std::to_string(cells) + " cells of 4 components");
  const double dt = f.dt();
  require(std::isfinite(dt) && dt > 0.0, where + ": the sample times must increase");
  for (std::size_t i = 1; i < nt; ++i) {
    const double step = f.time[i] - f.time[i - 1];
    require(std::abs(step - dt) <= 1e-6 * dt, where + ": the sample times are not uniform (step " +
                                                  std::to_string(step) + " s before sample " +
                                                  std::to_string(i) + ", " + std::to_string(dt) +
                                                  " s at the first)");
  }
  for (double v : f.values) require(std::isfinite(v), where + ": a value is not finite");
}

// ---- The spectra of one field -----------------------------------------------------------------

/// The sampling of one field's transforms.
struct Grid {
  std::size_t n = 0;        // samples
  std::size_t n_fft = 0;    // zero-padded time transform length
  std::size_t bins = 0;     // one-sided (folded) frequencies n_fft / 2 + 1
  std::size_t lowest = 0;   // first bin searched for a peak: ω > 2 × resolution
  int modes = 0;            // highest m
  double d_omega = 0.0;     // [rad/s] bin spacing 2π / (n_fft dt)
  double resolution = 0.0;  // [rad/s] 2π / T, T = n dt
  double refinement = 0.0;  // [rad/s] bound of the log-parabola's bias on a Hann-windowed tone
};

/// The largest bias of the log-parabola through three bins h apart (h in units of 2π / T) on the
/// main lobe of a Hann-windowed tone, |W(δ)|² with W = sinc δ / (1 − δ²), over the offsets of
/// the tone from a bin, in units of 2π / T: 0.015 at h = 1, 1.8·10⁻⁴ at h = 1/4 (the default
/// padding).
double refinement_bias(double h) {
  auto log_power = [](double d) {
    if (std::abs(d) < 1e-9) return 0.0;
    if (std::abs(std::abs(d) - 1.0) < 1e-9) return 2.0 * std::log(0.5);
    return 2.0 * std::log(std::abs(std::sin(kPi * d) / (kPi * d * (1.0 - d * d))));
  };
  double worst = 0.0;
  for (int i = 0; i <= 20; ++i) {
    const double u = 0.5 * h * i / 20.0;  // the tone sits u right of the middle bin
    const double a = log_power(-h - u), b = log_power(-u), c = log_power(h - u);
    const double curvature = a - 2.0 * b + c;
    const double d = curvature < 0.0 ? 0.5 * (a - c) / curvature : 0.0;
    worst = std::max(worst, std::abs(d * h - u));
  }
  return worst;
}

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  const auto mid = v.begin() + static_cast<long>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  if (v.size() % 2 == 1) return *mid;
  return 0.5 * (*mid + *std::max_element(v.begin(), mid));
}

/// Full width at half `level` of the peak of p around bin k, by linear interpolation between
/// the bins where p crosses the level, in bins; twice the one half-width when the other side does
/// not fall to the level before the end (a peak so broad it reaches ω = 0); NaN if neither does.
double half_level_width(const std::vector<double>& p, std::size_t k, double level) {
  std::size_t lo = k, hi = k;
  while (lo > 0 && p[lo] >= level) --lo;
  while (hi + 1 < p.size() && p[hi] >= level) ++hi;
  const bool left = p[lo] < level, right = p[hi] < level;
  const double x_lo = left ? lo + (level - p[lo]) / (p[lo + 1] - p[lo]) : kNaN;
  const double x_hi = right ? hi - (level - p[hi]) / (p[hi - 1] - p[hi]) : kNaN;
  if (left && right) return x_hi - x_lo;
  if (left) return 2.0 * (static_cast<double>(k) - x_lo);
  if (right) return 2.0 * (x_hi - static_cast<double>(k));
  return kNaN;
}

/// The one-sided power of a complex series: |Z(ω)|² + |Z(−ω)|², bins 0 … n_fft / 2.
void fold(const std::complex<double>* z, std::size_t n_fft, double* out) {
  for (std::size_t b = 0; b <= n_fft / 2; ++b) {
    out[b] = std::norm(z[b]);
    if (b > 0 && b < n_fft - b) out[b] += std::norm(z[n_fft - b]);
  }
}

Grid make_grid(const WaveField& f, const DispersionOptions& o) {
  require(o.zero_pad >= 1, "dispersion: zero_pad must be >= 1, not " + std::to_string(o.zero_pad));
  require(o.max_mode >= 0 && o.max_mode <= f.nx / 2,
          "dispersion: max_mode " + std::to_string(o.max_mode) +
              " must be in [0, nx/2 = " + std::to_string(f.nx / 2) + "]");
  require(std::isfinite(o.min_prominence) && o.min_prominence > 0.0,
          "dispersion: min_prominence must be > 0");
  Grid g;
  g.n = f.time.size();
  g.n_fft = 1;
  while (g.n_fft < static_cast<std::size_t>(o.zero_pad) * g.n) g.n_fft *= 2;
  g.bins = g.n_fft / 2 + 1;
  g.modes = o.max_mode == 0 ? f.nx / 2 : o.max_mode;
  g.d_omega = 2.0 * kPi / (static_cast<double>(g.n_fft) * f.dt());
  g.resolution = 2.0 * kPi / (static_cast<double>(g.n) * f.dt());
  g.lowest = static_cast<std::size_t>(std::floor(2.0 * g.resolution / g.d_omega)) + 1;
  const double h = g.d_omega / g.resolution;  // bin spacing in units of 2π / T
  g.refinement = refinement_bias(h) * g.resolution;
  return g;
}

/// The folded powers of one band's component at m = 0 … modes, mode-major (m·bins + b), with a
/// Hann window (the peak, the map) and with none (the width). Per time sample, the x transform
/// over the nx bins, the empty cells taken as 0 and the sum divided by the cells with grains, ×2
/// for 0 < m < nx/2 (one-sided in k); then per mode the time transform, the window's sum divided
/// out: a travelling wave a cos(kx − ωt) gives power a² at its peak.
struct BandSpectra {
  std::vector<double> hann, rect;
};
BandSpectra band_spectra(const WaveField& f, std::size_t j, int component, const Grid& g) {
  const std::size_t nx = static_cast<std::size_t>(f.nx), ny = f.ny(), half = nx / 2 + 1;
  int occupied = 0;
  for (std::size_t i = 0; i < nx; ++i) occupied += f.count[j * nx + i] > 0 ? 1 : 0;
  std::vector<double> rows(g.n * nx);
  for (std::size_t t = 0; t < g.n; ++t)
    for (std::size_t i = 0; i < nx; ++i)
      rows[t * nx + i] =
          f.count[j * nx + i] > 0
              ? f.values[((t * ny + j) * nx + i) * probes::wave_components + component]
              : 0.0;
  const std::vector<std::complex<double>> x = forward_real_rows(rows, nx);
  const std::size_t modes = static_cast<std::size_t>(g.modes) + 1;
  BandSpectra s;
  for (SpectralWindow window : {SpectralWindow::hann, SpectralWindow::rectangular}) {
    const std::vector<double> w = window_coefficients(window, g.n);
    double sum_w = 0.0;
    for (double v : w) sum_w += v;
    std::vector<std::complex<double>> series(modes * g.n);
    for (std::size_t m = 0; m < modes; ++m) {
      const double one_sided = m == 0 || 2 * m == nx ? 1.0 : 2.0;
      const double scale = one_sided / (occupied * sum_w);
      for (std::size_t t = 0; t < g.n; ++t) series[m * g.n + t] = x[t * half + m] * (w[t] * scale);
    }
    const std::vector<std::complex<double>> z = forward_complex_rows(series, g.n, g.n_fft);
    std::vector<double>& p = window == SpectralWindow::hann ? s.hann : s.rect;
    p.resize(modes * g.bins);
    for (std::size_t m = 0; m < modes; ++m) fold(&z[m * g.n_fft], g.n_fft, &p[m * g.bins]);
  }
  return s;
}

/// The rectangular window's own FWHM [rad/s] as half_level_width measures it on a tone at ω
/// sampled on the bins: the Dirichlet lobe |sin(nΔ/2) / (n sin(Δ/2))|², Δ = ω_b − ω, at the same
/// offset from the bins as the peak, so that an undamped tone's width is removed to ≈ 0.
double window_fwhm(const Grid& g, double omega) {
  const double n = static_cast<double>(g.n), per_bin = 2.0 * kPi / static_cast<double>(g.n_fft);
  const double centre = omega / g.d_omega;
  const long reach = static_cast<long>(g.n_fft / g.n) + 2;
  std::vector<double> lobe(static_cast<std::size_t>(2 * reach + 1));
  for (long i = -reach; i <= reach; ++i) {
    const double delta =
        (std::round(centre) + static_cast<double>(i) - centre) * per_bin;  // [rad/sample]
    const double s = std::sin(0.5 * delta);
    lobe[static_cast<std::size_t>(i + reach)] =
        std::abs(s) < 1e-12 ? 1.0 : std::pow(std::sin(0.5 * n * delta) / (n * s), 2);
  }
  std::size_t k = static_cast<std::size_t>(reach);
  if (lobe[k + 1] > lobe[k]) ++k;
  if (lobe[k - 1] > lobe[k]) --k;
  return half_level_width(lobe, k, 0.5 * refine_maximum(lobe, k).value) * g.d_omega;
}

/// A peak of one mode's spectrum.
struct Peak {
  bool found = false;
  double omega = kNaN;  // [rad/s] of the Hann power, refined
  double power = 0.0;   // [m²/s²] refined
  double width = kNaN;  // Γ [rad/s]
  double prominence = 0.0;
};

/// The largest local maximum of the Hann power in bins [lo, hi] (hi < bins − 1), refined by the
/// log-parabola; its width from the unwindowed power (see measure_dispersion's comment).
Peak find_peak(const std::vector<double>& hann, const std::vector<double>& rect, const Grid& g,
               std::size_t lo, std::size_t hi) {
  Peak p;
  std::size_t best = 0;
  for (std::size_t b = std::max<std::size_t>(lo, 1); b <= hi && b + 1 < g.bins; ++b)
    if (hann[b] > hann[b - 1] && hann[b] >= hann[b + 1] && (best == 0 || hann[b] > hann[best]))
      best = b;
  if (best == 0) return p;
  const RefinedMaximum r = refine_maximum(hann, best);
  p.found = true;
  p.omega = r.bin * g.d_omega;
  p.power = r.value;
  p.prominence =
      r.value / median(std::vector<double>(hann.begin() + static_cast<long>(g.lowest), hann.end()));
  // The unwindowed peak: uphill from the Hann one.
  std::size_t k = best;
  while (k + 1 < g.bins && rect[k + 1] > rect[k]) ++k;
  while (k > 1 && rect[k - 1] > rect[k]) --k;
  const double top = k + 1 < g.bins ? refine_maximum(rect, k).value : rect[k];
  const double fwhm = half_level_width(rect, k, 0.5 * top) * g.d_omega;
  const double own = window_fwhm(g, p.omega);
  p.width = std::sqrt(std::max(fwhm * fwhm - own * own, 0.0));
  return p;
}

/// Mean and sample variance of the finite values.
struct Moments {
  double n = 0.0, sum = 0.0, sum2 = 0.0;
  void add(double v) {
    if (!std::isfinite(v)) return;
    n += 1.0;
    sum += v;
    sum2 += v * v;
  }
  double mean() const { return n > 0.0 ? sum / n : kNaN; }
  double variance() const {
    return n > 1.0 ? std::max(sum2 - sum * sum / n, 0.0) / (n - 1.0) : 0.0;
  }
};

// ---- Derived quantities of a branch ----------------------------------------------------------

/// ω² = c² k² + ω₀² by least squares in (k², ω²), weights 1 / (2ω σ_ω)², the covariance scaled by
/// the reduced χ² when it exceeds 1.
LongWavelength fit_long_wavelength(const std::vector<BranchPoint>& points, int last, double k_max) {
  LongWavelength lw;
  lw.speed = lw.speed_error = lw.cutoff = lw.cutoff_error = kNaN;
  double sw = 0.0, swx = 0.0, swy = 0.0, swxx = 0.0, swxy = 0.0;
  std::vector<const BranchPoint*> used;
  for (const BranchPoint& p : points) {
    if (p.mode > last || (p.k > k_max && p.mode > 3)) continue;
    used.push_back(&p);
    const double sigma = std::max(2.0 * p.omega * p.omega_error, 1e-12 * p.omega * p.omega);
    const double w = 1.0 / (sigma * sigma), x = p.k * p.k, y = p.omega * p.omega;
    sw += w, swx += w * x, swy += w * y, swxx += w * x * x, swxy += w * x * y;
  }
  lw.points = static_cast<int>(used.size());
  const double det = sw * swxx - swx * swx;
  if (used.size() < 2 || !(det > 1e-12 * sw * swxx)) return lw;
  const double slope = (sw * swxy - swx * swy) / det, intercept = (swxx * swy - swx * swxy) / det;
  double chi2 = 0.0;
  for (const BranchPoint* p : used) {
    const double sigma = std::max(2.0 * p->omega * p->omega_error, 1e-12 * p->omega * p->omega);
    const double r = (p->omega * p->omega - intercept - slope * p->k * p->k) / sigma;
    chi2 += r * r;
  }
  const double scale =
      used.size() > 2 ? std::max(1.0, chi2 / static_cast<double>(used.size() - 2)) : 1.0;
  const double var_slope = scale * sw / det, var_intercept = scale * swxx / det;
  if (slope > 0.0) {
    lw.speed = std::sqrt(slope);
    lw.speed_error = std::sqrt(var_slope) / (2.0 * lw.speed);
  }
  // ω₀ from ω₀² ± σ: 0 when ω₀² < 0, the error the upper one-σ step of the root (σ / 2ω₀ far
  // from 0, √σ at 0).
  const double cut2 = std::max(intercept, 0.0);
  lw.cutoff = std::sqrt(cut2);
  lw.cutoff_error = std::sqrt(cut2 + std::sqrt(var_intercept)) - lw.cutoff;
  return lw;
}

/// Q, the velocities, the attenuation length, the unbroken run of resolved modes, the long-
/// wavelength fit and the Ioffe–Regel frequency, from the points' ω, Γ and `resolved`.
void finish_branch(Branch& b, double k_max) {
  std::vector<BranchPoint>& p = b.points;
  for (BranchPoint& q : p) {
    q.q = q.width > 0.0 ? q.omega / q.width : kInf;
    q.phase_velocity = q.omega / q.k;
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    const bool before = i > 0 && p[i - 1].resolved, after = i + 1 < p.size() && p[i + 1].resolved;
    const BranchPoint& lo = before ? p[i - 1] : p[i];
    const BranchPoint& hi = after ? p[i + 1] : p[i];
    p[i].group_velocity =
        p[i].resolved && (before || after) ? (hi.omega - lo.omega) / (hi.k - lo.k) : kNaN;
    p[i].attenuation_length = p[i].width > 0.0 ? 2.0 * p[i].group_velocity / p[i].width : kInf;
  }
  b.last_resolved_mode = 0;
  for (const BranchPoint& q : p) {
    if (!q.resolved || q.mode != b.last_resolved_mode + 1) break;
    b.last_resolved_mode = q.mode;
  }
  b.long_wavelength = fit_long_wavelength(p, b.last_resolved_mode, k_max);
  // Q falls to π between two modes of the unbroken run: linear in ω between them (ω of the
  // first mode, an upper bound, when Q ≤ π there already).
  b.ioffe_regel = kNaN;
  for (std::size_t i = 0; i < p.size() && p[i].mode <= b.last_resolved_mode; ++i) {
    if (p[i].q > kPi) continue;
    if (i == 0 || !std::isfinite(p[i - 1].q)) {
      b.ioffe_regel = p[i].omega;
    } else {
      const BranchPoint &a = p[i - 1], &c = p[i];
      b.ioffe_regel = a.omega + (kPi - a.q) / (c.q - a.q) * (c.omega - a.omega);
    }
    break;
  }
}

double default_k_max(const WaveField& f, const DispersionOptions& o) {
  return o.fit_k_max > 0.0 ? o.fit_k_max : 0.125 * kPi * f.nx / f.lx;
}

/// One branch of one field: the peaks of the band-averaged spectra, then each band's own peak
/// near it for the scatter.
Branch measure_branch(const WaveField& f, const std::vector<std::size_t>& bands, int component,
                      const Grid& g, const DispersionOptions& o, PowerMap& map) {
  const std::size_t modes = static_cast<std::size_t>(g.modes) + 1;
  std::vector<double> hann(modes * g.bins, 0.0), rect(modes * g.bins, 0.0);
  for (std::size_t j : bands) {
    const BandSpectra s = band_spectra(f, j, component, g);
    for (std::size_t i = 0; i < hann.size(); ++i) hann[i] += s.hann[i], rect[i] += s.rect[i];
  }
  for (std::size_t i = 0; i < hann.size(); ++i) hann[i] /= bands.size(), rect[i] /= bands.size();
  auto mode_of = [&](const std::vector<double>& v, std::size_t m) {
    return std::vector<double>(v.begin() + static_cast<long>(m * g.bins),
                               v.begin() + static_cast<long>((m + 1) * g.bins));
  };
  // The branch is followed from m = 1: with mode m − 1 resolved, mode m's peak is sought between
  // 0.8 ω_{m−1} and 1.25 ω_{m−1} m/(m − 1) (an acoustic branch bends down, its phase velocity does
  // not grow, and a slab's cut-off only lowers the ratio), so that a flat band above it (the
  // rotations' optical branch of frictional grains, ≈ √(3 k_t a²/I) in a crystal) or the other
  // branch's stronger peak is not taken for it; without a resolved mode before, the whole range.
  std::vector<Peak> peaks(modes);
  for (std::size_t m = 1; m < modes; ++m) {
    std::size_t lo = g.lowest, hi = g.bins - 2;
    const Peak& before = peaks[m - 1];
    if (m > 1 && before.found && before.prominence > o.min_prominence) {
      const double bin = before.omega / g.d_omega;
      lo = std::max(lo, static_cast<std::size_t>(std::floor(0.8 * bin)));
      hi = std::min(hi, static_cast<std::size_t>(std::ceil(1.25 * bin * m / (m - 1.0))));
    }
    peaks[m] = find_peak(mode_of(hann, m), mode_of(rect, m), g, lo, hi);
  }
  // Each band's peak within a half width (at least the resolution) of the averaged one.
  std::vector<Moments> omega(modes), width(modes);
  for (std::size_t j : bands) {
    if (bands.size() < 2) break;
    const BandSpectra s = band_spectra(f, j, component, g);
    for (std::size_t m = 1; m < modes; ++m) {
      if (!peaks[m].found) continue;
      const double half = std::isfinite(peaks[m].width) ? 0.5 * peaks[m].width : 0.0;
      const double reach = std::max(half, g.resolution) / g.d_omega;
      const double centre = peaks[m].omega / g.d_omega;
      const std::size_t lo = static_cast<std::size_t>(std::max(centre - reach, double(g.lowest)));
      const std::size_t hi = static_cast<std::size_t>(std::min(centre + reach, double(g.bins - 2)));
      const Peak band = find_peak(mode_of(s.hann, m), mode_of(s.rect, m), g, lo, hi);
      if (!band.found) continue;
      omega[m].add(band.omega);
      width[m].add(band.width);
    }
  }
  Branch b;
  b.name = component == probes::wave_vx ? "longitudinal" : "transverse";
  for (std::size_t m = 1; m < modes; ++m) {
    BranchPoint q;
    q.mode = static_cast<int>(m);
    q.k = 2.0 * kPi * static_cast<double>(m) / f.lx;
    q.omega = peaks[m].omega;
    q.width = peaks[m].width;
    q.prominence = peaks[m].prominence;
    q.resolved = peaks[m].found && peaks[m].prominence > o.min_prominence;
    const double nb = std::max(omega[m].n, 1.0);
    q.omega_error = std::sqrt(omega[m].variance() / nb + g.refinement * g.refinement);
    q.width_error =
        std::sqrt(width[m].variance() / std::max(width[m].n, 1.0) + g.d_omega * g.d_omega);
    b.points.push_back(q);
  }
  finish_branch(b, default_k_max(f, o));
  map.k.resize(modes);
  for (std::size_t m = 0; m < modes; ++m) map.k[m] = 2.0 * kPi * static_cast<double>(m) / f.lx;
  map.omega.resize(g.bins);
  for (std::size_t n = 0; n < g.bins; ++n) map.omega[n] = static_cast<double>(n) * g.d_omega;
  map.power = std::move(hann);
  return b;
}

}  // namespace

// ---- Dispersion --------------------------------------------------------------------------------

Dispersion measure_dispersion(const WaveField& field, const DispersionOptions& options) {
  validate(field, "dispersion: the wave field", 16);
  const Grid g = make_grid(field, options);
  std::vector<std::size_t> bands;
  const std::size_t nx = static_cast<std::size_t>(field.nx);
  for (std::size_t j = 0; j < field.ny(); ++j) {
    bool grains = false;
    for (std::size_t i = 0; i < nx; ++i) grains = grains || field.count[j * nx + i] > 0;
    if (grains && std::abs(field.y[j]) >= options.min_distance) bands.push_back(j);
  }
  require(!bands.empty(), "dispersion: no band with grains at |y| >= min_distance = " +
                              std::to_string(options.min_distance) + " m");
  Dispersion d;
  d.longitudinal = measure_branch(field, bands, probes::wave_vx, g, options, d.power_l);
  d.transverse = measure_branch(field, bands, probes::wave_vy, g, options, d.power_t);
  d.resolution = g.resolution;
  d.record = static_cast<double>(g.n) * field.dt();
  d.bands = static_cast<int>(bands.size());
  return d;
}

namespace {

/// The ensemble's branch from the realisations' own: per mode, the mean and standard error of the
/// resolved peaks (a mode is resolved if it is in at least half of them).
Branch ensemble_branch(const std::vector<const Branch*>& runs,
                       const std::vector<double>& refinement, double d_omega, double k_max) {
  Branch b;
  b.name = runs.front()->name;
  std::size_t modes = runs.front()->points.size();
  for (const Branch* r : runs) modes = std::min(modes, r->points.size());
  const double floor = *std::max_element(refinement.begin(), refinement.end());
  for (std::size_t i = 0; i < modes; ++i) {
    Moments k, omega, width, prominence;
    double single_error = 0.0, single_width_error = 0.0;
    for (const Branch* r : runs) {
      const BranchPoint& p = r->points[i];
      k.add(p.k);
      if (!p.resolved) continue;
      omega.add(p.omega), width.add(p.width), prominence.add(p.prominence);
      single_error = p.omega_error, single_width_error = p.width_error;
    }
    BranchPoint q;
    q.mode = runs.front()->points[i].mode;
    q.k = k.mean();
    q.omega = omega.mean(), q.width = width.mean(),
    q.prominence = prominence.n > 0 ? prominence.mean() : 0.0;
    q.resolved = omega.n > 0 && 2.0 * omega.n >= static_cast<double>(runs.size());
    q.omega_error =
        omega.n > 1 ? std::sqrt(omega.variance() / omega.n + floor * floor) : single_error;
    q.width_error = width.n > 1 ? std::sqrt(width.variance() / width.n + d_omega * d_omega)
                                : single_width_error;
    b.points.push_back(q);
  }
  finish_branch(b, k_max);
  return b;
}

/// The realisations' maps averaged on the first one's grid (linear in ω), over their common modes.
PowerMap mean_map(const std::vector<const PowerMap*>& maps) {
  PowerMap out;
  std::size_t modes = maps.front()->k.size();
  for (const PowerMap* m : maps) modes = std::min(modes, m->k.size());
  out.omega = maps.front()->omega;
  const std::size_t nw = out.omega.size();
  out.k.assign(modes, 0.0);
  out.power.assign(modes * nw, 0.0);
  for (const PowerMap* m : maps) {
    const std::size_t n = m->omega.size();
    const double step = m->omega[1] - m->omega[0];
    for (std::size_t i = 0; i < modes; ++i) {
      out.k[i] += m->k[i] / maps.size();
      for (std::size_t b = 0; b < nw; ++b) {
        const double x = out.omega[b] / step;
        const std::size_t a = std::min(static_cast<std::size_t>(x), n - 2);
        const double u = std::min(x - a, 1.0);
        const double v = (1.0 - u) * m->power[i * n + a] + u * m->power[i * n + a + 1];
        out.power[i * nw + b] += (x <= n - 1 ? v : 0.0) / maps.size();
      }
    }
  }
  return out;
}

}  // namespace

Dispersion measure_dispersion(const std::vector<WaveField>& runs,
                              const DispersionOptions& options) {
  require(!runs.empty(), "dispersion: no realisation");
  if (runs.size() == 1) return measure_dispersion(runs.front(), options);
  std::vector<Dispersion> each;
  std::vector<double> refinement;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    validate(runs[r], "dispersion: " + where_of(r, runs.size()), 16);
    refinement.push_back(make_grid(runs[r], options).refinement);
    each.push_back(measure_dispersion(runs[r], options));
  }
  Dispersion d;
  d.realizations = static_cast<int>(runs.size());
  d.resolution = 0.0, d.record = kInf, d.bands = each.front().bands;
  std::vector<const Branch*> l, t;
  std::vector<const PowerMap*> ml, mt;
  for (const Dispersion& e : each) {
    d.resolution = std::max(d.resolution, e.resolution);
    d.record = std::min(d.record, e.record);
    d.bands = std::min(d.bands, e.bands);
    l.push_back(&e.longitudinal), t.push_back(&e.transverse);
    ml.push_back(&e.power_l), mt.push_back(&e.power_t);
  }
  const double k_max = default_k_max(runs.front(), options);
  const double d_omega = each.front().power_l.omega[1];
  d.longitudinal = ensemble_branch(l, refinement, d_omega, k_max);
  d.transverse = ensemble_branch(t, refinement, d_omega, k_max);
  d.power_l = mean_map(ml);
  d.power_t = mean_map(mt);
  return d;
}

// ---- Coherence ---------------------------------------------------------------------------------

namespace {

/// The realisations on the first one's times up to the shortest record: sample index and linear
/// weight of each common time in each realisation.
struct Common {
  std::vector<double> time;
  std::vector<std::vector<std::pair<std::size_t, double>>> at;  // [r][t]
  std::vector<std::vector<std::size_t>> cells;  // [band]: the cells with grains in every one
};
Common common_grid(const std::vector<WaveField>& runs, const char* what) {
  require(!runs.empty(), std::string(what) + ": no realisation");
  double first = -kInf, last = kInf;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    validate(runs[r], std::string(what) + ": " + where_of(r, runs.size()), 2);
    require(runs[r].nx == runs[0].nx && runs[r].ny() == runs[0].ny(),
            std::string(what) + ": realisation " + std::to_string(r) + " has another grid (" +
                std::to_string(runs[r].nx) + " x " + std::to_string(runs[r].ny()) + " cells, not " +
                std::to_string(runs[0].nx) + " x " + std::to_string(runs[0].ny()) + ")");
    first = std::max(first, runs[r].time.front());
    last = std::min(last, runs[r].time.back());
  }
  Common c;
  for (double t : runs[0].time)
    if (t >= first - 1e-9 * runs[0].dt() && t <= last + 1e-9 * runs[0].dt()) c.time.push_back(t);
  require(!c.time.empty(),
          std::string(what) + ": the realisations' records do not overlap in time");
  c.at.resize(runs.size());
  for (std::size_t r = 0; r < runs.size(); ++r)
    for (double t : c.time) {
      const WaveField& f = runs[r];
      const double x = std::max((t - f.time.front()) / f.dt(), 0.0);
      const std::size_t i = std::min(static_cast<std::size_t>(x), f.time.size() - 2);
      c.at[r].push_back({i, std::min(x - static_cast<double>(i), 1.0)});
    }
  const std::size_t nx = static_cast<std::size_t>(runs[0].nx);
  c.cells.resize(runs[0].ny());
  for (std::size_t cell = 0; cell < runs[0].count.size(); ++cell) {
    bool all = true;
    for (const WaveField& f : runs) all = all && f.count[cell] > 0;
    if (all) c.cells[cell / nx].push_back(cell);
  }
  return c;
}

/// Component c of realisation r in `cell` (j·nx + i) at common time t.
double sample(const std::vector<WaveField>& runs, const Common& c, std::size_t r, std::size_t t,
              std::size_t cell, int component) {
  const WaveField& f = runs[r];
  const std::size_t cells = f.count.size(), k = c.at[r][t].first;
  const double u = c.at[r][t].second;
  const double a = f.values[(k * cells + cell) * probes::wave_components + component];
  const double b = f.values[((k + 1) * cells + cell) * probes::wave_components + component];
  return (1.0 - u) * a + u * b;
}

/// Σ |mean|²_unbiased of n vectors with sum s (|s|²) and sum of squares q.
double coherent_part(double s2, double q, double n) {
  return s2 / (n * n) - (q - s2 / n) / (n * (n - 1.0));
}

}  // namespace

Coherence coherent_fraction(const std::vector<WaveField>& runs) {
  const Common c = common_grid(runs, "coherent fraction");
  const std::size_t R = runs.size(), nt = c.time.size();
  Coherence out;
  out.time = c.time;
  out.y = runs[0].y;
  out.realizations = static_cast<int>(R);
  out.kind = R > 1 ? "ensemble" : "along x";
  out.fraction.assign(out.y.size() * nt, kNaN);
  out.error.assign(out.y.size() * nt, R > 1 ? kNaN : 0.0);
  std::vector<double> vx(R), vy(R), num(R), den(R);
  for (std::size_t j = 0; j < out.y.size(); ++j)
    for (std::size_t t = 0; t < nt; ++t) {
      double numerator = 0.0, denominator = 0.0, sx_band = 0.0, sy_band = 0.0, cells = 0.0;
      std::fill(num.begin(), num.end(), 0.0);
      std::fill(den.begin(), den.end(), 0.0);
      for (std::size_t cell : c.cells[j]) {
        double sx = 0.0, sy = 0.0, q = 0.0;
        for (std::size_t r = 0; r < R; ++r) {
          vx[r] = sample(runs, c, r, t, cell, probes::wave_vx);
          vy[r] = sample(runs, c, r, t, cell, probes::wave_vy);
          sx += vx[r], sy += vy[r], q += vx[r] * vx[r] + vy[r] * vy[r];
        }
        cells += 1.0, sx_band += sx, sy_band += sy;
        denominator += q / R;
        if (R == 1) continue;
        numerator += coherent_part(sx * sx + sy * sy, q, R);
        for (std::size_t r = 0; r < R && R > 2; ++r) {  // leave realisation r out
          const double ax = sx - vx[r], ay = sy - vy[r], aq = q - vx[r] * vx[r] - vy[r] * vy[r];
          num[r] += coherent_part(ax * ax + ay * ay, aq, R - 1.0);
          den[r] += aq / (R - 1.0);
        }
      }
      if (!(denominator > 0.0)) continue;  // no motion (before the wave): NaN
      double& f = out.fraction[j * nt + t];
      if (R == 1) {
        f = (sx_band * sx_band + sy_band * sy_band) / (cells * cells) / (denominator / cells);
        continue;
      }
      f = numerator / denominator;
      if (R < 3) continue;
      double mean = 0.0, spread = 0.0;
      for (std::size_t r = 0; r < R; ++r) mean += num[r] / den[r] / R;
      for (std::size_t r = 0; r < R; ++r)
        spread += (num[r] / den[r] - mean) * (num[r] / den[r] - mean);
      out.error[j * nt + t] = std::sqrt((R - 1.0) / R * spread);
    }
  return out;
}

CommonFields common_bands(const std::vector<WaveField>& runs) {
  require(!runs.empty(), "wave fields: no realisation");
  CommonFields out;
  for (const WaveField& f : runs) {
    if (f.nx == runs[0].nx)
      out.fields.push_back(f);
    else
      ++out.left_out;
  }
  // The bands of the first whose centre every other has (to a tenth of a band).
  const WaveField& first = out.fields[0];
  const double band = first.ny() > 1 ? std::abs(first.y[1] - first.y[0]) : 1.0;
  std::vector<double> keep;
  for (double y : first.y) {
    bool all = true;
    for (const WaveField& f : out.fields)
      all = all && std::any_of(f.y.begin(), f.y.end(), [&](double v) { return std::abs(v - y) < 0.1 * band; });
    if (all) keep.push_back(y);
  }
  require(!keep.empty(), "wave fields: the realisations have no depth band in common");
  const std::size_t nx = static_cast<std::size_t>(first.nx);
  for (WaveField& f : out.fields) {
    std::vector<std::size_t> rows;  // f's band of each kept one
    for (double y : keep)
      for (std::size_t j = 0; j < f.ny(); ++j)
        if (std::abs(f.y[j] - y) < 0.1 * band) rows.push_back(j);
    if (rows.size() == f.ny()) continue;
    WaveField cut = f;
    cut.y.clear();
    cut.count.clear();
    cut.values.clear();
    for (std::size_t j : rows) {
      cut.y.push_back(f.y[j]);
      cut.count.insert(cut.count.end(), f.count.begin() + long(j * nx), f.count.begin() + long((j + 1) * nx));
    }
    const std::size_t per_band = nx * probes::wave_components, per_sample = f.ny() * per_band;
    for (std::size_t t = 0; t < f.time.size(); ++t)
      for (std::size_t j : rows) {
        const auto from = f.values.begin() + long(t * per_sample + j * per_band);
        cut.values.insert(cut.values.end(), from, from + long(per_band));
      }
    f = std::move(cut);
  }
  return out;
}

DepthDecay depth_decay(const std::vector<WaveField>& runs, bool point_source) {
  const Common c = common_grid(runs, "depth decay");
  const std::size_t R = runs.size(), nx = static_cast<std::size_t>(runs[0].nx);
  DepthDecay out;
  out.geometry = point_source ? "cylindrical" : "plane";
  std::vector<double> x, logs;
  for (std::size_t j = 0; j < runs[0].ny(); ++j) {
    if (!(runs[0].y[j] < 0.0)) continue;
    std::vector<std::size_t> cells;
    for (std::size_t cell : c.cells[j])
      if (!point_source || cell % nx == 0) cells.push_back(cell);
    if (cells.empty()) continue;
    double peak = 0.0;
    for (std::size_t t = 0; t < c.time.size(); ++t) {
      double v = 0.0;
      for (std::size_t cell : cells)
        for (std::size_t r = 0; r < R; ++r) v += sample(runs, c, r, t, cell, probes::wave_vy);
      peak = std::max(peak, std::abs(v) / static_cast<double>(cells.size() * R));
    }
    if (!(peak > 0.0)) continue;
    const double depth = -runs[0].y[j];
    out.depth.push_back(depth);
    out.amplitude.push_back(peak);
    x.push_back(depth);
    logs.push_back(std::log(point_source ? peak * std::sqrt(depth) : peak));
  }
  require(x.size() >= 2,
          "depth decay: fewer than two bands below the source have grains and motion");
  const LineFit fit = fit_line(x, logs);
  out.length = fit.slope < 0.0 ? -1.0 / fit.slope : kInf;
  out.length_error = fit.slope < 0.0 ? fit.slope_error / (fit.slope * fit.slope) : kNaN;
  return out;
}

}  // namespace granwave::analysis
