#include "analysis/profile_fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

#include "core/errors.h"

namespace granwave::analysis {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kPi = 3.14159265358979323846;
constexpr double kInvSqrt2Pi = 0.39894228040143267794;
constexpr double kFwhmPerSigma = 2.35482004503094938202;  // 2√(2 ln 2)
const double kNan = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();


double trapezoid(const std::vector<double>& x, const std::vector<double>& v) {
  double s = 0.0;
  for (std::size_t i = 0; i + 1 < x.size(); ++i) s += 0.5 * (v[i] + v[i + 1]) * (x[i + 1] - x[i]);
  return s;
}

double median(std::vector<double> v) {
  if (v.empty()) return kNan;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// All points of one or several profiles, concatenated.
struct Points {
  std::vector<double> x;    // [l]
  std::vector<double> ay;   // [l] |y| of the point's row
  std::vector<int> row;     // index of the profile
  VectorXd data;            // [1]
  VectorXd weight;          // 1/error, or 1
  bool weighted = false;
};

void check_profile(const Profile& p, std::size_t k) {
  const std::string what = "profile " + std::to_string(k);
  check_samples(p.x, p.value, what.c_str());
  if (!std::isfinite(p.y) || p.y == 0.0) {
    throw InputError(what + ": the models need a finite height y != 0, got " + std::to_string(p.y));
  }
  for (double v : p.value) {
    if (!std::isfinite(v)) throw InputError(what + ": non-finite value");
  }
  if (!p.error.empty()) {
    if (p.error.size() != p.value.size()) throw InputError(what + ": error size != value size");
    for (double e : p.error) {
      if (!(e > 0) || !std::isfinite(e)) throw InputError(what + ": errors must be positive");
    }
  }
}

Points gather(const std::vector<Profile>& profiles) {
  if (profiles.empty()) throw InputError("fit: no profile");
  Points pts;
  std::size_t n = 0;
  for (std::size_t k = 0; k < profiles.size(); ++k) {
    check_profile(profiles[k], k);
    n += profiles[k].x.size();
  }
  pts.weighted = !profiles.front().error.empty();
  for (const Profile& p : profiles) {
    if (p.error.empty() == pts.weighted) {
      throw InputError("fit: either every profile has errors or none has");
    }
  }
  pts.data.resize(static_cast<Eigen::Index>(n));
  pts.weight.resize(static_cast<Eigen::Index>(n));
  Eigen::Index i = 0;
  for (std::size_t k = 0; k < profiles.size(); ++k) {
    const Profile& p = profiles[k];
    for (std::size_t j = 0; j < p.x.size(); ++j, ++i) {
      pts.x.push_back(p.x[j]);
      pts.ay.push_back(std::abs(p.y));
      pts.row.push_back(static_cast<int>(k));
      pts.data[i] = p.value[j];
      pts.weight[i] = pts.weighted ? 1.0 / p.error[j] : 1.0;
    }
  }
  return pts;
}

/// A model over all points: full parameter vector → values and Jacobian (unweighted).
struct Problem {
  const Points* pts = nullptr;
  Model model = Model::elastic;
  std::vector<std::string> names;  // full parameter names
  int amplitude_index = -1;
  std::function<void(const VectorXd&, VectorXd&, MatrixXd&)> eval;
  std::function<bool(const VectorXd&)> valid;
};

struct Outcome {
  VectorXd full;
  double cost = kInf;  // Σ weighted residual²
  int iterations = 0;
  bool converged = false;
};

/// Levenberg–Marquardt (Marquardt's diagonal scaling) over the free entries of the parameters.
Outcome levenberg_marquardt(const Problem& pb, VectorXd full, const std::vector<int>& free,
                            int max_iterations) {
  const Points& pts = *pb.pts;
  const Eigen::Index n = pts.data.size();
  const auto nf = static_cast<Eigen::Index>(free.size());
  VectorXd model(n);
  MatrixXd jac_full(n, static_cast<Eigen::Index>(pb.names.size()));
  auto evaluate = [&](const VectorXd& p, VectorXd& r, MatrixXd& j) {
    if (!pb.valid(p)) return false;
    pb.eval(p, model, jac_full);
    r = (model - pts.data).cwiseProduct(pts.weight);
    j.resize(n, nf);
    for (Eigen::Index c = 0; c < nf; ++c) {
      j.col(c) = jac_full.col(free[static_cast<std::size_t>(c)]).cwiseProduct(pts.weight);
    }
    return r.allFinite() && j.allFinite();
  };
  Outcome out;
  VectorXd r, r_try;
  MatrixXd j, j_try;
  if (!evaluate(full, r, j)) return out;  // invalid start: cost stays +inf
  double cost = r.squaredNorm();
  out.full = full;
  out.cost = cost;
  if (nf == 0) {
    out.converged = true;
    return out;
  }
  double lambda = 1e-3;
  for (int it = 1; it <= max_iterations; ++it) {
    out.iterations = it;
    const MatrixXd a = j.transpose() * j;
    const VectorXd g = j.transpose() * r;
    VectorXd diag = a.diagonal();
    const double floor = 1e-12 * std::max(diag.maxCoeff(), 1e-300);
    for (Eigen::Index c = 0; c < nf; ++c) diag[c] = std::max(diag[c], floor);
    bool accepted = false;
    while (lambda < 1e16) {
      MatrixXd m = a;
      m.diagonal() += lambda * diag;
      const VectorXd step = m.ldlt().solve(-g);
      VectorXd trial = full;
      for (Eigen::Index c = 0; c < nf; ++c) trial[free[static_cast<std::size_t>(c)]] += step[c];
      if (step.allFinite() && evaluate(trial, r_try, j_try) && r_try.squaredNorm() < cost) {
        const double new_cost = r_try.squaredNorm();
        const double drop = cost - new_cost;
        double scale = 0.0;
        for (Eigen::Index c = 0; c < nf; ++c) {
          scale = std::max(scale, std::abs(full[free[static_cast<std::size_t>(c)]]));
        }
        const bool tiny = drop <= 1e-13 * cost || step.lpNorm<Eigen::Infinity>() <= 1e-13 * scale;
        full = trial;
        r.swap(r_try);
        j.swap(j_try);
        cost = new_cost;
        lambda = std::max(lambda / 3.0, 1e-12);
        accepted = true;
        if (tiny) {
          out.full = full;
          out.cost = cost;
          out.converged = true;
          return out;
        }
        break;
      }
      lambda *= 4.0;
    }
    if (!accepted) {  // no downhill step at any damping: a minimum to round-off
      out.converged = true;
      break;
    }
  }
  out.full = full;
  out.cost = cost;
  return out;
}

/// Statistics and standard errors at the solution.
FitResult finish(const Problem& pb, const Outcome& o, const std::vector<int>& free) {
  const Points& pts = *pb.pts;
  const Eigen::Index n = pts.data.size();
  FitResult res;
  res.model = pb.model;
  res.n_points = static_cast<int>(n);
  res.n_params = static_cast<int>(free.size());
  res.dof = res.n_points - res.n_params;
  res.iterations = o.iterations;
  res.converged = o.converged;
  if (!std::isfinite(o.cost)) return res;
  VectorXd model(n);
  MatrixXd jac_full(n, static_cast<Eigen::Index>(pb.names.size()));
  pb.eval(o.full, model, jac_full);
  const VectorXd raw = model - pts.data;
  res.rms = std::sqrt(raw.squaredNorm() / static_cast<double>(n));
  res.chi2 = raw.cwiseProduct(pts.weight).squaredNorm();
  res.reduced_chi2 = res.dof > 0 ? res.chi2 / res.dof : kNan;
  if (pb.amplitude_index >= 0) res.amplitude = o.full[pb.amplitude_index];
  const auto nf = static_cast<Eigen::Index>(free.size());
  if (nf == 0) return res;
  MatrixXd j(n, nf);
  for (Eigen::Index c = 0; c < nf; ++c) {
    j.col(c) = jac_full.col(free[static_cast<std::size_t>(c)]).cwiseProduct(pts.weight);
  }
  // Pseudo-inverse of JᵀWJ: a direction the data do not constrain (e.g. c at c = 0, where the
  // model is flat in c) gives an infinite error on the parameters it involves, not garbage.
  Eigen::SelfAdjointEigenSolver<MatrixXd> eig(j.transpose() * j);
  const VectorXd ev = eig.eigenvalues();
  const MatrixXd& vec = eig.eigenvectors();
  const double tol = 1e-12 * std::max(ev.cwiseAbs().maxCoeff(), 1e-300);
  const double scale = pts.weighted ? 1.0 : (res.dof > 0 ? res.chi2 / res.dof : kNan);
  MatrixXd cov = MatrixXd::Zero(nf, nf);
  for (Eigen::Index k = 0; k < nf; ++k)
    if (ev[k] > tol) cov += vec.col(k) * vec.col(k).transpose() / ev[k];
  res.covariance.resize(static_cast<std::size_t>(nf * nf));
  for (Eigen::Index a = 0; a < nf; ++a)
    for (Eigen::Index b = 0; b < nf; ++b) res.covariance[static_cast<std::size_t>(a * nf + b)] = cov(a, b) * scale;
  for (Eigen::Index c = 0; c < nf; ++c) {
    double var = 0.0;
    for (Eigen::Index k = 0; k < nf; ++k) {
      const double v = vec(c, k);
      if (ev[k] > tol) {
        var += v * v / ev[k];
      } else if (std::abs(v) > 1e-8) {
        var = kInf;
        break;
      }
    }
    const int p = free[static_cast<std::size_t>(c)];
    res.names.push_back(pb.names[static_cast<std::size_t>(p)]);
    res.params.push_back(o.full[p]);
    res.std_errors.push_back(std::sqrt(var * scale));
  }
  return res;
}

/// Free parameter indices: all but the amplitude when it is fixed.
std::vector<int> free_indices(const Problem& pb, const FitOptions& opt) {
  std::vector<int> f;
  for (int i = 0; i < static_cast<int>(pb.names.size()); ++i) {
    if (i == pb.amplitude_index && !opt.fit_amplitude) continue;
    f.push_back(i);
  }
  return f;
}

/// Runs LM from every start and keeps the lowest cost.
FitResult best_of(const Problem& pb, const std::vector<VectorXd>& starts, const FitOptions& opt) {
  if (opt.max_iterations < 1) throw InputError("fit: max_iterations must be >= 1");
  if (!opt.fit_amplitude && !std::isfinite(opt.amplitude)) {
    throw InputError("fit: fixed amplitude must be finite");
  }
  const std::vector<int> free = free_indices(pb, opt);
  Outcome best;
  for (VectorXd s : starts) {
    if (!opt.fit_amplitude) s[pb.amplitude_index] = opt.amplitude;
    Outcome o = levenberg_marquardt(pb, s, free, opt.max_iterations);
    if (o.cost < best.cost) best = o;
  }
  if (!std::isfinite(best.cost)) throw NumericalError("fit: no valid starting point");
  return finish(pb, best, free);
}

// --- models ------------------------------------------------------------------------------------

Problem parabolic_problem(const Points& pts) {
  Problem pb;
  pb.pts = &pts;
  pb.model = Model::parabolic;
  pb.names = {"D", "amplitude"};
  pb.amplitude_index = 1;
  pb.valid = [](const VectorXd& p) { return p[0] > 0 && std::isfinite(p[0]); };
  pb.eval = [&pts](const VectorXd& p, VectorXd& m, MatrixXd& j) {
    const double d = p[0], a = p[1];
    for (Eigen::Index i = 0; i < m.size(); ++i) {
      const double x = pts.x[static_cast<std::size_t>(i)];
      const double ay = pts.ay[static_cast<std::size_t>(i)];
      const double s2 = 2.0 * d * ay;
      const double g = kInvSqrt2Pi / std::sqrt(s2) * std::exp(-x * x / (2.0 * s2));
      m[i] = a * g;
      // ∂/∂D through s² = 2 D |y|: ∂g/∂(s²) = g (x²/(2 s⁴) − 1/(2 s²)).
      j(i, 0) = a * g * (x * x / (2.0 * s2 * s2) - 0.5 / s2) * 2.0 * ay;
      j(i, 1) = g;
    }
  };
  return pb;
}

Problem hyperbolic_problem(const Points& pts) {
  Problem pb;
  pb.pts = &pts;
  pb.model = Model::hyperbolic;
  pb.names = {"c", "w", "amplitude"};
  pb.amplitude_index = 2;
  pb.valid = [](const VectorXd& p) { return p[1] > 0 && std::isfinite(p[0]) && std::isfinite(p[1]); };
  pb.eval = [&pts](const VectorXd& p, VectorXd& m, MatrixXd& j) {
    const double c = p[0], w = p[1], a = p[2];
    for (Eigen::Index i = 0; i < m.size(); ++i) {
      const double x = pts.x[static_cast<std::size_t>(i)];
      const double ay = pts.ay[static_cast<std::size_t>(i)];
      const double u1 = x - c * ay, u2 = x + c * ay;
      const double g1 = kInvSqrt2Pi / w * std::exp(-u1 * u1 / (2.0 * w * w));
      const double g2 = kInvSqrt2Pi / w * std::exp(-u2 * u2 / (2.0 * w * w));
      m[i] = 0.5 * a * (g1 + g2);
      // ∂g(u)/∂u = −u g / w², and u1, u2 move by ∓|y| with c.
      j(i, 0) = 0.5 * a * ay * (u1 * g1 - u2 * g2) / (w * w);
      j(i, 1) = 0.5 * a * (g1 * (u1 * u1 / (w * w * w) - 1.0 / w) +
                           g2 * (u2 * u2 / (w * w * w) - 1.0 / w));
      j(i, 2) = 0.5 * (g1 + g2);
    }
  };
  return pb;
}

Problem elastic_problem(const Points& pts, const VectorXd& ref) {
  Problem pb;
  pb.pts = &pts;
  pb.model = Model::elastic;
  pb.names = {"amplitude"};
  pb.amplitude_index = 0;
  pb.valid = [](const VectorXd& p) { return std::isfinite(p[0]); };
  pb.eval = [ref](const VectorXd& p, VectorXd& m, MatrixXd& j) {
    m = p[0] * ref;
    j.col(0) = ref;
  };
  return pb;
}

// The width model (fit_width): Pearson VII with its periodic images.
constexpr int kImages = 4;
constexpr double kMinExponent = 1.0, kMaxExponent = 40.0;

/// c_m = Γ(m)/(√π Γ(m − ½)), the normalisation of (1 + u²)^−m.
double pearson_norm(double m) { return std::exp(std::lgamma(m) - std::lgamma(m - 0.5)) / std::sqrt(kPi); }

/// ψ(x) = d ln Γ/dx for x > 0: the recurrence ψ(x) = ψ(x + 1) − 1/x up to x ≥ 6, then the
/// asymptotic series (error < 1e-12 there).
double digamma(double x) {
  double shift = 0.0;
  for (; x < 6.0; x += 1.0) shift -= 1.0 / x;
  const double r = 1.0 / x, r2 = r * r;
  return shift + std::log(x) - 0.5 * r - r2 * (1.0 / 12 - r2 * (1.0 / 120 - r2 * (1.0 / 252 - r2 / 240)));
}

/// Σ_n (1 + ((x + nL)/b)²)^−m and its derivatives in b and m (L = 0: the n = 0 term only).
void pearson_sum(double x, double b, double m, double period, double& value, double& d_b, double& d_m) {
  value = d_b = d_m = 0.0;
  const int images = period > 0 ? kImages : 0;
  for (int n = -images; n <= images; ++n) {
    const double u = (x + n * period) / b, q = 1.0 + u * u, lq = std::log1p(u * u);
    const double t = std::exp(-m * lq);
    value += t;
    d_b += 2.0 * m * t * u * u / (q * b);  // ∂/∂b of q^−m, q = 1 + x²/b²
    d_m -= t * lq;
  }
}

Problem width_problem(const Points& pts, double period) {
  Problem pb;
  pb.pts = &pts;
  pb.model = Model::width;
  pb.names = {"amplitude", "b", "m"};
  pb.amplitude_index = 0;
  pb.valid = [](const VectorXd& p) {
    return std::isfinite(p[0]) && p[1] > 0 && std::isfinite(p[1]) && p[2] >= kMinExponent && p[2] <= kMaxExponent;
  };
  pb.eval = [&pts, period](const VectorXd& p, VectorXd& model, MatrixXd& j) {
    const double a = p[0], b = p[1], m = p[2];
    const double c = pearson_norm(m), dlc = digamma(m) - digamma(m - 0.5);  // d ln c_m / dm
    for (Eigen::Index i = 0; i < model.size(); ++i) {
      const double x = pts.x[static_cast<std::size_t>(i)];
      double s, ds, dm;
      pearson_sum(x, b, m, period, s, ds, dm);
      model[i] = a * c / b * s;
      j(i, 0) = c / b * s;
      j(i, 1) = a * c * (ds / b - s / (b * b));
      j(i, 2) = a * c / b * (dlc * s + dm);
    }
  };
  return pb;
}

/// Rough shape of one profile, for starting points.
struct Shape {
  double area = 0;       // [f] signed ∫ v dx
  double sign = 1;       // sign of the area
  double s_fwhm = kNan;  // [l] FWHM / 2.3548 of the main peak of sign·v
  double s_moment = 0;   // [l] √(second moment) of sign·v
  double dx = 1;         // [l] mean spacing
  double ay = 1;         // [l] |y|
  std::vector<Peak> peaks;
};

Shape shape_of(const Profile& p) {
  Shape s;
  s.ay = std::abs(p.y);
  s.area = trapezoid(p.x, p.value);
  s.sign = s.area < 0 ? -1.0 : 1.0;
  std::vector<double> pos(p.value), x2(p.value);
  for (std::size_t i = 0; i < pos.size(); ++i) {
    pos[i] *= s.sign;
    x2[i] = pos[i] * p.x[i] * p.x[i];
  }
  s.dx = (p.x.back() - p.x.front()) / static_cast<double>(p.x.size() - 1);
  const Fwhm fw = fwhm(p.x, pos);
  if (fw.bounded) s.s_fwhm = fw.width / kFwhmPerSigma;
  const double area = trapezoid(p.x, pos);
  const double m2 = area > 0 ? trapezoid(p.x, x2) / area : 0.0;
  s.s_moment = m2 > s.dx * s.dx ? std::sqrt(m2) : 0.25 * (p.x.back() - p.x.front());
  s.peaks = find_peaks(p.x, pos, 0.2);
  return s;
}

double start_amplitude(const Shape& s, const Profile& p) {
  if (std::abs(s.area) > 0) return s.area;
  return s.sign * (*std::max_element(p.value.begin(), p.value.end())) * s.dx;
}

std::vector<VectorXd> hyperbolic_starts(const Shape& s, double a0) {
  std::vector<VectorXd> starts;
  auto add = [&](double c, double w) {
    if (std::isfinite(c) && std::isfinite(w) && w > 0) {
      VectorXd p(3);
      p << c, w, a0;
      starts.push_back(p);
    }
  };
  if (s.peaks.size() >= 2) {  // the two most prominent peaks
    std::vector<Peak> pk = s.peaks;
    std::sort(pk.begin(), pk.end(),
              [](const Peak& a, const Peak& b) { return a.prominence > b.prominence; });
    const double sep = std::abs(pk[1].x - pk[0].x);
    const double w = (std::isfinite(s.s_fwhm) && s.s_fwhm < 0.5 * sep) ? s.s_fwhm : 0.25 * sep;
    add(0.5 * sep / s.ay, std::max(w, 0.5 * s.dx));
  }
  const double sm = s.s_moment;
  for (double k : {0.3, 0.8, 1.3}) {
    const double cy = k * sm;
    add(cy / s.ay, std::sqrt(std::max(sm * sm - cy * cy, 0.09 * sm * sm)));
  }
  return starts;
}

FitResult fit_hyperbolic_points(const Points& pts, const std::vector<VectorXd>& starts,
                                const FitOptions& opt) {
  FitResult r = best_of(hyperbolic_problem(pts), starts, opt);
  if (!r.params.empty()) r.params[0] = std::abs(r.params[0]);  // the model is even in c
  return r;
}

Model pick(const std::vector<const FitResult*>& fits) {
  Model best = fits.front()->model;
  double score = kInf;
  for (const FitResult* f : fits) {
    if (std::isfinite(f->reduced_chi2) && f->reduced_chi2 < score) {
      score = f->reduced_chi2;
      best = f->model;
    }
  }
  return best;
}

}  // namespace

const char* to_string(Model model) {
  switch (model) {
    case Model::parabolic: return "parabolic";
    case Model::hyperbolic: return "hyperbolic";
    case Model::elastic: return "elastic";
    case Model::width: return "width";
  }
  return "?";
}

double FitResult::param(const std::string& name) const {
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return params[i];
  }
  throw InputError(std::string("fit (") + to_string(model) + "): no fitted parameter " + name);
}

