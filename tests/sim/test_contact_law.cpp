// Hertz–Mindlin contact law (sim/contact_law.h), pure functions against hand computation:
// the paper's form of Hertz, the textbook form, stiffnesses as derivatives of the force, the
// energy as the integral of the force, and the Mindlin spring with its Coulomb cap.
#include "sim/contact_law.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using granwave::HertzMindlin;
using granwave::Material;

constexpr double kG = 29e9;   // [Pa] paper
constexpr double kNu = 0.2;   // [1] paper
constexpr double kR1 = 0.09e-3, kR2 = 0.11e-3;  // [m] the two grain sizes (DESIGN §3)

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

/// Paper's Eq. (1) typed out by hand: f_n = (2/3) C_n √R w^{3/2}, C_n = 4G/(1−ν),
/// R = 2R₁R₂/(R₁+R₂), w the half overlap.
double paper_hertz(double w) {
  const double cn = 4.0 * kG / (1.0 - kNu);
  const double r = 2.0 * kR1 * kR2 / (kR1 + kR2);
  return 2.0 / 3.0 * cn * std::sqrt(r) * std::pow(w, 1.5);
}

/// Textbook Hertz (Johnson, Contact Mechanics, §4): F = (4/3) E* √R_eff δ^{3/2} with
/// 1/E* = 2(1−ν²)/E for two equal materials, E = 2G(1+ν), δ = 2w the full overlap,
/// R_eff = R₁R₂/(R₁+R₂).
double textbook_hertz(double w) {
  const double e = 2.0 * kG * (1.0 + kNu);
  const double estar = e / (2.0 * (1.0 - kNu * kNu));
  const double reff = kR1 * kR2 / (kR1 + kR2);
  return 4.0 / 3.0 * estar * std::sqrt(reff) * std::pow(2.0 * w, 1.5);
}

Material paper_material() {
  Material m;
  m.shear_modulus = kG;
  m.poisson_ratio = kNu;
  m.friction = 0.3;
  return m;
}

const double kReff = 2.0 * kR1 * kR2 / (kR1 + kR2);  // the paper's R [m]
// Half overlaps from far below to above the paper's range (w/R ≈ 5e-3 at p = 2e3 N/m).
const double kOverlaps[] = {1e-11, 1e-9, 1e-8, 1e-7, 5e-7, 2e-6};

}  // namespace

// Reference: the hand formulas above. Tolerance 1e-12 relative: both sides are a handful of
// multiplications and a square root (round-off ~1e-15); any wrong constant or power is O(1).
TEST(HertzMindlin, ConstantsAreThePapers) {
  const HertzMindlin law(paper_material());
  EXPECT_LT(rel(law.cn(), 4.0 * kG / (1.0 - kNu)), 1e-15);
  EXPECT_LT(rel(law.ct(), 4.0 * kG / (2.0 - kNu)), 1e-15);
  EXPECT_EQ(law.mu(), 0.3);
}

TEST(HertzMindlin, NormalForceMatchesPaperAndTextbookHertz) {
  const HertzMindlin law(paper_material());
  for (double w : kOverlaps) {
    const double f = law.normal_force(w, kReff);
    EXPECT_LT(rel(f, paper_hertz(w)), 1e-12) << "w = " << w;
    EXPECT_LT(rel(f, textbook_hertz(w)), 1e-12) << "w = " << w;
    // The two references agree with each other (the DESIGN §3 identity), independent of the code.
    EXPECT_LT(rel(paper_hertz(w), textbook_hertz(w)), 1e-12) << "w = " << w;
  }
}

// Reference: central finite differences of the force. With h = 1e-4 w the truncation error is
// h²/(24 w²) ≈ 4e-10 (f ∝ w^{3/2}) and round-off ε f/(h f') ≈ 1e-12; tolerance 1e-8.
TEST(HertzMindlin, StiffnessesAreDerivativesOfTheForce) {
  const HertzMindlin law(paper_material());
  for (double w : kOverlaps) {
    const double h = 1e-4 * w;
    const double dfdw = (law.normal_force(w + h, kReff) - law.normal_force(w - h, kReff)) / (2.0 * h);
    EXPECT_LT(rel(law.normal_stiffness_w(w, kReff), dfdw), 1e-8) << "w = " << w;
    // −df/dr with w = ½(R₁+R₂−r): dr = −2 dw.
    EXPECT_LT(rel(law.normal_stiffness_r(w, kReff), 0.5 * dfdw), 1e-8) << "w = " << w;
    // Mindlin: k_t = C_t √(R w), C_t = 4G/(2−ν), by hand (round-off only: 1e-12).
    EXPECT_LT(rel(law.tangential_stiffness(w, kReff), 4.0 * kG / (2.0 - kNu) * std::sqrt(kReff * w)), 1e-12);
  }
}

