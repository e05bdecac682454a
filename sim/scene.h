#pragma once
/// The scene model: everything a scene file can set, SI throughout, with defaults. Each stage
/// reads the sections it needs. Parsing and validation live in cli/scene.cpp (one place).
#include <cstdint>
#include <string>

#include "sim/contact_law.h"
#include "sim/prepare.h"

namespace granwave {

/// The transient run (DESIGN §3): walls, friction, damping, the point force, stopping rules.
struct RunSpec {
  std::string method = "dynamic";     ///< "dynamic": the transient (nonlinear, damped) to equilibrium;
                                      ///< "static": the direct solve K u = f (linear, no transient);
                                      ///< "hybrid": the transient, then the final state by the solve
  double record_time = 0.0;           ///< hybrid: transient recorded up to this time; 0 = until
                                      ///< every probe has its B' event [s]
  double friction = 0.3;              ///< μ_f switched on for the run [-]
  double timestep = 0.0;              ///< [s]; 0 = derived from dt_safety
  double dt_safety = 0.1;             ///< dt = dt_safety · 2π/ω_max, ω_max the contact network's
                                      ///< frequency bound (safe_timestep, sim/stiffness.h) [-]
  double damping = 2e4;               ///< γ, global viscous damping on translation [1/s]
  double damping_rot = 2e4;           ///< γ_r, on rotation [1/s]
  double normal_dashpot = 0.0;        ///< contact dashpot, fraction of critical [-]
  double force_amplitude = 1e-6;      ///< f / ⟨f⟩ of the point force [-]
  double force_angle = -90.0;         ///< direction of the point force from +x, −90 = downward [deg]
  int force_grain = -1;               ///< grain index; −1 = the mobile grain nearest the centre
  double max_time = 2e-3;             ///< stop after this simulated time [s]
  double kinetic_tolerance = 1e-8;    ///< equilibrium: kinetic energy / its maximum in the run [-]
                                      ///< (grains sliding on contacts too weak to hold f creep at a
                                      ///< terminal velocity and leave a floor near 1e-9)
  double residual_tolerance = 1e-6;   ///< equilibrium: max residual response force / f below this [-]
  double checkpoint_every = 60.0;     ///< wall time between resume checkpoints [s]; 0 = none
};

/// Probe cells and snapshots (DESIGN §4).
struct ProbeSpec {
  double cell = 0.5e-3;               ///< coarse-graining cell side l [m]
  std::string positions = "1,-2;1,-4;1,-6;1,-8";  ///< probe cells "x,y;x,y" in units of l from the force
  int every = 10;                     ///< sample the probes every k steps [-]
  int snapshot_every = 0;             ///< whole-field snapshot every m steps; 0 = none [-]
  int grain_snapshot_every = 0;       ///< every grain's state with every k-th field snapshot; 0 = none [-]
  double snapshot_until = 50e-6;      ///< no snapshots after this time: the wave is gone by then [s]
};

/// Rules of the online event detector (probes/events.h documents each rule).
struct EventSpec {
  double arrival_fraction = 0.1;   ///< front arrival: fraction of the peak deviation [-]
  double noise_factor = 5.0;       ///< threshold in units of the noise standard deviation [-]
  double threshold = 1e-3;         ///< smallest deviation that is a front, as a fraction of f/l [-]
  double peak_window = 2e-6;       ///< a maximum must stand this long [s]
  double settle_window = 4e-6;     ///< skipped after a maximum before following the relaxation [s]
  double smooth_window = 2e-6;     ///< moving mean used for B, B' and the reflected rise [s]
  double rise_fraction = 0.2;      ///< reflected front: rise above the minimum / (peak − minimum) [-]
  double arrival_tolerance = 0.3;  ///< fronts not looked for before (1 − tol)·expected time [-]
};

/// Analysis options (DESIGN §4).
struct AnalysisSpec {
  double elastic_nu = 0.28;           ///< Poisson ratio of the elastic reference [-]
  int realizations = 20;              ///< seeds for `granwave green` [-]
};

/// Rendering options.
struct RenderSpec {
  int width = 1024;                   ///< image width [px]
  int height = 1024;                  ///< image height [px]
  double percentile = 99.0;           ///< robust symmetric colour scale percentile [%]
};

/// A whole scene.
struct Scene {
  std::string name = "scene";         ///< names the output folder outputs/<name>/
  std::uint64_t seed = 1;             ///< random seed of the packing [-]
  int threads = 0;                    ///< OpenMP threads; 0 = all cores [-]
  Material material;
  PackingSpec packing;
  RunSpec run;
  ProbeSpec probes;
  EventSpec events;
  AnalysisSpec analysis;
  RenderSpec render;
};

}  // namespace granwave
