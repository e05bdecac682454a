#pragma once
/// What a scene's `run` keys set (run/scene.h parses them; SI, with defaults).
#include <string>

namespace granwave {

/// How a run reaches its final state (key run.method, named by the words in the comments).
enum class RunMethod {
  dynamic,       ///< "dynamic": the transient (nonlinear, damped) to equilibrium
  static_solve,  ///< "static": the direct solve K u = f (linear, no transient)
  hybrid,        ///< "hybrid": the transient, then the final state by the solve
  linear,        ///< "linear": the linearised transient (K fixed, sim/linear_dynamics.h), then the
                 ///< final state by the solve
};

/// The transient run (DESIGN §3): walls, friction, damping, the point force, stopping rules.
struct RunSpec {
  RunMethod method = RunMethod::dynamic;
  double record_time = 0.0;           ///< hybrid, linear: transient recorded up to this time; 0 = until
                                      ///< every probe has its B' event [s]
  double friction = 0.3;              ///< μ_f switched on for the run [1]
  double timestep = 0.0;              ///< [s]; 0 = derived from dt_safety
  double dt_safety = 0.1;             ///< dt = dt_safety · 2π/ω_max, ω_max the contact network's
                                      ///< frequency bound (safe_timestep, sim/stiffness.h) [1]
  double damping = 2e4;               ///< γ, global viscous damping on translation [1/s]
  double damping_rot = 2e4;           ///< γ_r, on rotation [1/s]
  double normal_dashpot = 0.0;        ///< contact dashpot, fraction of critical [1]
  double force_amplitude = 1e-6;      ///< f / ⟨f⟩ of the point force [1]
  double force_angle = -90.0;         ///< direction of the point force from +x, −90 = downward [deg]
  int force_grain = -1;               ///< grain index; −1 = the mobile grain nearest the centre
  std::string source = "point";       ///< "point" (the force grain) or "row" (the grains of one row)
  double source_row = 0.0;            ///< row: its height above the force grain [l = probes.cell]
  int source_mode = 0;                ///< row: m of the profile cos(2π m (x − x_force)/L_x), 0 = uniform [1]
  std::string source_pulse = "step";  ///< "step" (on from t = 0) or "ricker" (a Ricker wavelet)
  double source_frequency = 0.0;      ///< ricker: the centre frequency f_c [Hz]
  double max_time = 2e-3;             ///< stop after this simulated time [s]
  double kinetic_tolerance = 1e-8;    ///< equilibrium: kinetic energy / its maximum in the run [1]
                                      ///< (grains sliding on contacts too weak to hold f creep at a
                                      ///< terminal velocity and leave a floor near 1e-9)
  double residual_tolerance = 1e-6;   ///< equilibrium: max residual response force / f below this [1]
  double checkpoint_every = 60.0;     ///< wall time between resume checkpoints [s]; 0 = none
};

}  // namespace granwave