double FitResult::error(const std::string& name) const {
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return std_errors[i];
  }
  throw InputError(std::string("fit (") + to_string(model) + "): no fitted parameter " + name);
}

std::vector<double> parabolic_profile(const std::vector<double>& x, double y, double diffusion,
                                      double amplitude) {
  const double s2 = 2.0 * diffusion * std::abs(y);
  std::vector<double> v(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    v[i] = amplitude * kInvSqrt2Pi / std::sqrt(s2) * std::exp(-x[i] * x[i] / (2.0 * s2));
  }
  return v;
}

std::vector<double> hyperbolic_profile(const std::vector<double>& x, double y, double c, double w,
                                       double amplitude) {
  const double ay = std::abs(y);
  std::vector<double> v(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double u1 = x[i] - c * ay, u2 = x[i] + c * ay;
    v[i] = 0.5 * amplitude * kInvSqrt2Pi / w *
           (std::exp(-u1 * u1 / (2.0 * w * w)) + std::exp(-u2 * u2 / (2.0 * w * w)));
  }
  return v;
}

std::vector<double> flamant_profile(const std::vector<double>& x, double y, double amplitude) {
  const double ay = std::abs(y);
  std::vector<double> v(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double q = 1.0 + (x[i] / ay) * (x[i] / ay);
    v[i] = 2.0 / kPi * amplitude / ay / (q * q);
  }
  return v;
}

