#pragma once
/// What is asked of any granwave HDF5 file before one of the format readers reads it: which of
/// the formats it is, the provenance its root carries (write_provenance, io/packing_io.h, and each
/// writer's own), and whether every chunk's checksum holds.
#include <cstddef>
#include <optional>
#include <string>

namespace granwave::io {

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

/// Reads every dataset of `path` once, so each chunk's checksum is verified (h5::File
/// verify_all_datasets); returns how many datasets were read.
std::size_t verify_checksums(const std::string& path);

}  // namespace granwave::io
