#pragma once
/// The perturbed dynamics written for the response itself (DESIGN §3 "Perturbation").
///
/// The state is the displacement u = x − x_ref from the reference packing, not the positions, and
/// every contact force is evaluated as its change from the reference, with formulas that never
/// subtract two large numbers ((1+x)^{3/2} − 1 from one square root for the Hertz law, exact
/// differences for the branch length and the normal: sim/contacts.h). A perturbation of 1e-8 ⟨f⟩
/// keeps as many digits as one of 1e-2, the recorded response is exactly zero for f = 0, and the
/// tiny residual forces of the reference state (≤ 1e-10 ⟨f⟩) do not leak into the response. The
/// dynamics are the full nonlinear ones (new contacts, opening, Coulomb sliding), so large forces
/// are valid too.
#include <cstdint>
#include <vector>

#include "sim/box.h"
#include "sim/contact_law.h"
#include "sim/engine.h"
#include "sim/grains.h"
#include "sim/neighbor_list.h"
#include "sim/spring_state.h"
#include "sim/static_solve.h"

namespace granwave {

// The evaluators (sim/contacts.h), named here only: the kernels live in response.cpp.
struct PairSet;
struct ReferencePairs;
template <bool Friction, bool Dashpot, bool Count>
struct ResponseContact;

/// One contact's response, for the stress: the change of the dyad f⊗b [N·m].
struct DyadChange {
  int a, b;                ///< grains (branch a → b)
  double txx, tyy, txy;    ///< Δ(f ⊗ b) components, σ_xy symmetrised [N·m]
};

class ResponseEngine {
 public:
  /// `reference` must be at rest and in equilibrium; it is copied, and never changes.
  ResponseEngine(const Grains& reference, const Box& box, const Material& material, EngineOptions options);

  /// The reference's prepared tangential springs (a frictional preparation, Packing::springs),
  /// before the first step: the reference is in equilibrium with them, and the committed springs
  /// are from then on their change; the reference network's f_t become them. Needs friction on.
  void set_reference_springs(const std::vector<TangentialSpring>& springs);
  const std::vector<TangentialSpring>& reference_springs() const { return springs_ref_; }

  void set_point_force(const PointForce& f) { force_ = f; }
  const PointForce& point_force() const { return force_; }
  /// A load on several grains times the time profile `pulse`, evaluated at the time the forces
  /// are for (instead of, or besides, the point force). Before the first step.
  void set_external_load(const ExternalLoad& load, const Pulse& pulse);
  const Pulse& pulse() const { return pulse_; }

  /// Response forces on every grain: contact force changes plus the point force and the external
  /// load at time(). Idempotent:
  /// tangential springs are evaluated, not advanced (only step() advances them).
  void compute_forces();
  /// `count` damped velocity-Verlet steps of the response (wall grains stay at u = 0), in one
  /// team of threads: the same bits as `count` calls of step(1).
  void step(long count = 1);

  /// Loads the static solve's displacement (velocities zero) and from then on evaluates every
  /// force to first order in u over the solve's network: the reference contacts between grains
  /// it kept, with the stiffness K was built from (Hertz k_n, the −f/r term of the turning
  /// normal, sticking Mindlin springs). So the forces are exactly K u − f and balance to round-off,
  /// no contact opens or closes, and the response per unit force does not depend on f.
  void set_linear_response(const StaticSolution& s);
  bool linear() const { return linear_; }
  /// What the linear response would miss, over every force evaluation of the nonlinear dynamics:
  /// the force by which the linear law would be off at a reference contact that opened (the
  /// tension it would keep), at a contact the Coulomb cap limited (what the cap took off), at a
  /// gap that closed (the new force). Counted in contact-evaluations when above the floor [N]
  /// (set_nonlinear_floor), and the largest of them.
  using NonlinearCount = NonlinearTally;
  const NonlinearCount& nonlinear_count() const { return nonlinear_; }
  /// Counts from now on (until then nothing is counted: the tally costs ~5 % of a pair loop, and
  /// only the hybrid method reads it).
  void set_nonlinear_floor(double newtons) {
    nonlinear_floor_ = newtons;
    count_nonlinear_ = true;
    choose_kernels();
  }
  /// How the full nonlinear law would differ at the current u, for the linear regime's validity:
  /// contacts of the network that would open or slide (|f_t| > μ f_n), gaps that would close.
  struct LinearValidity {
    int opened = 0, sliding = 0, closed = 0;
  };
  LinearValidity linear_validity() const;

