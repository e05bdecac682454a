#pragma once
/// Hertz–Mindlin contact law as a value type with pure functions (STYLE practice 2).
#include <cmath>

namespace granwave {

/// Material of the grains.
struct Material {
  double shear_modulus = 29e9;   ///< G [Pa] (glass, paper)
  double poisson_ratio = 0.2;    ///< ν [1] (paper)
  double density = 2500.0;       ///< ρ [kg/m³] (glass; the paper gives none)
  double friction = 0.3;         ///< μ_f [1] (paper); 0 = frictionless
};

/// Geometry of one contact between grains a and b, computed once (STYLE practice 3).
struct ContactGeometry {
  double nx, ny;   ///< unit normal from a to b [1]
  double r;        ///< centre distance [m]
  double w;        ///< half overlap ½(R_a + R_b − r) [m], > 0 in contact
  double reff;     ///< R = 2 R_a R_b / (R_a + R_b) [m] (paper's definition)
};

/// R = 2 R_a R_b / (R_a + R_b) [m] of radii R_a, R_b [m]: the one place it is formed.
inline double effective_radius(double ra, double rb) { return 2.0 * ra * rb / (ra + rb); }
/// Half overlap ½(R_a + R_b − r) [m] at centre distance r [m]: the one place it is formed.
inline double half_overlap(double r, double ra, double rb) { return 0.5 * (ra + rb - r); }

/// The geometry of the pair from its branch vector a → b [m] and the radii [m].
inline ContactGeometry contact_geometry(double bx, double by, double ra, double rb) {
  const double r = std::sqrt(bx * bx + by * by);
  return {bx / r, by / r, r, half_overlap(r, ra, rb), effective_radius(ra, rb)};
}

/// (1 + x)^{3/2} − 1 for x > −1, given s = √(1 + x), without cancellation:
/// s³ − 1 = (s² − 1)(s² + s + 1)/(s + 1) = x (2 + x + s)/(1 + s). Each factor is a sum of
/// positive terms, so the result keeps its relative digits however small x is. The Hertz force
/// at w(1 + x) is f(w)(1 + x)^{3/2}: this is its change f(w(1+x)) − f(w) over f(w).
inline double hertz_growth(double x, double s) { return x * (2.0 + x + s) / (1.0 + s); }

/// Hertz normal and Mindlin tangential law of Gland, Wang & Makse, Eq. (1), with w the half
/// overlap and R = 2R₁R₂/(R₁+R₂); equal to textbook Hertz F = (4/3)E*√R_eff δ^{3/2} with δ = 2w,
/// R_eff = R/2 (DESIGN §3, Makse et al. 2004).
///   f_n = (2/3) C_n R^{1/2} w^{3/2},  C_n = 4G/(1−ν)
///   Δf_t = C_t (R w)^{1/2} Δs,        C_t = 4G/(2−ν),  |f_t| ≤ μ_f f_n
class HertzMindlin {
 public:
  explicit HertzMindlin(const Material& m)
      : cn_(4.0 * m.shear_modulus / (1.0 - m.poisson_ratio)),
        ct_(4.0 * m.shear_modulus / (2.0 - m.poisson_ratio)),
        mu_(m.friction) {}

  double cn() const { return cn_; }  ///< C_n [Pa]
  double ct() const { return ct_; }  ///< C_t [Pa]
  double mu() const { return mu_; }  ///< μ_f [1]

  /// Normal force magnitude f_n [N], repulsive, for half overlap w [m] > 0.
  double normal_force(double w, double reff) const { return normal_prefactor(reff) * w * std::sqrt(w); }
  /// (2/3) C_n R^{1/2} [N/m^{3/2}]: f_n = prefactor · w^{3/2}, the same bits as normal_force.
  double normal_prefactor(double reff) const { return (2.0 / 3.0) * cn_ * std::sqrt(reff); }
  /// The Hertz inverse: the half overlap w [m] at which a contact of effective radius R [m]
  /// carries the normal force f_n [N], w = (f_n / ((2/3) C_n R^{1/2}))^{2/3}.
  double half_overlap_at(double fn, double reff) const { return std::pow(fn / normal_prefactor(reff), 2.0 / 3.0); }
  /// The same for grains of radii R_a, R_b [m] (R = effective_radius(R_a, R_b)).
  double half_overlap_at(double fn, double ra, double rb) const {
    return half_overlap_at(fn, effective_radius(ra, rb));
  }
  /// df_n/dw = C_n (R w)^{1/2} [N/m]. The stiffness against the centre distance r is half of
  /// this, since w = ½(R_a + R_b − r).
  double normal_stiffness_w(double w, double reff) const { return cn_ * std::sqrt(reff * w); }
  /// −df_n/dr = ½ C_n (R w)^{1/2} [N/m]: the spring constant between the two centres.
  double normal_stiffness_r(double w, double reff) const { return 0.5 * cn_ * std::sqrt(reff * w); }
  /// Mindlin tangential stiffness C_t (R w)^{1/2} [N/m], against the tangential displacement s.
  double tangential_stiffness(double w, double reff) const { return ct_ * std::sqrt(reff * w); }
  /// Elastic energy stored in the normal spring [J]: ∫ f_n dr = (2/5)(2/3)C_n R^{1/2} w^{5/2}·2.
  double normal_energy(double w, double reff) const {
    return (8.0 / 15.0) * cn_ * std::sqrt(reff) * w * w * std::sqrt(w);
  }
  /// Updates the tangential force on b along t (Mindlin increment, then the Coulomb cap).
  /// ds is the increment of tangential displacement of b relative to a [m].
  double tangential_force(double ft_old, double ds, double w, double reff, double fn) const {
    return coulomb_cap(tangential_spring(ft_old, ds, w, reff), fn);
  }
  /// The Mindlin increment alone: the spring force before the Coulomb cap [N].
  double tangential_spring(double ft_old, double ds, double w, double reff) const {
    return ft_old - tangential_stiffness(w, reff) * ds;
  }
  /// The Coulomb cap |f_t| ≤ μ_f f_n [N].
  double coulomb_cap(double ft, double fn) const {
    const double cap = mu_ * fn;
    if (ft > cap) ft = cap;
    if (ft < -cap) ft = -cap;
    return ft;
  }

 private:
  double cn_;  // [Pa]
  double ct_;  // [Pa]
  double mu_;  // [1]
};

}  // namespace granwave
