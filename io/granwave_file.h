#pragma once
/// What is asked of any granwave HDF5 file before one of the format readers reads it: which of
/// the formats it is, the provenance its root carries (write_provenance, io/packing_io.h, and each
/// writer's own), and whether every chunk's checksum holds.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace granwave::io {

/// The frames of positions, each file's `position_frame` attribute (docs/formats.md): grain
/// positions in m from the box's corner, and positions in l from the force where `cell_attr`
/// names the attribute that holds l [m].
inline const std::string box_frame =
    "x, y [m] from the box's lower-left corner, y upward; x periodic with period Lx (/box)";
inline std::string force_frame(const std::string& cell_attr) {
  return "x, y [l] from the point of application of the force (the centre of the perturbed grain), y upward; "
         "l = the coarse-graining cell side, " + cell_attr + " [m]";
}

/// The formats told apart by the group only each has.
enum class FileKind {
  packing,   ///< packing.h5: /grains/x (io/packing_io.h)
  run,       ///< run.h5: /reference/x (io/run_file.h)
  analysis,  ///< analysis.h5: /statics (io/analysis_file.h)
  other,     ///< none of them (a checkpoint, trade.h5, elastic.h5, another program's file)
};
/// InputError naming `path` if it is not a readable HDF5 file.
FileKind file_kind(const std::string& path);

/// The provenance root attributes of a granwave file; those it lacks are empty.
struct StoredProvenance {
  std::optional<std::string> granwave_version, git_hash, scene_name, scene_text, command;
  std::optional<double> seed;
};
StoredProvenance read_provenance(const std::string& path);

/// One dataset of a file as `granwave info` lists it.
struct DatasetEntry {
  std::string name;                ///< full path, "/probes/sigma_yy"
  std::vector<std::size_t> shape;  ///< slowest first, as h5py's .shape (empty: a scalar)
  std::string type;                ///< "float", "integer", "string" or "other"
  std::string unit, description;   ///< its attributes (empty where missing)
  std::vector<std::string> scales; ///< per dimension, the name of its dimension scale (empty: none)
};
/// Every dataset of `path`, in name order (h5ls -r's list, with units).
std::vector<DatasetEntry> list_datasets(const std::string& path);

/// Reads every dataset of `path` once, so each chunk's checksum is verified (h5::File
/// verify_all_datasets); returns how many datasets were read.
std::size_t verify_checksums(const std::string& path);

}  // namespace granwave::io
