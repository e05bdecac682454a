#include "tests/sim/crystal_dispersion.h"

#include <cmath>
#include <complex>

namespace granwave::test {

Eigen::Matrix3cd dynamical_matrix(const TriangularLattice& c, double kx, double ky) {
  using cd = std::complex<double>;
  Eigen::Matrix3cd d = Eigen::Matrix3cd::Zero();
  const double l = 0.5 * c.a;  // lever arm to the contact point at mid-overlap [m]
  const double geometric = c.prestress ? c.f / c.a : 0.0;  // [N/m]
  for (int j = 0; j < 3; ++j) {
    const double angle = c.bond_angle + j * M_PI / 3.0;
    const Eigen::Vector2d n(std::cos(angle), std::sin(angle)), t(-n.y(), n.x());
    const double phi = c.a * (kx * n.x() + ky * n.y());
    const Eigen::Matrix2d uu = c.kn * n * n.transpose() + (c.kt - geometric) * t * t.transpose();
    d.topLeftCorner<2, 2>() += 2.0 * (1.0 - std::cos(phi)) * uu.cast<cd>();
    if (!c.rotation) continue;
    for (int i = 0; i < 2; ++i) {
      d(i, 2) += cd(0.0, 2.0 * l * c.kt * std::sin(phi) * t(i));
      d(2, i) = std::conj(d(i, 2));
    }
    d(2, 2) += 2.0 * (1.0 + std::cos(phi)) * l * l * c.kt;
  }
  if (!c.rotation) d(2, 2) = 1.0;  // a decoupled placeholder, not a branch
  return d;
}

CrystalBranches crystal_branches(const TriangularLattice& c, double kx, double ky) {
  const Eigen::Vector3d s(1.0 / std::sqrt(c.mass), 1.0 / std::sqrt(c.mass), 1.0 / std::sqrt(c.inertia));
  const Eigen::Matrix3cd w = s.asDiagonal() * dynamical_matrix(c, kx, ky) * s.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3cd> eig(w);
  const double k = std::hypot(kx, ky);
  const double ex = k > 0.0 ? kx / k : 1.0, ey = k > 0.0 ? ky / k : 0.0;
  int lon = 0;
  double best = -1.0;
  for (int i = 0; i < 3; ++i) {
    const double along = std::norm(ex * eig.eigenvectors()(0, i) + ey * eig.eigenvectors()(1, i));
    const bool placeholder = !c.rotation && std::norm(eig.eigenvectors()(2, i)) > 0.5;
    if (!placeholder && along > best) best = along, lon = i;
  }
  int a = lon == 0 ? 1 : 0, b = lon == 2 ? 1 : 2;  // the other two
  if (std::norm(eig.eigenvectors()(2, a)) > std::norm(eig.eigenvectors()(2, b))) std::swap(a, b);
  auto omega = [&](int i) { return std::sqrt(std::max(0.0, eig.eigenvalues()(i))); };
  return {omega(lon), omega(a), c.rotation ? omega(b) : 0.0};
}

double verlet_frequency(double omega, double dt) { return 2.0 / dt * std::asin(0.5 * omega * dt); }

}  // namespace granwave::test
