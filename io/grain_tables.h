#pragma once
/// Grain tables for OVITO and spreadsheets: extended XYZ and CSV, one row per grain, 17
/// significant digits.
#include <string>

#include "io/export_source.h"

namespace granwave::io {

/// Extended XYZ (OVITO, ASE): Lattice and pbc of the box, columns id, type (as in LAMMPS, see
/// io/lammps.h), pos (z = 0), radius [m], mass [kg]. A packing, or a run without grain snapshots:
/// one frame at the reference positions, a run adding disp, the final displacement [m]. A run
/// with grain snapshots: one frame per grain snapshot, Time [s] and step in its comment line,
/// pos the position then (reference + u) [m], with disp (u) [m], velo [m/s] and force_change [N]
/// (z 0; disp and velo are OVITO's names of Displacement and Velocity). Reads and writes one
/// frame at a time; `progress` after each.
void write_xyz(const std::string& path, const ExportSource& s, const FrameProgress& progress = {});
/// CSV: a packing as `granwave prepare --from` reads it (io/packing_io.h); a run adds the
/// columns ux, uy [m] of the final displacement (a table to read, not to import).
void write_csv(const std::string& path, const ExportSource& s);

}  // namespace granwave::io
