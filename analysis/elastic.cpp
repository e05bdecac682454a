// Elasticity references: periodic layer and strip solved mode by mode, Flamant, Kelvin.
//
// Per Fourier mode k > 0 the Airy function is φ = cos(kx) f(y) with f'''' − 2k² f'' + k⁴ f = 0.
// We work with g = k² f and its scaled derivatives G_m = g^{(m)}/k^m, in which (tension positive,
// 2μ = 1) the mode's fields are
//   σ_xx = G2 cos kx,  σ_yy = −G0 cos kx,  σ_xy = G1 sin kx,
//   k u_x = [(1−ν) G2 + ν G0] sin kx,  k u_y = [(1−ν) G3 − (2−ν) G1] cos kx,
// from ε_xx = (1−ν)σ_xx − νσ_yy = ∂_x u_x and 2ε_xy = σ_xy·2 = ∂_y u_x + ∂_x u_y (plane strain).
// On a sub-layer [y_lo, y_hi] the four solutions are e^{ζ}, ζe^{ζ} (ζ = k(y − y_hi) ≤ 0) and
// e^{−η}, ηe^{−η} (η = k(y − y_lo) ≥ 0): each at most O(1) inside, so nothing overflows and the
// boundary systems stay well conditioned for any k·H (they become block diagonal as k·H → ∞).
#include "analysis/elastic.h"

#include <fftw3.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <limits>
#include <sstream>
#include <string>

#include "core/errors.h"
#include "core/interrupt.h"

namespace granwave::analysis::elastic {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxModes = 50'000'000;

enum Field { kSxx = 0, kSyy, kSxy, kKux, kKuy, kFields };
using Basis = Eigen::Matrix<double, kFields, 4>;

/// Fields (tension positive, scaled as in the header comment) of the four solutions of one
/// sub-layer [y_lo, y_hi] at height y; column order: e^ζ, ζe^ζ, e^{−η}, ηe^{−η}.
Basis basis(double k, double y, double y_lo, double y_hi, double nu) {
  const double zeta = k * (y - y_hi);
  const double eta = k * (y - y_lo);
  const double eu = std::exp(zeta);
  const double el = std::exp(-eta);
  const double g[4][4] = {
      {eu, eu, eu, eu},
      {zeta * eu, (1 + zeta) * eu, (2 + zeta) * eu, (3 + zeta) * eu},
      {el, -el, el, -el},
      {eta * el, (1 - eta) * el, (eta - 2) * el, (3 - eta) * el},
  };
  Basis b;
  for (int j = 0; j < 4; ++j) {
    const double* G = g[j];
    b(kSxx, j) = G[2];
    b(kSyy, j) = -G[0];
    b(kSxy, j) = G[1];
    b(kKux, j) = (1 - nu) * G[2] + nu * G[0];
    b(kKuy, j) = (1 - nu) * G[3] - (2 - nu) * G[1];
  }
  return b;
}

/// The two fields that vanish at a wall.
std::pair<int, int> wall_rows(ElasticProblem::Walls walls) {
  return walls == ElasticProblem::Walls::Rough ? std::pair{kKux, kKuy} : std::pair{kSxy, kKuy};
}

/// Coefficients of one mode for a unit load amplitude (σ_yy jump of −1 in tension-positive
/// terms, i.e. a unit compressive traction). Layer: 4 values; strip: lower then upper, 8 values.
struct ModeSolver {
  const ElasticProblem& p;
  double h0;  // force height above the bottom wall (strip)