  double kinetic_energy() const;          ///< of the response [J]
  double max_residual_force() const;      ///< largest |response force| on a mobile grain [N]
  /// The work done by the external forces [J]: f · u of the forced grain and of every loaded grain
  /// for a constant force; for a pulse the force's work integrated over the steps (trapezoid rule
  /// over each step's displacement, ∫ f(t) · du).
  double work_done() const;
  double max_overlap_ratio() const;       ///< largest w / R over contacts (stability check) [1]
  /// Sum over wall grains of the response force they receive from the mobile grains [N].
  void wall_forces(double& bottom_fx, double& bottom_fy, double& top_fx, double& top_fy) const;
  /// Changes of f⊗b of every pair that carries force in the reference or now.
  void dyad_changes(std::vector<DyadChange>& out) const;
  /// The same for the pairs whose first grain is one of `grains` (increasing), in the same order,
  /// at the cost of those pairs only (the probes' neighbourhood, sampled every few steps).
  void dyad_changes(std::vector<DyadChange>& out, const std::vector<int>& grains) const;
  /// Change of normal and tangential force per reference neighbour pair [N] (tangential: from the
  /// prepared spring, zero after a frictionless preparation).
  const std::vector<double>& normal_force_change() const { return dfn_; }
  const std::vector<double>& tangential_force() const { return ft_committed_ ? nl_.ft : ft_; }

  const Grains& reference() const { return ref_; }
  /// The contacts of the reference (contact_network at x_ref with the engine's skin and law, the
  /// prepared springs once set): fixed for the engine's life, whatever pair list the response
  /// builds later.
  const ContactNetwork& reference_network() const { return ref_net_; }
  const Box& box() const { return box_; }
  const NeighborList& neighbors() const { return nl_; }
  const HertzMindlin& law() const { return law_; }
  double timestep() const { return opt_.dt; }
  /// The largest timestep velocity Verlet is stable at on the reference network: 2 / ω_max, ω_max
  /// its frequency bound (safe_timestep at dt_safety = 1/π, sim/stiffness.h) [s].
  double stability_bound() const;
  void set_timestep(double dt) { opt_.dt = dt; }
  double damping() const { return opt_.damping; }
  bool friction() const { return opt_.friction; }
  long steps() const { return steps_; }
  double time() const { return time_; }

  std::vector<double> ux, uy, theta;  ///< displacement [m], rotation [rad]
  std::vector<double> vx, vy, omega;  ///< velocity [m/s], angular velocity [rad/s]
  std::vector<double> fx, fy, torque; ///< response force [N], torque [N·m]

  /// The parts of step(), one parallel region each, for the micro-benchmarks
  /// (bench/bench_response.cpp): not a step by themselves, and part_pair_forces neither advances
  /// the springs nor counts (no dashpot).
  void part_kick_drift();
  void part_pair_forces();
  void part_accumulate();

  // ---- Save and restore (granwave run --resume) ----
  /// Everything step() reads or writes, so a restored engine continues bit for bit.
  struct State {
    long steps = 0;
    double time = 0.0;  ///< [s]
    std::vector<double> ux, uy, theta, vx, vy, omega, fx, fy, torque;  ///< per grain, SI as above
    std::vector<double> ux_built, uy_built;  ///< u at the last pair-list build [m]
    std::vector<int> pair_i, pair_j;         ///< that pair list (checked after the rebuild)
    std::vector<double> spring;              ///< committed tangential springs per pair [N]
    std::vector<double> dfx, dfy, tqa, tqb, dfn, ft;  ///< last evaluated pair forces [N], torques [N·m]
    NonlinearCount nonlinear;                ///< nonlinear_count() so far
  };
  State save_state() const;
  /// Rebuilds the pair list at the saved ux_built (so it is the list the run had, not one built
  /// at u) and takes the saved state. Throws InputError if the state does not fit this engine.
  void restore_state(const State& s);