FitResult fit_parabolic(const Profile& profile, const FitOptions& options) {
  return fit_parabolic_joint({profile}, options);
}

FitResult fit_hyperbolic(const Profile& profile, const FitOptions& options) {
  const Points pts = gather({profile});
  const Shape s = shape_of(profile);
  return fit_hyperbolic_points(pts, hyperbolic_starts(s, start_amplitude(s, profile)), options);
}

FitResult fit_elastic(const Profile& profile, const std::vector<double>& reference,
                      const FitOptions& options) {
  return fit_elastic_joint({profile}, {reference}, options);
}

FitResult fit_parabolic_joint(const std::vector<Profile>& profiles, const FitOptions& options) {
  const Points pts = gather(profiles);
  std::vector<double> d_fwhm, d_moment, amps;
  for (const Profile& p : profiles) {
    const Shape s = shape_of(p);
    if (std::isfinite(s.s_fwhm)) d_fwhm.push_back(s.s_fwhm * s.s_fwhm / (2.0 * s.ay));
    d_moment.push_back(s.s_moment * s.s_moment / (2.0 * s.ay));
    amps.push_back(start_amplitude(s, p));
  }
  const double a0 = median(amps);
  std::vector<VectorXd> starts;
  for (double d : {median(d_fwhm), median(d_moment)}) {
    if (std::isfinite(d) && d > 0) {
      VectorXd p(2);
      p << d, a0;
      starts.push_back(p);
    }
  }
  return best_of(parabolic_problem(pts), starts, options);
}

