#pragma once
/// What `granwave export` reads from a packing.h5 or a run.h5: the grains, the box, the contacts
/// of the reference state and, for a run, the final response, the grain snapshots and what a
/// LAMMPS rerun needs.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "io/run_file.h"
#include "sim/box.h"
#include "sim/contact_law.h"
#include "sim/grains.h"
#include "sim/run_spec.h"

namespace granwave::io {

/// The grain snapshots of a run (run.h5 /grain_snapshots), read one frame at a time so that an
/// export holds one frame (O(N)) however many the run recorded.
struct GrainFrames {
  std::vector<double> time;        ///< [s] of each frame
  std::vector<std::int64_t> step;  ///< the run's step of each frame
  std::function<GrainState(std::size_t)> read;  ///< frame k: position, u, velocity, force change
  std::size_t size() const { return time.size(); }
};

/// Called by a writer of frames after each frame: (frames written, frames in all).
using FrameProgress = std::function<void(std::size_t done, std::size_t total)>;

/// The final state of a run (run.h5 /static), its grain snapshots and its run parameters (root
/// attributes, scene).
struct RunState {
  std::vector<double> ux, uy;    ///< final displacement per grain [m]
  std::vector<double> dfn, dft;  ///< final change of normal / tangential force per contact [N]
  int force_grain = -1;          ///< index of the loaded grain
  double force_x = 0.0, force_y = 0.0;  ///< point force [N]
  double timestep = 0.0;         ///< [s]
  long steps = 0;                ///< steps the run took (its last event) [1]
  RunSpec spec;                  ///< friction, damping γ and γ_r [1/s], ... (the run's scene)
  GrainFrames frames;            ///< empty unless the run recorded grain snapshots
};

struct ExportSource {
  std::string path;              ///< the file read
  Grains grains;                 ///< x, y, radius [m], mass [kg], is_wall (at rest)
  Box box;
  Material material;             ///< G [Pa], ν, ρ [kg/m³]
  std::vector<int> ci, cj;       ///< reference contacts (touching pairs), i < j
  std::vector<double> fn;        ///< their normal force [N]
  std::optional<RunState> run;   ///< set for a run.h5
};

/// The run's grain snapshots, or null for a packing or a run without them (exported as one frame).
inline const GrainFrames* grain_frames(const ExportSource& s) {
  return s.run && s.run->frames.size() > 0 ? &s.run->frames : nullptr;
}

/// Reads a packing.h5. InputError naming the file if it is not one.
ExportSource read_packing_source(const std::string& path);
/// Reads a run.h5 recorded with the scene's `material` and `run` keys (parsed from its root
/// attribute `scene` by the caller): masses from the density, the run parameters from the file's
/// attributes and `run`.
ExportSource read_run_source(const std::string& path, const Material& material, const RunSpec& run);
/// "packing", "run" or "analysis" from what the HDF5 file holds; InputError naming it otherwise.
std::string granwave_file_kind(const std::string& path);

}  // namespace granwave::io
