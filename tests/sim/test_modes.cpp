// The vibrations and moduli of a packing from its stiffness (sim/modes.h): the moduli of a
// triangular crystal against their closed form, the lowest modes against a dense eigensolver,
// and the kernel-polynomial density of states against the exact spectrum.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include "sim/contact_network.h"
#include "sim/modes.h"
#include "sim/prepare.h"
#include "tests/sim/sim_test_util.h"

using namespace granwave;

namespace {

/// A triangular crystal of equal discs (radius r, spacing a < 2r), periodic in x, its bottom and
/// top rows frozen into walls: in equilibrium by symmetry.
struct Crystal {
  Grains g;
  Box box;
};

Crystal crystal(int nx, int ny, double r, double a) {
  Crystal c;
  c.box.lx = nx * a;
  c.box.ly = ny * a * std::sqrt(3.0) / 2.0;
  c.box.periodic_y = true;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) c.g.add((i + 0.5 * (j % 2) + 0.25) * a, (j + 0.5) * a * std::sqrt(3.0) / 2.0, r, 2500.0);
  freeze_walls(c.g, c.box, 0.6 * a);
  return c;
}

Material material(bool friction) {
  Material m = test::glass();
  m.friction = friction ? 0.3 : 0.0;
  return m;
}

/// D = M^{-1/2} K M^{-1/2} as a dense matrix.
Eigen::MatrixXd dense_dynamical(const NetworkStiffness& s) {
  const Eigen::VectorXd im = s.mass.cwiseSqrt().cwiseInverse();
  return im.asDiagonal() * Eigen::MatrixXd(s.K) * im.asDiagonal();
}

}  // namespace

// Reference: a triangular lattice of bonds of normal stiffness k, geometric stiffness −f/a (the
// Hessian's prestress term) and tangential stiffness k_t deforms affinely under a uniform strain
// (every site is a centre of symmetry, and the torques of the three bond directions cancel), so
// its energy is the sum over its bonds, each ½[k (n·εb)² − (f/a)(|εb|² − (n·εb)²) + k_t (t·εb)²],
// b = a n: nx bonds along x in each of the ny − 2 mobile rows (the walls' own bonds are not in the
// network) and 2 nx diagonal ones in each of the ny − 1 layers between rows, over the area
// between the wall rows. Agreement to round-off (1e-10 of c11: sums of ~10³ terms). For ny → ∞
// this is the lattice's B = √3 k / 2, G = √3 (k + k_t − f/a) / 4.
TEST(Moduli, TriangularCrystalHasTheClosedFormOfItsBonds) {
  for (bool friction : {false, true}) {
    const int nx = 12, ny = 14;
    const double r = 0.1e-3, a = 2 * r * (1 - 2e-3);  // [m]
    const Crystal c = crystal(nx, ny, r, a);
    const HertzMindlin law(material(friction));
    const ContactNetwork net = contact_network(c.g, c.box, law, default_skin(c.g));
    const StiffnessModuli m = stiffness_moduli(network_stiffness(net, c.g, law, friction, {}), net, c.g, c.box, law);
    const double w = 0.5 * (2 * r - a);  // half overlap [m]
    const double k = law.normal_stiffness_r(w, r), kt = friction ? law.tangential_stiffness(w, r) : 0.0;
    double f = 0.0;  // the bond force [N]
    for (std::size_t p = 0; p < net.size(); ++p) f = std::max(f, net.fn[p]);
    const double area = c.box.lx * (ny - 1) * a * std::sqrt(3.0) / 2;  // [m²]
    auto bond = [&](double angle, double exx, double eyy, double exy) {
      const double nxx = std::cos(angle), nyy = std::sin(angle);
      const double ux = a * (exx * nxx + exy * nyy), uy = a * (exy * nxx + eyy * nyy);
      const double un = ux * nxx + uy * nyy, ut = -ux * nyy + uy * nxx;
      return 0.5 * (k * un * un - f / a * ut * ut + kt * ut * ut);
    };
    auto energy = [&](double exx, double eyy, double exy) {  // per area [J/m²]
      const double rows = (ny - 2.0) * nx * bond(0.0, exx, eyy, exy);
      const double layers = (ny - 1.0) * nx * (bond(M_PI / 3, exx, eyy, exy) + bond(2 * M_PI / 3, exx, eyy, exy));
      return (rows + layers) / area;
    };
    const double e1 = energy(1, 0, 0), e2 = energy(0, 1, 0), e3 = energy(0, 0, 0.5);
    const double tol = 1e-10 * 2 * e1;
    EXPECT_NEAR(m.c11, 2 * e1, tol) << "friction " << friction;
    EXPECT_NEAR(m.c22, 2 * e2, tol);
    EXPECT_NEAR(m.c66, 2 * e3, tol);
    EXPECT_NEAR(m.c12, energy(1, 1, 0) - e1 - e2, tol);
    EXPECT_NEAR(m.c16, energy(1, 0, 0.5) - e1 - e3, tol);
    EXPECT_NEAR(m.c26, energy(0, 1, 0.5) - e2 - e3, tol);
    EXPECT_NEAR(m.c11, m.affine_c11, tol);  // affine: nothing to relax
    const double rho = (ny - 2.0) * nx * c.g.mass[0] / area;  // the mobile rows [kg/m²]
    EXPECT_NEAR(m.density, rho, 1e-12 * rho);
    // The lattice's own values, which the strip approaches as 1/ny (here within 1/(ny − 1)).
    const double bulk = std::sqrt(3.0) * k / 2, shear = std::sqrt(3.0) * (k + kt - f / a) / 4;
    EXPECT_NEAR(m.bulk, bulk, bulk / (ny - 1));
    EXPECT_NEAR(m.shear, shear, shear / (ny - 1));
  }
}