FitResult fit_hyperbolic_joint(const std::vector<Profile>& profiles, const FitOptions& options) {
  const Points pts = gather(profiles);
  std::vector<double> cs, ws, amps, s_over_y, s_fw;
  for (const Profile& p : profiles) {
    const Shape s = shape_of(p);
    const double a0 = start_amplitude(s, p);
    amps.push_back(a0);
    s_over_y.push_back(s.s_moment / s.ay);
    if (std::isfinite(s.s_fwhm)) s_fw.push_back(s.s_fwhm);
    const FitResult one = fit_hyperbolic_points(gather({p}), hyperbolic_starts(s, a0), options);
    if (std::isfinite(one.chi2)) {
      cs.push_back(std::abs(one.params.at(0)));
      ws.push_back(one.params.at(1));
    }
  }
  const double a0 = median(amps);
  std::vector<VectorXd> starts;
  auto add = [&](double c, double w) {
    if (std::isfinite(c) && std::isfinite(w) && w > 0) {
      VectorXd p(3);
      p << c, w, a0;
      starts.push_back(p);
    }
  };
  add(median(cs), median(ws));
  add(0.5 * median(s_over_y), s_fw.empty() ? median(ws) : median(s_fw));
  return fit_hyperbolic_points(pts, starts, options);
}

