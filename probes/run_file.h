#pragma once
/// The layout of `run.h5` (DESIGN §5), in one place for its writer (the recorder) and its readers
/// (analyze, render, figures). Every dataset carries `units` and `description` attributes; the root
/// carries the provenance (io/packing_io.h write_provenance) and `status`.
///
///   /                     attrs: granwave_version, git_hash, scene_name, scene (resolved TOML), seed,
///                                command, status = "complete" | "interrupted" | "unstable",
///                                force_grain (index), force_x_N, force_y_N, mean_force_N,
///                                timestep_s, friction [-], damping_per_s, force_amplitude [-],
///                                static_solve_s (wall time of the static solve, when there was one)
///                                (the suffix is the unit, as in packing.h5; earlier files with the
///                                bare names force_x, force_y, mean_force, timestep, damping are read)
///   /reference/x, y, radius [m], is_wall [1]       the reference packing (grains)
///   /reference/contact_i, contact_j [1], fn [N]    reference contacts (touching pairs)
///   /grid                 attrs: cell [m], origin_x, origin_y [m] (centre of the perturbed grain),
///                                ix_min, iy_min, nx, ny [1], lx, ly [m] (box); cell (ix, iy) is centred at
///                                origin + (ix, iy)·cell, so coordinates in units of l are (ix, iy)
///   /box                  [Lx, Ly] [m]
///   /probes/position      P×2 [l]   probe cells (x, y) in units of l from the force, y upward
///   /probes/time          T×1 [s]   sample times (t = 0: force switched on)
///   /probes/step          T×1 [1]
///   /probes/sigma_xx, sigma_yy, sigma_xy   T×P [N/m]  response σ = σ^per − σ^ref, compression > 0
///   /probes/kinetic_energy T×1 [J]
///   /snapshots/time       S×1 [s];  /snapshots/sigma_xx, sigma_yy, sigma_xy  S×(ny·nx) [N/m], row-major
///                         (iy − iy_min)·nx + (ix − ix_min)
///   /static/sigma_xx, sigma_yy, sigma_xy   ny×nx [N/m]  final response field
///   /static/ux, uy        N [m]     final displacement of every grain
///   /static/dfn, dft      C [N]     final change of normal / tangential force per reference contact
///   /events/kind, rule, unit  E strings; /events/step [1], time [s], probe [1] (−1: none), value [unit]
///   /resume               (run.interrupted.h5 and run.checkpoint.h5 only) what `run --resume` needs:
///                         attrs threads, step, time [s], max_work, max_ke [J], reference_hash;
///                         /resume/engine/* the ResponseEngine::State (u, v, θ, ω, forces, the pair
///                         list and u where it was built, springs); /resume/events/* the events so
///                         far (before the detectors were finished). A checkpoint holds the
///                         provenance, /probes and /snapshots as far as recorded, and /resume.
///
/// Files: run.h5 (complete), run.<status>.h5 otherwise, never replacing a complete run.h5;
/// events.jsonl likewise (events.<status>.jsonl). Every dataset with data is chunked with a
/// Fletcher32 checksum.
#include <string>

namespace granwave::run_file {
inline const std::string status_complete = "complete";
inline const std::string status_interrupted = "interrupted";
inline const std::string status_unstable = "unstable";
}  // namespace granwave::run_file
