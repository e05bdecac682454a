#pragma once
/// The one integrator: contact forces over the pair list and damped velocity Verlet.
#include <vector>

#include "sim/box.h"
#include "sim/contact_law.h"
#include "sim/contact_network.h"
#include "sim/grains.h"
#include "sim/neighbor_list.h"

namespace granwave {

/// What the hot loop must model; chosen once from the scene (STYLE practice 4).
struct EngineOptions {
  double dt = 0.0;               ///< timestep [s]; 0 = derive from the stiffest contact
  double dt_safety = 0.1;        ///< dt = safety · 2π/ω_max when derived, ω_max the network's
                                 ///< frequency bound (sim/stiffness.h); Verlet is stable below 1/π [1]
  double damping = 0.0;          ///< γ, global viscous damping on translation [1/s]
  double damping_rot = 0.0;      ///< γ_r, on rotation [1/s]
  double normal_dashpot = 0.0;   ///< optional contact dashpot coefficient, as a fraction of critical [1]
  double skin = 0.0;             ///< neighbour-list skin [m]; 0 = 0.3 · R_min
  bool friction = true;          ///< tangential springs, Coulomb, rotations (else none of them)
};

/// An external force on one grain [N] (the perturbation).
struct PointForce {
  int grain = -1;
  double fx = 0.0, fy = 0.0;  ///< [N]
};

/// An external force on several grains (a line source): grain[i] gets (fx[i], fy[i]) [N].
struct ExternalLoad {
  std::vector<int> grain;
  std::vector<double> fx, fy;  ///< [N]
};

/// The time profile p(t) an external load is multiplied by [1]: a step (1 from t = 0 on), or, for
/// ricker_frequency f_c > 0, the Ricker wavelet p(t) = (1 − 2π² f_c² τ²) exp(−π² f_c² τ²) with
/// τ = t − 1.5/f_c (p(0) ≈ 1e-8 of its peak, 0 at t → ∞: the load leaves no static response).
struct Pulse {
  double ricker_frequency = 0.0;  ///< f_c [Hz]; 0 = the step
  bool step() const { return ricker_frequency <= 0.0; }
  double at(double t) const;  ///< p at time t [s]
};

/// The engine owns the contact network (the pair list and each pair's geometry and forces) and
/// the contact law, and keeps the network current; it is handed the grains.
class Engine {
 public:
  Engine(Grains& grains, Box box, const Material& material, EngineOptions options);

  /// Computes all contact forces and torques, plus the external forces, at the current state.
  /// Idempotent: the tangential springs are evaluated, not advanced (only step() advances them).
  void compute_forces();
  /// The net force on each grain (contacts plus the external forces) at the current positions,
  /// for a frictionless engine only, without the per-pair record: network() and what is read
  /// from it (pressure, energies, ⟨f⟩, residual aside) keep the last compute_forces() until the
  /// next. The same grain forces to round-off (f_n / r formed once), at about two thirds of the
  /// cost: the minimisers' inner loop.
  void compute_net_forces();
  /// One damped velocity-Verlet step; wall grains stay frozen.
  void step();
  /// Runs n steps, calling observe(step_index) every `every` steps if given.
  template <class Observer>
  void run(long n, long every, Observer&& observe) {
    for (long s = 0; s < n; ++s) {
      step();
      if (every > 0 && (steps_ % every) == 0) observe(steps_);
    }
  }

  /// Kinetic energy, translation + rotation, of the mobile grains [J].
  double kinetic_energy() const;
  /// Elastic energy of the normal springs of the touching pairs [J] (frictionless energy).
  double potential_energy() const;
  /// Largest |net force| on a mobile grain [N] (residual of force balance).
  double max_residual_force() const;
  /// Mean normal force over touching pairs [N].
  double mean_contact_force() const;
  /// Pressure (σ_xx + σ_yy)/2 of the whole box from the contact virial [N/m].
  double pressure() const;
  /// Virial stress of the whole box, compression positive [N/m]: σ = (1/A) Σ f⊗b.
  void box_stress(double& sxx, double& syy, double& sxy) const;
  /// Highest pair frequency √(k_n/m_red) over the current contacts [rad/s] (with none, at a
  /// typical half overlap, 1e-3 R if not given). FIRE's step limit; run timesteps come from the
  /// whole network's bound (safe_timestep, sim/stiffness.h).
  double max_pair_frequency(double typical_w = 0.0) const;

  void set_timestep(double dt) { opt_.dt = dt; }
  double timestep() const { return opt_.dt; }
  void set_point_forces(std::vector<PointForce> f) { external_ = std::move(f); }
  const std::vector<PointForce>& point_forces() const { return external_; }
  void set_box(const Box& b);
  void set_friction(double mu);  ///< switches μ_f, and the kernel, e.g. after preparation
  void rebuild_neighbors();

  Grains& grains() { return g_; }
  const Grains& grains() const { return g_; }
  const Box& box() const { return box_; }
  const HertzMindlin& law() const { return law_; }
  const Material& material() const { return material_; }
  const EngineOptions& options() const { return opt_; }
  /// The contacts at the last force evaluation (compute_forces or step).
  const ContactNetwork& network() const { return net_; }
  const NeighborList& neighbors() const { return net_.pairs; }
  NeighborList& neighbors() { return net_.pairs; }
  long steps() const { return steps_; }
  double time() const { return time_; }

 private:
  // The kernels, one instantiation per physics, picked once by choose_kernels() (no branch on a
  // scene flag per contact or grain).
  template <bool Friction, bool Dashpot>
  void evaluate_kernel(double slip_dt, bool commit, bool kick);
  template <bool Friction, bool Dashpot>
  void step_kernel();
  template <bool Rotation, bool Kick>
  void accumulate();
  void choose_kernels();

  Grains& g_;
  Box box_;
  Material material_;
  HertzMindlin law_;
  EngineOptions opt_;
  ContactNetwork net_;
  std::vector<double> prefactor_;  // per pair, (2/3) C_n R^{1/2} [N/m^{3/2}] (compute_net_forces)
  std::vector<PointForce> external_;
  long steps_ = 0;
  double time_ = 0.0;  // [s]
  void (Engine::*evaluate_)(double, bool, bool) = nullptr;
  void (Engine::*step_)() = nullptr;
};

}  // namespace granwave