 private:
  // The kernels, one instantiation per physics, picked once by choose_kernels() (no branch on a
  // scene flag per contact or grain): Linear = first order over the static network.
  template <bool Linear, bool Friction, bool Dashpot, bool Count>
  void evaluate_kernel(double slip_dt, bool commit, bool kick);
  template <bool Linear, bool Friction, bool Dashpot, bool Count>
  void step_kernel(long count);
  template <bool Linear, bool Friction, bool Dashpot, bool Count>
  auto kernel_contact(double slip_dt) const;
  template <class Tally>
  void count_nonlinear(const Tally& tally);
  template <bool Friction>
  auto pair_sink(bool commit);
  template <bool Friction, class Eval>
  void forces(const Eval& eval, bool commit, bool kick, double pulse);
  template <bool Friction, class Eval>
  void pair_pass(const Eval& eval, bool commit, typename Eval::Tally& tally);
  template <bool Rotation>
  double kick_drift();
  template <bool Rotation, bool Kick>
  void accumulate(double pulse);
  template <bool Friction, bool Dashpot, bool Count>
  ResponseContact<Friction, Dashpot, Count> nonlinear_contact(double slip_dt) const;
  PairSet pair_set() const;
  ReferencePairs reference_pairs() const;
  void choose_kernels();
  bool in_network(std::size_t p) const { return in_network_[p] != 0; }
  void add_dyad_change(std::size_t p, std::vector<DyadChange>& out) const;
  void set_inverse_masses();
  /// The pair list from the current positions; `stoppable` only outside a step (the constructor).
  void rebuild(bool stoppable = false);

  Grains ref_;
  Box box_;
  Material material_;
  HertzMindlin law_;
  EngineOptions opt_;
  ContactNetwork ref_net_;  // the reference contacts (reference_network)
  NeighborList nl_;
  PointForce force_;
  // The external load per grain (empty: none) [N], its profile, and for a pulse the work it did
  // per grain [J] with the force [N] and displacement [m] at the last step, for the trapezoid.
  std::vector<double> load_fx_, load_fy_;
  Pulse pulse_;
  std::vector<double> load_work_, load_last_fx_, load_last_fy_, load_last_ux_, load_last_uy_;
  // Reference quantities per pair (ReferencePairs), computed once per build, and the response
  // per pair.
  std::vector<double> bx_, by_, r_, inv_r_, wref_, inv_w_, fnref_, ktref_, inv_reff_, ftref_;
  std::vector<TangentialSpring> springs_ref_;  // the reference's prepared springs, by grain pair
  std::vector<std::uint8_t> in_network_;  // 1: a reference contact of the linear network
  std::vector<double> dfx_, dfy_, tqa_, tqb_, dfn_, ft_;
  bool ft_committed_ = false;  // the last evaluation committed its tangential forces: they are nl_.ft
  std::vector<double> ux_built_, uy_built_;
  std::vector<double> inv_mass_, inv_inertia_;  // 1 / mass [1/kg], 1 / inertia [1/(kg·m²)], at the first step
  NonlinearCount nonlinear_;
  double nonlinear_floor_ = 0.0;      // [N]
  bool linear_ = false;               // forces to first order over the static network
  bool count_nonlinear_ = false;      // the kernels count what the linear law would miss
  std::vector<std::uint8_t> dropped_; // grains out of that network
  long steps_ = 0;
  double time_ = 0.0;
  void (ResponseEngine::*evaluate_)(double, bool, bool) = nullptr;
  void (ResponseEngine::*step_)(long) = nullptr;
};

}  // namespace granwave