// Reference: the energy is the work against the force along the centre distance, −dU/dr = f_n,
// i.e. dU/dw = 2 f_n. Same central difference and tolerance as above (U ∝ w^{5/2}: truncation
// h²·(3/2)(1/2)/(6w²) ≈ 1e-9).
TEST(HertzMindlin, EnergyIsTheIntegralOfTheForce) {
  const HertzMindlin law(paper_material());
  for (double w : kOverlaps) {
    const double h = 1e-4 * w;
    const double dudw = (law.normal_energy(w + h, kReff) - law.normal_energy(w - h, kReff)) / (2.0 * h);
    EXPECT_LT(rel(dudw, 2.0 * law.normal_force(w, kReff)), 1e-8) << "w = " << w;
  }
  // And by hand: U = ∫₀^w f_n(w') 2dw' = (8/15) C_n √R w^{5/2}.
  const double w = 5e-7;
  EXPECT_LT(rel(law.normal_energy(w, kReff), 8.0 / 15.0 * 4.0 * kG / (1.0 - kNu) * std::sqrt(kReff) * std::pow(w, 2.5)),
            1e-12);
}

// Reference: Mindlin's linear spring with a Coulomb cap, by hand. A contact at fixed overlap
// is sheared in equal increments: f_t = −k_t s (it opposes the slip of b) until |f_t| = μ f_n,
// then stays at the cap; reversing unloads with the same slope k_t and caps at +μ f_n.
// Tolerance: each step adds one product k_t·ds to a running sum, so after n steps the error
// is ~n ε |f_t|; 1e-12 μ f_n is far above that for n ≤ 200 and far below any wrong slope.
TEST(HertzMindlin, TangentialSpringAndCoulombCap) {
  const HertzMindlin law(paper_material());
  const double w = 5e-7;
  const double fn = law.normal_force(w, kReff);
  const double kt = law.tangential_stiffness(w, kReff);
  const double cap = law.mu() * fn;
  const double s_slip = cap / kt;  // slip at which the cap is reached [m]
  const double ds = s_slip / 40.3;  // not a divisor: the cap is reached inside a step
  double ft = 0.0, s = 0.0;
  int capped_steps = 0;
  for (int k = 0; k < 80; ++k) {
    ft = law.tangential_force(ft, ds, w, kReff, fn);
    s += ds;
    const double expect = s < s_slip ? -kt * s : -cap;
    EXPECT_NEAR(ft, expect, 1e-12 * cap) << "loading step " << k;
    EXPECT_LE(std::abs(ft), cap * (1.0 + 1e-15));
    capped_steps += ft == -cap;
  }
  EXPECT_GT(capped_steps, 30);  // it really slid at the cap
  // Reverse: the spring unloads from −μ f_n with slope k_t, through zero, up to +μ f_n.
  double back = 0.0;
  for (int k = 0; k < 120; ++k) {
    ft = law.tangential_force(ft, -ds, w, kReff, fn);
    back += ds;
    const double expect = std::min(-cap + kt * back, cap);
    EXPECT_NEAR(ft, expect, 1e-12 * cap) << "unloading step " << k;
  }
  EXPECT_EQ(ft, cap);
}

// Frictionless (μ_f = 0): the tangential force is always exactly zero, whatever the history.
TEST(HertzMindlin, FrictionlessHasNoTangentialForce) {
  Material m = paper_material();
  m.friction = 0.0;
  const HertzMindlin law(m);
  const double w = 5e-7;
  EXPECT_EQ(law.tangential_force(0.0, 1e-9, w, kReff, law.normal_force(w, kReff)), 0.0);
  EXPECT_EQ(law.tangential_force(0.1, -1e-9, w, kReff, law.normal_force(w, kReff)), 0.0);
}