  Eigen::Matrix<double, 8, 1> solve(double k) const {
    const auto [w0, w1] = wall_rows(p.walls);
    Eigen::Matrix<double, 8, 1> c = Eigen::Matrix<double, 8, 1>::Zero();
    if (p.kind == ElasticProblem::Kind::Layer) {
      const double H = p.height;
      const Basis top = basis(k, 0.0, -H, 0.0, p.nu);
      const Basis bot = basis(k, -H, -H, 0.0, p.nu);
      Eigen::Matrix4d a;
      a.row(0) = top.row(kSyy);
      a.row(1) = top.row(kSxy);
      a.row(2) = bot.row(w0);
      a.row(3) = bot.row(w1);
      const Eigen::Vector4d rhs(-1.0, 0.0, 0.0, 0.0);  // σ_yy(x, 0) = −Q tension positive
      c.head<4>() = a.partialPivLu().solve(rhs);
      return c;
    }
    const double lo = -h0, hi = p.height - h0;
    const Basis low_bot = basis(k, lo, lo, 0.0, p.nu);
    const Basis low_top = basis(k, 0.0, lo, 0.0, p.nu);
    const Basis up_bot = basis(k, 0.0, 0.0, hi, p.nu);
    const Basis up_top = basis(k, hi, 0.0, hi, p.nu);
    Eigen::Matrix<double, 8, 8> a = Eigen::Matrix<double, 8, 8>::Zero();
    a.block<1, 4>(0, 0) = low_bot.row(w0);
    a.block<1, 4>(1, 0) = low_bot.row(w1);
    a.block<1, 4>(2, 4) = up_top.row(w0);
    a.block<1, 4>(3, 4) = up_top.row(w1);
    const int cont[4] = {kKux, kKuy, kSxy, kSyy};  // continuity of u and σ_xy, jump of σ_yy
    for (int r = 0; r < 4; ++r) {
      a.block<1, 4>(4 + r, 0) = -low_top.row(cont[r]);
      a.block<1, 4>(4 + r, 4) = up_bot.row(cont[r]);
    }
    Eigen::Matrix<double, 8, 1> rhs = Eigen::Matrix<double, 8, 1>::Zero();
    rhs(7) = 1.0;  // σ_yy(0+) − σ_yy(0−) = Q (tension positive) for a downward line load
    return a.partialPivLu().solve(rhs);
  }

