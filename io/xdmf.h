#pragma once
/// XDMF (eXtensible Data Model and Format) descriptions of a run.h5 and an analysis.h5, so
/// ParaView (any of its XDMF readers) opens a run as a time series: the XML points into the
/// HDF5 file (only the grains' indices and reference positions are written inline).
#include <string>

namespace granwave::io {

/// Writes `xdmf_path` describing `run_h5` (a complete run of io/run_file.h's layout, referred to
/// by its path relative to the XDMF file's folder), in a form each of ParaView's XDMF readers
/// (the legacy one and Xdmf3's) reads alike (docs/formats.md#runxdmf-and-analysisxdmf):
///   - "snapshots": a temporal collection, one step per /snapshots/time [s], each holding
///       "stress": the snapshot's /snapshots/sigma_xx, sigma_yy, sigma_xy [N/m] as cell data on
///         the coarse-graining cells (a 3DCoRectMesh one cell thick, z from −l to 0, whose nodes
///         are the cell edges: origin_{x,y} + (ix_min, iy_min)·l − l/2 [m], spacing l);
///       "grains" (with grain snapshots): the last grain snapshot taken by then as points at
///         /grain_snapshots/position [m] with radius, is_wall, the vectors displacement [m],
///         velocity [m/s], force_change [N] and its snapshot_time [s] (field data);
///       the final state, as below (Xdmf3 shows only the grids of the time asked for).
///   - the final state (at the top level of a run without snapshots): "static", the response
///     field /static/sigma_* and σ^ref /reference/sigma_* (as reference_sigma_*) [N/m] as cell
///     data on the same cells; "static_grains", the grains at their reference positions [m]
///     (inline: run.h5 keeps x and y apart) with radius, is_wall and the final ux, uy [m].
/// InputError naming the file if it lacks what it describes.
/// `h5_name` (if given) is the name the XML refers to instead: the final name of a file still
/// staged (io::ResultSet).
void write_run_xdmf(const std::string& run_h5, const std::string& xdmf_path, const std::string& h5_name = "");

/// Writes `xdmf_path` describing an analysis.h5: "statics", the analysed rows /statics/sigma_*
/// (σ·l/f [1]) as point data on the rectilinear mesh /statics/x, /statics/y (in l from the
/// force, y upward, z = 0: the profiles are samples at the column centroids of the analysed rows,
/// which skip the loaded row, not a field on cells), and one grid per elastic reference
/// /elastic/<name>/sigma_* on /statics/x and its own rows /elastic/<name>/y.
void write_analysis_xdmf(const std::string& analysis_h5, const std::string& xdmf_path, const std::string& h5_name = "");

}  // namespace granwave::io