// Reference: the energy minimum. A disordered packing relaxes non-affinely, which lowers every
// strain's energy below the affine one (strictly: the relaxation of a jammed packing is O(1) of
// its moduli), and the moduli of a stable network are positive.
TEST(Moduli, DisorderedPackingRelaxesBelowTheAffineModuli) {
  test::SingleThread one;
  const Packing& pk = test::small_packing(300, 3, true);
  const HertzMindlin law(material(true));
  const ContactNetwork net = contact_network(pk.grains, pk.box, law, default_skin(pk.grains));
  for (bool friction : {false, true}) {
    const StiffnessModuli m =
        stiffness_moduli(network_stiffness(net, pk.grains, law, friction, pk.rattler), net, pk.grains, pk.box, law);
    EXPECT_GT(m.bulk, 0.0);
    EXPECT_GT(m.shear, 0.0);
    EXPECT_LT(m.c11, m.affine_c11);
    EXPECT_LT(m.c22, m.affine_c22);
    EXPECT_LT(m.c66, m.affine_c66);
    EXPECT_GT(m.c_l, m.c_t);
  }
}

// Reference: Eigen's dense self-adjoint eigensolver on the same D (Householder tridiagonalisation
// and QR, nothing shared with Lanczos): the lowest 12 ω² agree to 1e-9 (relative: the Lanczos
// tolerance 1e-12 on the inverted spectrum, times its condition); the eigenvectors have unit norm
// and satisfy D ψ = ω² ψ to 1e-7 of ω² (ψ converges as the square root of the eigenvalue error).
TEST(Modes, LowestModesAgreeWithADenseSolve) {
  test::SingleThread one;
  const Packing& pk = test::small_packing(150, 2, true);
  for (bool friction : {false, true}) {
    const HertzMindlin law(material(friction));
    const ContactNetwork net = contact_network(pk.grains, pk.box, law, default_skin(pk.grains));
    const NetworkStiffness s = network_stiffness(net, pk.grains, law, friction, pk.rattler);
    const LowestModes modes = lowest_modes(s, 12);
    const Eigen::MatrixXd D = dense_dynamical(s);
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> dense(D);
    ASSERT_EQ(modes.omega2.size(), 12u);
    for (int i = 0; i < 12; ++i) {
      const double exact = dense.eigenvalues()[i];
      EXPECT_NEAR(modes.omega2[i], exact, 1e-9 * exact) << "mode " << i << " friction " << friction;
      const Eigen::VectorXd psi = modes.psi.col(i);
      EXPECT_NEAR(psi.norm(), 1.0, 1e-12);
      EXPECT_LT((D * psi - modes.omega2[i] * psi).norm(), 1e-7 * exact);
      EXPECT_GT(modes.participation[i], 0.0);
      EXPECT_LE(modes.participation[i], 1.0);
    }
  }
}

