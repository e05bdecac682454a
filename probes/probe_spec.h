#pragma once
/// What a scene's `probes` and `events` keys set for the online observation (run/scene.h parses
/// them; SI, with defaults).
#include <string>

namespace granwave {

/// Probe cells and snapshots (DESIGN §4).
struct ProbeSpec {
  double cell = 0.5e-3;               ///< coarse-graining cell side l [m]
  std::string positions = "1,-2;1,-4;1,-6;1,-8";  ///< probe cells "x,y;x,y" in units of l from the force
  int every = 10;                     ///< sample the probes every k steps [1]
  int snapshot_every = 0;             ///< whole-field snapshot every m steps; 0 = none [1]
  int grain_snapshot_every = 0;       ///< every grain's state with every k-th field snapshot; 0 = none [1]
  double snapshot_until = 50e-6;      ///< no snapshots after this time: the wave is gone by then [s]
  int wave_every = 0;                 ///< wave field (probes/wave_field.h) every k steps; 0 = none [1]
  double wave_until = 50e-6;          ///< no wave field samples after this time [s]
  int wave_bins = 0;                  ///< wave field bins along x; 0 = default_wave_bins [1]
};

/// Rules of the online event detector (probes/events.h documents each rule).
struct EventSpec {
  double arrival_fraction = 0.1;   ///< front arrival: fraction of the peak deviation [1]
  double noise_factor = 5.0;       ///< threshold in units of the noise standard deviation [1]
  double threshold = 1e-3;         ///< smallest deviation that is a front, as a fraction of f/l [1]
  double peak_window = 2e-6;       ///< a maximum must stand this long [s]
  double settle_window = 4e-6;     ///< skipped after a maximum before following the relaxation [s]
  double smooth_window = 2e-6;     ///< moving mean used for B, B' and the reflected rise [s]
  double rise_fraction = 0.2;      ///< reflected front: rise above the minimum / (peak − minimum) [1]
  double arrival_tolerance = 0.3;  ///< fronts not looked for before (1 − tol)·expected time [1]
};

}  // namespace granwave
