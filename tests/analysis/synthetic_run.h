#pragma once
// The synthetic run.h5 of the analysis tests: known static field, arrival times and events.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "analysis/ensemble.h"
#include "probes/events.h"

namespace granwave::test {

/// A synthetic run.h5 written through the recorder's writer (io/run_file.h): /static is an elastic strip
/// solution (analysis/elastic.h) plus Gaussian noise; each probe sees a step response whose front
/// arrives at distance/c after `delay`, overshoots to a peak A, relaxes to B, rises again at the
/// reflection off the wall on its side (distance + 2·wall distance)/c, and settles (B'), with a
/// damped oscillation at `oscillation_frequency`. The events of the online detector
/// (probes/events.h, with the recorder's context: t0 = 0, σ(t0) = 0, distance, wall distance, sign
/// +1 below the downward force and −1 above) are stored in /events, preceded by `perturb` and
/// followed by `equilibrium`.
struct SyntheticRun {
  std::string scene_text = "name = \"synthetic\"\nseed = 1\n";  ///< stored as the root @scene
  long seed = 1;
  double lx = 41.0;                 ///< [l] period; the grid is probes::make_periodic_grid's (seam columns clipped
                                    ///<     unless lx is an odd integer); a contact crosses the seam
  double cell = 0.5e-3;             ///< [m]
  double strip_height = 40.0;       ///< [l] wall to wall
  double force_height = 20.0;       ///< [l] force above the bottom wall
  double nu = 0.28;                 ///< [1] of the stored elastic field
  bool rough = true;                ///< walls of the stored field; friction is 0.3 if rough, else 0
  double load_width = 0.5;          ///< [l]
  double force = 1e-6;              ///< [N] downward
  double noise = 0.0;               ///< [1] standard deviation of the noise on σ·l/f
  std::uint64_t noise_seed = 7;
  std::vector<std::pair<double, double>> probes = {{1, -2}, {1, -4}, {1, -6}, {1, -8}};  ///< [l]
  double wave_speed = 300.0;        ///< [m/s]
  double delay = 2e-6;              ///< [s] intercept of arrival time against distance
  double dt = 5e-8;                 ///< [s] sampling interval
  int samples = 4000;               ///< [1] (t = 0 … (samples − 1)·dt)
  double rise_time = 3e-7;          ///< [s] width of the front
  double relax_time = 5e-6;         ///< [s] relaxation after A and A'
  double oscillation_frequency = 5e5;  ///< [Hz]
  double oscillation_amplitude = 0.15;  ///< [1] relative to the static value
  double oscillation_decay = 3e-5;  ///< [s]
  probes::EventRules rules;         ///< of the online detector that makes the stored events
  bool store_events = true;
  double event_shift = 0.0;         ///< [s] added to the stored A times (to test a mismatch)
  std::string status = "complete";
};

/// Writes `path` (atomically); returns the stored static field per unit force (before noise).
analysis::ResponseField write_synthetic_run(const std::string& path, const SyntheticRun& spec);

}  // namespace granwave::test