  /// Mode fields at depth d for coefficients c (tension positive, scaled).
  Eigen::Matrix<double, kFields, 1> fields(double k, double d,
                                           const Eigen::Matrix<double, 8, 1>& c) const {
    const double y = -d;
    if (p.kind == ElasticProblem::Kind::Layer) return basis(k, y, -p.height, 0.0, p.nu) * c.head<4>();
    if (d >= 0) return basis(k, y, -h0, 0.0, p.nu) * c.head<4>();
    return basis(k, y, 0.0, p.height - h0, p.nu) * c.tail<4>();
  }
};

/// Output field order in the sinks: σxx, σyy, σxy, μu_x, μu_y (cos, cos, sin, sin, cos).
constexpr bool kIsSin[kFields] = {false, false, true, true, false};

/// The exact k = 0 contribution at depth d (compression positive, μu).
std::array<double, kFields> uniform_mode(const ElasticProblem& p, double h0, double d) {
  const double nu = p.nu, L = p.width, H = p.height;
  const double lateral = nu / (1 - nu);                // σ_xx/σ_yy with ε_xx = 0
  const double compliance = (1 - 2 * nu) / (2 * (1 - nu));  // −μ ε_yy / σ_yy (compression +)
  if (p.kind == ElasticProblem::Kind::Layer) {
    const double s = 1.0 / L;
    return {lateral * s, s, 0.0, 0.0, -compliance * s * (H - d)};
  }
  // u_y vanishes at both walls: σ_lo h0 = σ_up (H − h0) with σ_lo + σ_up = 1/L (compression
  // below, tension above), so the share below is (H − h0)/H.
  const double s_lo = (H - h0) / (H * L), s_up = -h0 / (H * L);
  if (d >= 0) return {lateral * s_lo, s_lo, 0.0, 0.0, -compliance * s_lo * (h0 - d)};
  return {lateral * s_up, s_up, 0.0, 0.0, -compliance * s_lo * h0 + compliance * s_up * d};
}

/// Is x a uniform grid x0 + j h whose step divides the period? Returns N = L/h, or 0.
long uniform_period_points(const std::vector<double>& x, double width) {
  if (x.size() < 2) return 0;
  const double h = x[1] - x[0];
  if (!(h > 0)) return 0;
  const double tol = 1e-10 * width;
  for (std::size_t j = 0; j < x.size(); ++j)
    if (std::abs(x[j] - (x[0] + double(j) * h)) > tol) return 0;
  const double n = width / h;
  const double nr = std::round(n);
  if (nr < 1 || std::abs(n - nr) > 1e-9 * nr || nr > 1e9) return 0;
  return long(nr);
}

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

void ElasticProblem::validate() const {
  auto fail = [](const std::string& what) { throw InputError("elastic: " + what); };
  if (!(std::isfinite(height) && height > 0)) fail("height must be > 0 (got " + num(height) + ")");
  if (!(std::isfinite(width) && width > 0)) fail("width must be > 0 (got " + num(width) + ")");
  if (!(nu > -1 && nu < 0.5)) fail("Poisson ratio must satisfy -1 < nu < 0.5 (got " + num(nu) + ")");
  if (!(std::isfinite(load_width) && load_width >= 0))
    fail("load width must be >= 0, 0 for a point force (got " + num(load_width) + ")");
  if (modes < 0 || modes > kMaxModes)
    fail("modes must be in [0, " + std::to_string(kMaxModes) + "] (got " + std::to_string(modes) + ")");
  if (kind == Kind::Strip && force_height >= 0 && !(force_height > 0 && force_height < height))
    fail("force height must lie strictly between the walls, 0 < h < " + num(height) + " (got " +
         num(force_height) + ")");
}

double ElasticProblem::resolved_force_height() const {
  if (kind == Kind::Layer) return height;
  return force_height < 0 ? 0.5 * height : force_height;
}

double ElasticProblem::min_depth() const {
  return kind == Kind::Layer ? 0.0 : -(height - resolved_force_height());
}

double ElasticProblem::max_depth() const { return resolved_force_height(); }

int ElasticProblem::resolved_modes(const std::vector<double>& depths) const {
  if (modes > 0) return modes;
  // A mode carries the load's exp(−k²s²/2) and decays as exp(−k|d|) away from the load plane:
  // stop where the larger of the two is below 1e-17. A point force (s = 0) has every mode at full
  // strength: only the depth makes the series converge, and on the load plane it diverges.
  double k_cut = load_width > 0 ? 9.0 / load_width : std::numeric_limits<double>::infinity();
  double gap = std::numeric_limits<double>::infinity();
  for (double d : depths) gap = std::min(gap, std::abs(d));
  if (gap > 0) k_cut = std::min(k_cut, 40.0 / gap);
  if (!std::isfinite(k_cut))
    throw InputError("elastic: a point force (load width 0) has no finite stress at depth 0, the plane of the "
                     "force; give depths away from it, or a load width > 0, or the modes explicitly");
  const double m = std::ceil(k_cut * width / (2 * kPi));
  if (m > kMaxModes)
    throw InputError("elastic: the automatic mode count " + num(m) + " exceeds " +
                     std::to_string(kMaxModes) + "; widen the load or set the modes explicitly");
  return std::max(1, int(m));
}

std::vector<double> StressProfile::row(const std::vector<double>& field, std::size_t i) const {
  return {field.begin() + long(i * x.size()), field.begin() + long((i + 1) * x.size())};
}

StressProfile solve(const ElasticProblem& problem, const std::vector<double>& x,
                    const std::vector<double>& depths) {
  problem.validate();
  const double dmin = problem.min_depth(), dmax = problem.max_depth();
  const double tol = 1e-12 * problem.height;
  for (double d : depths)
    if (!(d >= dmin - tol && d <= dmax + tol))
      throw InputError("elastic: depth " + num(d) + " lies outside the body [" + num(dmin) + ", " +
                       num(dmax) + "]");

  const double L = problem.width, h0 = problem.resolved_force_height(), s = problem.load_width;
  const int M = problem.resolved_modes(depths);
  const std::size_t nx = x.size(), nd = depths.size();
  std::vector<double> dclamp(depths);
  for (double& d : dclamp) d = std::clamp(d, dmin, dmax);

  StressProfile out;
  out.x = x;
  out.depth = depths;
  out.modes = M;
  std::vector<double>* dest[kFields] = {&out.sigma_xx, &out.sigma_yy, &out.sigma_xy, &out.mu_ux,
                                        &out.mu_uy};
  for (auto* f : dest) f->assign(nx * nd, 0.0);
  if (nx == 0 || nd == 0) return out;

  const ModeSolver solver{problem, h0};
  // amp(f, i) of mode n in output units: compression positive stresses, μu = (k u)/(2k).
  auto mode_amplitudes = [&](int n, Eigen::Matrix<double, kFields, Eigen::Dynamic>& amp) {
    const double k = 2 * kPi * n / L;
    const double q = (2.0 / L) * std::exp(-0.5 * k * k * s * s);  // Gaussian's Fourier coefficient
    const auto c = solver.solve(k);
    for (std::size_t i = 0; i < nd; ++i) {
      const auto f = solver.fields(k, dclamp[i], c);
      amp(kSxx, long(i)) = -q * f(kSxx);
      amp(kSyy, long(i)) = -q * f(kSyy);
      amp(kSxy, long(i)) = -q * f(kSxy);
      amp(kKux, long(i)) = q * f(kKux) / (2 * k);
      amp(kKuy, long(i)) = q * f(kKuy) / (2 * k);
    }
  };
  Eigen::Matrix<double, kFields, Eigen::Dynamic> amp(kFields, long(nd));

  const long N = uniform_period_points(x, L);
  if (N > 0) {
    // Fold every mode n (and its conjugate −n) into the bins of an N-point periodic grid
    // starting at x0; FFTW's c2r then sums the series exactly at the grid points.
    const long nh = N / 2 + 1;
    const double x0 = x[0];
    std::vector<std::complex<double>> spec(std::size_t(kFields) * nd * std::size_t(nh));
    auto bin = [&](int f, std::size_t i, long b) -> std::complex<double>& {
      return spec[(std::size_t(f) * nd + i) * std::size_t(nh) + std::size_t(b)];
    };
    for (int n = 1; n <= M; ++n) {
      throw_if_interrupted();  // up to kMaxModes modes over a grid of up to 1e7 points
      mode_amplitudes(n, amp);
      const double turns = std::fmod(double(n) * (x0 / L), 1.0);
      const std::complex<double> phase = std::polar(1.0, 2 * kPi * turns);  // e^{i k x0}
      const long b = long(n % N), bneg = (N - b) % N;
      for (int f = 0; f < kFields; ++f)
        for (std::size_t i = 0; i < nd; ++i) {
          // A cos(kx) + B sin(kx) = Re[(A − iB) e^{ikx}]; the pair ±n contributes c/2 + c*/2.
          const double a = amp(f, long(i));
          const std::complex<double> cn =
              0.5 * (kIsSin[f] ? std::complex<double>(0, -a) : std::complex<double>(a, 0)) * phase;
          if (b <= N / 2) bin(f, i, b) += cn;
          if (bneg <= N / 2) bin(f, i, bneg) += std::conj(cn);
        }
    }
    for (std::size_t i = 0; i < nd; ++i) {
      const auto u = uniform_mode(problem, h0, dclamp[i]);
      for (int f = 0; f < kFields; ++f) bin(f, i, 0) += u[std::size_t(f)];
    }
    auto* in = static_cast<fftw_complex*>(fftw_malloc(sizeof(fftw_complex) * std::size_t(nh)));
    auto* res = static_cast<double*>(fftw_malloc(sizeof(double) * std::size_t(N)));
    fftw_plan plan = fftw_plan_dft_c2r_1d(int(N), in, res, FFTW_ESTIMATE);
    const double h = L / double(N);
    for (int f = 0; f < kFields; ++f)
      for (std::size_t i = 0; i < nd; ++i) {
        if (interrupt_requested()) break;  // thrown below, once FFTW's buffers are freed
        for (long b = 0; b < nh; ++b) {
          in[b][0] = bin(f, i, b).real();
          in[b][1] = bin(f, i, b).imag();
        }
        fftw_execute(plan);  // res_j = Σ_b F_b e^{2πi b j/N} over the Hermitian spectrum
        for (std::size_t j = 0; j < nx; ++j) {
          long g = long(std::llround((x[j] - x0) / h)) % N;
          if (g < 0) g += N;
          (*dest[f])[out.index(i, j)] = res[g];
        }
      }
    fftw_destroy_plan(plan);
    fftw_free(in);
    fftw_free(res);
    throw_if_interrupted();
  } else {
    // Any other set of points: direct summation, trigonometric values shared by all depths.
    for (int n = 1; n <= M; ++n) {
      throw_if_interrupted();
      mode_amplitudes(n, amp);
      const double k = 2 * kPi * n / L;
      for (std::size_t j = 0; j < nx; ++j) {
        const double cs = std::cos(k * x[j]), sn = std::sin(k * x[j]);
        for (int f = 0; f < kFields; ++f) {
          const double t = kIsSin[f] ? sn : cs;
          for (std::size_t i = 0; i < nd; ++i) (*dest[f])[out.index(i, j)] += amp(f, long(i)) * t;
        }
      }
    }
    for (std::size_t i = 0; i < nd; ++i) {
      const auto u = uniform_mode(problem, h0, dclamp[i]);
      for (int f = 0; f < kFields; ++f)
        for (std::size_t j = 0; j < nx; ++j) (*dest[f])[out.index(i, j)] += u[std::size_t(f)];
    }
  }
  for (auto* f : dest)
    for (double v : *f)
      if (!std::isfinite(v)) throw NumericalError("elastic: non-finite value in the mode sum");
  return out;
}

std::vector<double> grid(double width, double step) {
  if (!(width > 0 && step > 0)) throw InputError("elastic: grid width and step must be > 0");
  const long n = long(std::floor(width / step + 1e-9));
  std::vector<double> x(std::size_t(n + 1));
  for (long j = 0; j <= n; ++j) x[std::size_t(j)] = -0.5 * width + double(j) * step;
  return x;
}

double fwhm(const std::vector<double>& x, const std::vector<double>& profile) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (x.size() != profile.size() || x.size() < 3) return nan;
  const auto peak = std::max_element(profile.begin(), profile.end());
  const std::size_t m = std::size_t(peak - profile.begin());
  const double half = 0.5 * *peak;
  if (!(*peak > 0)) return nan;
  auto cross = [&](std::size_t a, std::size_t b) {  // profile[a] > half ≥ profile[b]
    return x[a] + (half - profile[a]) / (profile[b] - profile[a]) * (x[b] - x[a]);
  };
  double left = nan, right = nan;
  for (std::size_t j = m; j-- > 0;)
    if (profile[j] <= half) {
      left = cross(j + 1, j);
      break;
    }
  for (std::size_t j = m + 1; j < x.size(); ++j)
    if (profile[j] <= half) {
      right = cross(j - 1, j);
      break;
    }
  return right - left;
}

Stress flamant(double x, double depth, double f) {
  const double d = depth;
  if (!(d > 0)) return {std::nan(""), std::nan(""), std::nan("")};
  const double r2 = x * x + d * d;
  const double c = 2 * f / (kPi * r2 * r2);
  return {c * x * x * d, c * d * d * d, -c * x * d * d};
}

Stress kelvin(double x, double depth, double nu, double f) {
  const double r = std::hypot(x, depth);
  const double nx = x / r, ny = -depth / r;  // unit vector from the force to the point
  const double py = -f;                      // P = (0, −f)
  const double pn = py * ny;
  const double a = 1 - 2 * nu;
  const double c = 1.0 / (4 * kPi * (1 - nu) * r);  // compression positive: σ^C = −σ^T
  return {c * (-a * pn + 2 * pn * nx * nx), c * (a * (2 * py * ny - pn) + 2 * pn * ny * ny),
          c * (a * py * nx + 2 * pn * nx * ny)};
}

}  // namespace granwave::analysis::elastic