FitResult fit_elastic_joint(const std::vector<Profile>& profiles,
                            const std::vector<std::vector<double>>& references,
                            const FitOptions& options) {
  const Points pts = gather(profiles);
  if (references.size() != profiles.size()) {
    throw InputError("elastic fit: need one reference profile per profile");
  }
  VectorXd ref(pts.data.size());
  Eigen::Index i = 0;
  for (std::size_t k = 0; k < profiles.size(); ++k) {
    if (references[k].size() != profiles[k].x.size()) {
      throw InputError("elastic fit: reference " + std::to_string(k) + " has the wrong size");
    }
    for (double r : references[k]) {
      if (!std::isfinite(r)) throw InputError("elastic fit: non-finite reference value");
      ref[i++] = r;
    }
  }
  // Linear in the amplitude: start from the weighted least-squares solution itself.
  const VectorXd rw = ref.cwiseProduct(pts.weight);
  const double den = rw.squaredNorm();
  VectorXd start(1);
  start << (den > 0 ? rw.dot(pts.data.cwiseProduct(pts.weight)) / den : 1.0);
  return best_of(elastic_problem(pts, ref), {start}, options);
}

double width_model(double x, double amplitude, double b, double m, double period) {
  double s, unused, unused_m;
  pearson_sum(x, b, m, period, s, unused, unused_m);
  return amplitude * pearson_norm(m) / b * s;
}

