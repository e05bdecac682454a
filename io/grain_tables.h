#pragma once
/// Grain tables for OVITO and spreadsheets: extended XYZ and CSV, one row per grain, 17
/// significant digits.
#include <string>

#include "io/export_source.h"

namespace granwave::io {

/// Extended XYZ (OVITO, ASE): Lattice and pbc of the box, columns id, type (as in LAMMPS, see
/// io/lammps.h), pos (z = 0), radius [m], mass [kg]; for a run the final displacement u [m] (z 0).
void write_xyz(const std::string& path, const ExportSource& s);
/// CSV: a packing as `granwave prepare --from` reads it (io/packing_io.h); a run adds the
/// columns ux, uy [m] of the final displacement (a table to read, not to import).
void write_csv(const std::string& path, const ExportSource& s);

}  // namespace granwave::io
