#pragma once
/// What `granwave export` reads from a packing.h5 or a run.h5: the grains, the box, the contacts
/// of the reference state and, for a run, the final response and what a LAMMPS rerun needs.
#include <optional>
#include <string>
#include <vector>

#include "sim/box.h"
#include "sim/contact_law.h"
#include "sim/grains.h"
#include "sim/run_spec.h"

namespace granwave::io {

/// The final state of a run (run.h5 /static) and its run parameters (root attributes, scene).
struct RunState {
  std::vector<double> ux, uy;    ///< final displacement per grain [m]
  std::vector<double> dfn, dft;  ///< final change of normal / tangential force per contact [N]
  int force_grain = -1;          ///< index of the loaded grain
  double force_x = 0.0, force_y = 0.0;  ///< point force [N]
  double timestep = 0.0;         ///< [s]
  long steps = 0;                ///< steps the run took (its last event) [-]
  RunSpec spec;                  ///< friction, damping γ and γ_r [1/s], ... (the run's scene)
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

/// Reads a packing.h5. InputError naming the file if it is not one.
ExportSource read_packing_source(const std::string& path);
/// Reads a run.h5 recorded with the scene's `material` and `run` keys (parsed from its root
/// attribute `scene` by the caller): masses from the density, the run parameters from the file's
/// attributes and `run`.
ExportSource read_run_source(const std::string& path, const Material& material, const RunSpec& run);
/// "packing", "run" or "analysis" from what the HDF5 file holds; InputError naming it otherwise.
std::string granwave_file_kind(const std::string& path);

}  // namespace granwave::io