namespace {

/// Half width at half maximum of the fitted curve (symmetric about 0): the x in (0, L/2) where it
/// falls to half its value at 0, by bisection; NaN if it stays above half up to L/2.
double half_width(double a, double b, double m, double period) {
  const double half = 0.5 * width_model(0.0, a, b, m, period);
  double lo = 0.0, hi = period > 0 ? 0.5 * period : b * 1e3;
  if (width_model(hi, a, b, m, period) > half) return kNan;
  for (int it = 0; it < 200 && hi - lo > 1e-14 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (width_model(mid, a, b, m, period) > half ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

WidthFit fit_width(const Profile& profile, double period, const std::vector<double>& start) {
  if (!(period >= 0.0) || !std::isfinite(period)) throw InputError("width fit: the period must be finite and >= 0");
  Profile unweighted = profile;
  unweighted.error.clear();
  const Points pts = gather({unweighted});
  const Shape s = shape_of(unweighted);
  const double a0 = s.area > 0 ? s.area : std::max(*std::max_element(profile.value.begin(), profile.value.end()), 0.0) * s.dx;
  const double w0 = std::isfinite(s.s_fwhm) ? s.s_fwhm * kFwhmPerSigma : 1.3 * s.ay;  // FWHM of the samples, or Flamant's
  std::vector<VectorXd> starts;
  if (start.size() == 3) {
    starts.push_back(Eigen::Map<const VectorXd>(start.data(), 3));
  } else {
    for (double m : {1.0, 2.0, 5.0}) {
      VectorXd p(3);
      p << (a0 > 0 ? a0 : 1.0), 0.5 * w0 / std::sqrt(std::pow(2.0, 1.0 / m) - 1.0), m;
      starts.push_back(p);
    }
  }
  WidthFit out;
  const Problem problem = width_problem(pts, period);
  out.fit = best_of(problem, starts, FitOptions{});
  if (out.fit.params.size() != 3) return out;
  if (!profile.error.empty()) {
    // Known errors of the points: the covariance of the unweighted least-squares parameters is the
    // sandwich (JᵀJ)⁻¹ Jᵀ diag(err²) J (JᵀJ)⁻¹, not the residual-scaled (JᵀJ)⁻¹.
    VectorXd model(pts.data.size());
    MatrixXd j(pts.data.size(), 3);
    problem.eval(Eigen::Map<const VectorXd>(out.fit.params.data(), 3), model, j);
    const MatrixXd a = (j.transpose() * j).completeOrthogonalDecomposition().pseudoInverse();
    VectorXd e2(pts.data.size());
    for (Eigen::Index i = 0; i < e2.size(); ++i) e2[i] = profile.error[static_cast<std::size_t>(i)] * profile.error[static_cast<std::size_t>(i)];
    const MatrixXd cov = a * (j.transpose() * e2.asDiagonal() * j) * a;
    for (int r = 0; r < 3; ++r) {
      out.fit.std_errors[static_cast<std::size_t>(r)] = std::sqrt(cov(r, r));
      for (int c = 0; c < 3; ++c) out.fit.covariance[static_cast<std::size_t>(r * 3 + c)] = cov(r, c);
    }
  }
  const double a = out.fit.params[0], b = out.fit.params[1], m = out.fit.params[2];
  out.width = 2.0 * half_width(a, b, m, period);
  out.peak = width_model(0.0, a, b, m, period);
  // Delta method: gradients of the width and the peak by central differences in each parameter.
  double gw[3], gp[3];
  const double base[3] = {a, b, m};
  for (int k = 0; k < 3; ++k) {
    double up[3] = {a, b, m}, dn[3] = {a, b, m};
    const double h = 1e-6 * std::max(std::abs(base[k]), 1e-12);
    up[k] += h;
    dn[k] -= h;
    gw[k] = (half_width(up[0], up[1], up[2], period) - half_width(dn[0], dn[1], dn[2], period)) / h;  // 2·hwhm / 2h
    gp[k] = (width_model(0.0, up[0], up[1], up[2], period) - width_model(0.0, dn[0], dn[1], dn[2], period)) / (2.0 * h);
  }
  double vw = 0.0, vp = 0.0;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      const double cov = out.fit.covariance[static_cast<std::size_t>(r * 3 + c)];
      vw += gw[r] * cov * gw[c];
      vp += gp[r] * cov * gp[c];
    }
  out.width_error = vw >= 0 ? std::sqrt(vw) : kNan;
  out.peak_error = vp >= 0 ? std::sqrt(vp) : kNan;
  return out;
}

TheoryComparison compare_theories(const std::vector<Profile>& profiles,
                                  const std::vector<std::vector<double>>& elastic_references,
                                  const FitOptions& options) {
  TheoryComparison out;
  out.has_elastic = !elastic_references.empty();
  if (out.has_elastic && elastic_references.size() != profiles.size()) {
    throw InputError("compare_theories: need one elastic reference per profile, or none");
  }
  for (std::size_t k = 0; k < profiles.size(); ++k) {
    TheoryComparison::AtHeight h;
    h.y = profiles[k].y;
    h.parabolic = fit_parabolic(profiles[k], options);
    h.hyperbolic = fit_hyperbolic(profiles[k], options);
    std::vector<const FitResult*> fits{&h.parabolic, &h.hyperbolic};
    if (out.has_elastic) {
      h.elastic = fit_elastic(profiles[k], elastic_references[k], options);
      fits.push_back(&h.elastic);
    }
    h.best = pick(fits);
    out.heights.push_back(std::move(h));
  }
  out.parabolic = fit_parabolic_joint(profiles, options);
  out.hyperbolic = fit_hyperbolic_joint(profiles, options);
  std::vector<const FitResult*> fits{&out.parabolic, &out.hyperbolic};
  if (out.has_elastic) {
    out.elastic = fit_elastic_joint(profiles, elastic_references, options);
    fits.push_back(&out.elastic);
  }
  out.best = pick(fits);
  return out;
}

}  // namespace granwave::analysis
