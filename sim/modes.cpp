#include "sim/modes.h"

#include <algorithm>
#include <cmath>

#include <Eigen/SparseCholesky>
#include <Spectra/SymEigsShiftSolver.h>

#include "core/errors.h"
#include "sim/random.h"
#include "sim/static_solve.h"

namespace granwave {

namespace {

using Factor = Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Upper>;

/// K's factorisation; NumericalError when K is singular (a floppy grain or cluster).
void factorize(const Eigen::SparseMatrix<double>& K, Factor& f, const char* what) {
  f.compute(K);
  if (f.info() != Eigen::Success || (f.vectorD().array() <= 0.0).any())
    throw NumericalError(std::string(what) +
                         ": K is not positive definite (a floppy grain or cluster not held by the walls)");
}

/// y = D⁻¹ x = M^{1/2} K⁻¹ M^{1/2} x: Spectra's shift-invert operator about σ = 0.
struct InverseDynamical {
  using Scalar = double;
  const Factor* factor;
  const Eigen::VectorXd* sqrt_mass;
  Eigen::Index rows() const { return sqrt_mass->size(); }
  Eigen::Index cols() const { return sqrt_mass->size(); }
  void set_shift(double) {}
  void perform_op(const double* x_in, double* y_out) const {
    const Eigen::Map<const Eigen::VectorXd> x(x_in, rows());
    Eigen::Map<Eigen::VectorXd> y(y_out, rows());
    y = sqrt_mass->cwiseProduct(factor->solve(sqrt_mass->cwiseProduct(x)));
  }
};

}  // namespace

NetworkStiffness network_stiffness(const ContactNetwork& net, const Grains& g, const HertzMindlin& law, bool friction,
                                   const std::vector<std::uint8_t>& rattlers) {
  NetworkStiffness s;
  const std::vector<std::uint8_t> dropped = out_of_network(net, g, rattlers);
  s.map = make_dof_map(g, friction, &dropped);
  s.K = assemble_stiffness(net, g, law, s.map, friction);
  s.mass.resize(s.map.size());
  const int k = s.map.per_grain;
  for (std::size_t a = 0; a < g.size(); ++a) {
    const int d = s.map.dof[a];
    if (d < 0) continue;
    s.mass[k * d] = s.mass[k * d + 1] = g.mass[a];
    if (k == 3) s.mass[k * d + 2] = g.inertia[a];
  }
  return s;
}

StiffnessModuli stiffness_moduli(const NetworkStiffness& s, const ContactNetwork& net, const Grains& g, const Box& box,
                                 const HertzMindlin& law) {
  const bool friction = s.map.per_grain == 3;
  StiffnessModuli m;
  // The area the walls enclose, between the mean heights of their grains.
  double top = 0.0, bottom = 0.0;
  int n_top = 0, n_bottom = 0;
  const double mid = 0.5 * box.ly;
  for (std::size_t a = 0; a < g.size(); ++a) {
    if (!g.is_wall[a]) continue;
    if (g.y[a] > mid) top += g.y[a], ++n_top;
    else bottom += g.y[a], ++n_bottom;
  }
  if (n_top == 0 || n_bottom == 0)
    throw InputError("moduli: the packing has no frozen walls at top and bottom (prepare freezes them)");
  m.area = box.lx * (top / n_top - bottom / n_bottom);
  double mass = 0.0;
  for (std::size_t a = 0; a < g.size(); ++a)
    if (s.map.dof[a] >= 0) mass += g.mass[a];
  m.density = mass / m.area;

  Factor factor;
  factorize(s.K, factor, "moduli");
  // The energy per area of a strain (exx, eyy, exy), relaxed and affine: a quadratic form in the
  // strain, so three unit strains and their three sums give every constant.
  auto energy = [&](double exx, double eyy, double exy, double& affine) {
    const AffineLoad load = affine_strain_load(net, g, law, s.map, friction, exx, eyy, exy);
    const Eigen::VectorXd u = factor.solve(-load.gradient);  // the non-affine relaxation [m, rad]
    affine = load.energy / m.area;
    return (load.energy + 0.5 * load.gradient.dot(u)) / m.area;  // E − ½ gᵀK⁻¹g [J/m²]
  };
  double a1, a2, a3, a12, a13, a23;
  const double e1 = energy(1, 0, 0, a1), e2 = energy(0, 1, 0, a2), e3 = energy(0, 0, 0.5, a3);
  const double e12 = energy(1, 1, 0, a12), e13 = energy(1, 0, 0.5, a13), e23 = energy(0, 1, 0.5, a23);
  // E/A = ½ εᵀ C ε in Voigt form, γ = 2 ε_xy = 1 for the unit shear.
  m.c11 = 2 * e1, m.c22 = 2 * e2, m.c66 = 2 * e3;
  m.c12 = e12 - e1 - e2, m.c16 = e13 - e1 - e3, m.c26 = e23 - e2 - e3;
  m.affine_c11 = 2 * a1, m.affine_c22 = 2 * a2, m.affine_c66 = 2 * a3, m.affine_c12 = a12 - a1 - a2;
  m.bulk = 0.25 * (m.c11 + m.c22 + 2 * m.c12);
  m.shear = 0.125 * (m.c11 + m.c22 - 2 * m.c12) + 0.5 * m.c66;
  m.c_l = std::sqrt((m.bulk + m.shear) / m.density);
  m.c_t = std::sqrt(m.shear / m.density);
  return m;
}

LowestModes lowest_modes(const NetworkStiffness& s, int count) {
  const Eigen::Index n = s.K.rows();
  if (count < 1 || count >= n)
    throw InputError("modes: the number of modes must be from 1 to " + std::to_string(n - 1) +
                     " (the unknowns of the network less one), not " + std::to_string(count));
  Factor factor;
  factorize(s.K, factor, "modes");
  const Eigen::VectorXd sqrt_mass = s.mass.cwiseSqrt();
  InverseDynamical op{&factor, &sqrt_mass};
  const Eigen::Index ncv = std::min<Eigen::Index>(n, std::max<Eigen::Index>(2 * count + 1, 20));
  Spectra::SymEigsShiftSolver<InverseDynamical> eigs(op, count, ncv, 0.0);
  eigs.init();
  eigs.compute(Spectra::SortRule::LargestMagn, 1000, 1e-12, Spectra::SortRule::SmallestAlge);
  if (eigs.info() != Spectra::CompInfo::Successful)
    throw NumericalError("modes: the Lanczos iteration did not converge on " + std::to_string(count) + " modes");
  LowestModes out;
  const Eigen::VectorXd w = eigs.eigenvalues();
  out.omega2.assign(w.data(), w.data() + w.size());
  out.psi = eigs.eigenvectors();
  const int k = s.map.per_grain;
  const int grains = s.map.count;
  for (Eigen::Index c = 0; c < out.psi.cols(); ++c) {
    double s2 = 0.0, s4 = 0.0;
    for (int d = 0; d < grains; ++d) {
      const double p2 = out.psi.col(c).segment(k * d, k).squaredNorm();
      s2 += p2, s4 += p2 * p2;
    }
    out.participation.push_back(s2 * s2 / (grains * s4));
  }
  return out;
}

DensityOfStates kpm_density_of_states(const NetworkStiffness& s, int moments, int vectors, int points,
                                      std::uint64_t seed) {
  if (moments < 2 || vectors < 1 || points < 2)
    throw InputError("density of states: needs at least 2 moments, 1 random vector and 2 points");
  const Eigen::Index n = s.K.rows();
  const Eigen::VectorXd inv_sqrt_mass = s.mass.cwiseSqrt().cwiseInverse();
  // D = M^{-1/2} K M^{-1/2}, and its Gershgorin bound λ_max ≥ every ω².
  const Eigen::SparseMatrix<double> D = inv_sqrt_mass.asDiagonal() * s.K * inv_sqrt_mass.asDiagonal();
  double lmax = 0.0;
  {
    Eigen::VectorXd rowsum = Eigen::VectorXd::Zero(n);
    for (int c = 0; c < D.outerSize(); ++c)
      for (Eigen::SparseMatrix<double>::InnerIterator it(D, c); it; ++it) rowsum[it.row()] += std::abs(it.value());
    lmax = rowsum.maxCoeff();
  }
  // x = (λ − c) / h in [−1, 1], with 1 % to spare so the ends stay inside.
  const double c = 0.5 * lmax, h = 0.505 * lmax;
  Random rng(seed);
  std::vector<Eigen::VectorXd> mu(vectors, Eigen::VectorXd::Zero(moments));
  for (int r = 0; r < vectors; ++r) {
    Eigen::VectorXd v(n);
    for (Eigen::Index i = 0; i < n; ++i) v[i] = rng.uniform() < 0.5 ? -1.0 : 1.0;
    Eigen::VectorXd prev = v, cur = (D * v - c * v) / h;
    mu[r][0] = v.dot(v) / n;
    mu[r][1] = v.dot(cur) / n;
    for (int m = 2; m < moments; ++m) {
      Eigen::VectorXd next = 2.0 * (D * cur - c * cur) / h - prev;
      mu[r][m] = v.dot(next) / n;
      prev.swap(cur);
      cur.swap(next);
    }
  }
  // Jackson kernel g_m (Weiße et al., Rev. Mod. Phys. 78, 275 (2006), eq. 71).
  const double q = M_PI / (moments + 1);
  std::vector<double> jackson(moments);
  for (int m = 0; m < moments; ++m)
    jackson[m] = ((moments - m + 1) * std::cos(q * m) + std::sin(q * m) / std::tan(q)) / (moments + 1);
  DensityOfStates out;
  out.omega_max = std::sqrt(lmax);
  out.moments = moments;
  out.vectors = vectors;
  for (int p = 0; p < points; ++p) {
    const double omega = out.omega_max * p / (points - 1);  // [rad/s]
    const double x = (omega * omega - c) / h;
    const double theta = std::acos(x);
    double sum = 0.0, sum2 = 0.0;
    for (int r = 0; r < vectors; ++r) {
      double rho = jackson[0] * mu[r][0];
      for (int m = 1; m < moments; ++m) rho += 2.0 * jackson[m] * mu[r][m] * std::cos(m * theta);
      rho /= M_PI * std::sqrt(1.0 - x * x) * h;  // density in ω² [s²/rad²]
      const double d = 2.0 * omega * rho;      // in ω [s/rad]
      sum += d, sum2 += d * d;
    }
    const double mean = sum / vectors;
    out.omega.push_back(omega);
    out.dos.push_back(mean);
    out.error.push_back(vectors > 1 ? std::sqrt(std::max(0.0, sum2 / vectors - mean * mean) / (vectors - 1)) : 0.0);
  }
  return out;
}

}  // namespace granwave