// Reference: the exact spectrum of D (dense solve). The estimate integrates to 1 less what the
// kernel spreads below ω² = 0 (at most the share of eigenvalues within 3 of its widths π h / M of
// 0) and the trapezoid's < 1e-3 over 400 points (its zeroth moment is exact for ±1 vectors); its mean ω² is the
// trace of D / n within the stochastic error of a Hutchinson trace of R vectors (σ ≤ √(2/(nR))
// of the scale h, 5σ allowed), and the cumulative count at the quartiles of the exact spectrum
// agrees within the kernel's resolution (π/M of the scaled range, times the largest density
// there) plus 5σ of the noise.
TEST(Modes, KernelPolynomialDensityMatchesTheExactSpectrum) {
  test::SingleThread one;
  const Packing& pk = test::small_packing(150, 2, true);
  const HertzMindlin law(material(false));
  const ContactNetwork net = contact_network(pk.grains, pk.box, law, default_skin(pk.grains));
  const NetworkStiffness s = network_stiffness(net, pk.grains, law, false, pk.rattler);
  const int moments = 200, vectors = 40, points = 400;
  const DensityOfStates dos = kpm_density_of_states(s, moments, vectors, points, 7);
  const Eigen::VectorXd lambda = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(dense_dynamical(s)).eigenvalues();
  const double n = static_cast<double>(lambda.size());
  ASSERT_LE(lambda.maxCoeff(), dos.omega_max * dos.omega_max);  // the bound holds
  std::vector<double> cumulative(points, 0.0);
  double mean_w2 = 0.0;
  for (int p = 1; p < points; ++p) {
    const double dw = dos.omega[p] - dos.omega[p - 1];
    cumulative[p] = cumulative[p - 1] + 0.5 * dw * (dos.dos[p] + dos.dos[p - 1]);
    mean_w2 += 0.5 * dw *
               (dos.dos[p] * dos.omega[p] * dos.omega[p] + dos.dos[p - 1] * dos.omega[p - 1] * dos.omega[p - 1]);
  }
  const double h = 0.505 * dos.omega_max * dos.omega_max;
  double near_zero = 0.0;
  for (double l : lambda) near_zero += l < 3 * M_PI * h / moments ? 1.0 / n : 0.0;
  EXPECT_NEAR(cumulative.back(), 1.0, near_zero + 1e-3);
  const double sigma = std::sqrt(2.0 / (n * vectors));
  EXPECT_NEAR(mean_w2, lambda.mean(), 5 * sigma * h + 1e-3 * lambda.mean());
  double peak = 0.0;
  for (double d : dos.dos) peak = std::max(peak, d);
  for (double q : {0.25, 0.5, 0.75}) {
    const double w = std::sqrt(lambda[static_cast<int>(q * n)]);
    const int p = static_cast<int>(std::lround(w / dos.omega_max * (points - 1)));
    // The kernel blurs ω² by ~π h / M, ω by that over 2ω; the grid point is within half a step.
    const double blur = M_PI * h / moments / (2 * w) + 0.5 * dos.omega_max / (points - 1);  // [rad/s]
    const double tol = peak * blur + 5 * sigma;
    EXPECT_NEAR(cumulative[p], q, tol) << "quartile " << q;
  }
}
