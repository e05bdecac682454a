#pragma once
/// XDMF (eXtensible Data Model and Format) descriptions of a run.h5, so ParaView (its XDMF
/// readers) opens a run as a time series without a copy of the data: the XML points into run.h5.
#include <string>

namespace granwave::io {

/// Writes `xdmf_path` describing `run_h5` (a complete run of io/run_file.h's layout, referred to
/// by its path relative to the XDMF file's folder):
///   - "stress": the snapshots /snapshots/sigma_xx, sigma_yy, sigma_xy (S, ny, nx) [N/m] as a
///     temporal collection, one grid per snapshot with its time (/snapshots/time [s]), each a
///     HyperSlab of the dataset. Values sit on the nodes of a 3DCoRectMesh of one layer (z = 0)
///     at the cell centres, origin_{x,y} + (ix_min, iy_min)·l [m], spacing l.
///   - "static": the final response field /static/sigma_* and the reference stress
///     /reference/sigma_* (as reference_sigma_*) [N/m] on the same mesh.
///   - "grains": the reference grains as points (/reference/x, y [m]) with radius [m], is_wall,
///     the final displacement /static/ux, uy [m] and its vector u (z = 0).
///   - "grain_snapshots": a temporal collection of the grains as points at their positions then
///     (/grain_snapshots/position [m]) with radius, is_wall and the vectors displacement [m],
///     velocity [m/s] and force_change [N].
/// InputError naming the file if it lacks what it describes.
/// `h5_name` (if given) is the name the XML refers to instead: the final name of a file still
/// staged (io::ResultSet).
void write_run_xdmf(const std::string& run_h5, const std::string& xdmf_path, const std::string& h5_name = "");

/// Writes `xdmf_path` describing an analysis.h5: "statics", the analysed rows /statics/sigma_*
/// (σ·l/f [1/l]) on the rectilinear mesh /statics/x, /statics/y (in l from the force, y upward,
/// z = 0), and one grid per elastic reference /elastic/<name>/sigma_* on /statics/x and its own
/// rows /elastic/<name>/y.
void write_analysis_xdmf(const std::string& analysis_h5, const std::string& xdmf_path, const std::string& h5_name = "");

}  // namespace granwave::io
