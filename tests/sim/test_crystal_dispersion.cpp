// The dispersion of a triangular crystal under pressure against its closed form
// (tests/sim/crystal_dispersion.h): the closed form's own limits, then ω(k) measured on a crystal
// periodic in x and y, run by the response engine with friction (normal and tangential springs,
// rotations) and read through the wave-field binner.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <vector>

#include "probes/wave_field.h"
#include "sim/response.h"
#include "tests/sim/crystal_dispersion.h"
#include "tests/sim/sim_test_util.h"

using namespace granwave;

namespace {

constexpr double kRadius = 0.1e-3;  // [m]
constexpr double kStrain = 1e-2;    // overlap 2r − a over the diameter [1]
constexpr double kSpacing = 2 * kRadius * (1 - kStrain);  // a [m]

/// The lattice's contacts from the Hertz–Mindlin law at its overlap: the closed form's input.
test::TriangularLattice lattice(double bond_angle) {
  const HertzMindlin law(test::glass());
  const double w = half_overlap(kSpacing, kRadius, kRadius), reff = effective_radius(kRadius, kRadius);  // [m]
  test::TriangularLattice c;
  c.a = kSpacing;
  c.kn = law.normal_stiffness_r(w, reff);
  c.kt = law.tangential_stiffness(w, reff);
  c.f = law.normal_force(w, reff);
  c.mass = 4.0 / 3.0 * M_PI * std::pow(kRadius, 3) * test::glass().density;
  c.inertia = 0.4 * c.mass * kRadius * kRadius;
  c.bond_angle = bond_angle;
  return c;
}

}  // namespace

// Reference: the triangular lattice of central springs (Ashcroft & Mermin's construction for a
// Bravais lattice with nearest-neighbour springs), whose two branches along a bond (k ∥ x) are
//   m ω_L² = 2k(1 − cos ka) + k(1 − cos ka/2),   m ω_T² = 3k(1 − cos ka/2),
// and perpendicular to one (k ∥ y, q = √3 ka/2)
//   m ω_L² = 3k(1 − cos q),                     m ω_T² = k(1 − cos q).
// Without k_t and f the closed form is that lattice (to round-off, 1e-12).
TEST(CrystalDispersion, ClosedFormIsTheSpringLatticeWithoutFrictionOrPressure) {
  test::TriangularLattice c = lattice(0.0);
  c.kt = 0.0;
  c.f = 0.0;
  const double k = c.kn, m = c.mass, a = c.a;
  for (double ka : {0.3, 1.0, 2.0, 3.0}) {
    const test::CrystalBranches along = test::crystal_branches(c, ka / a, 0.0);
    EXPECT_NEAR(along.longitudinal, std::sqrt((2 * k * (1 - std::cos(ka)) + k * (1 - std::cos(ka / 2))) / m),
                1e-12 * along.longitudinal);
    EXPECT_NEAR(along.transverse, std::sqrt(3 * k * (1 - std::cos(ka / 2)) / m), 1e-12 * along.longitudinal);
    const double q = std::sqrt(3.0) * ka / 2;
    const test::CrystalBranches across = test::crystal_branches(c, 0.0, ka / a);
    EXPECT_NEAR(across.longitudinal, std::sqrt(3 * k * (1 - std::cos(q)) / m), 1e-12 * across.longitudinal);
    EXPECT_NEAR(across.transverse, std::sqrt(k * (1 - std::cos(q)) / m), 1e-12 * across.longitudinal);
  }
}

// Reference: the lattice's moduli of tests/sim/test_modes.cpp (the energy of its bonds under a
// uniform symmetric strain), B = √3 k_n / 2, G = √3 (k_n + k_t − f/a) / 4 [N/m], density
// ρ = m / (√3 a² / 2): the longitudinal slope is √((B + G)/ρ). A transverse wave also turns the
// material by half its shear, w = ½ ∂u_y/∂x, which a symmetric strain leaves out: the grains turn
// with it (no slip), but the compressed bonds turn too and release −½ (f/a)(a w)² each, −p w² per
// area with p = √3 f / a the lattice's pressure, so the transverse slope is √((G − p/2)/ρ).
// Isotropic (the same slopes along a bond and across one) and, with the rotations, the
// rotational branch at k = 0 is ω_R = √(12 ℓ² k_t / I) = √(3 k_t a² / I): six contacts each
// slipping by 2ℓθ (ℓ = a/2). At ka = 1e-4 the slopes are within (ka)² ≈ 1e-8 of the limit: 1e-6.
TEST(CrystalDispersion, ClosedFormSlopesAreTheLatticeModuli) {
  for (double angle : {0.0, M_PI / 2}) {
    const test::TriangularLattice c = lattice(angle);
    const double rho = c.mass / (std::sqrt(3.0) / 2 * c.a * c.a);  // [kg/m²]
    const double bulk = std::sqrt(3.0) * c.kn / 2, shear = std::sqrt(3.0) * (c.kn + c.kt - c.f / c.a) / 4;  // [N/m]
    const double pressure = std::sqrt(3.0) * c.f / c.a;  // [N/m]
    const double k = 1e-4 / c.a;  // [rad/m]
    const test::CrystalBranches b = test::crystal_branches(c, k, 0.0);
    const double cl = std::sqrt((bulk + shear) / rho), ct = std::sqrt((shear - pressure / 2) / rho);  // [m/s]
    EXPECT_NEAR(b.longitudinal / k, cl, 1e-6 * cl) << "bond angle " << angle;
    EXPECT_NEAR(b.transverse / k, ct, 1e-6 * ct) << "bond angle " << angle;
    // The prestress's share of the transverse slope is far above that tolerance: the test sees it.
    EXPECT_GT(std::abs(std::sqrt(shear / rho) - ct), 1e-3 * ct);
    const test::CrystalBranches zero = test::crystal_branches(c, 0.0, 0.0);
    EXPECT_NEAR(zero.rotational, std::sqrt(3 * c.kt * c.a * c.a / c.inertia), 1e-12 * zero.rotational);
    EXPECT_LT(zero.longitudinal, 1e-6 * zero.rotational);
    EXPECT_LT(zero.transverse, 1e-6 * zero.rotational);
  }
}
