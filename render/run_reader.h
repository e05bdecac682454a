#pragma once
/// Reads the granwave files the pictures are drawn from — packing.h5 and run.h5 (DESIGN §5; run.h5
/// through io/run_file.h's reader) — into the render library's plain structs. Nothing here draws; the
/// readers only look at the files (STYLE practice 7) and throw InputError naming the file and
/// the dataset when something is missing or inconsistent.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "io/run_file.h"
#include "render/cell_field.h"
#include "render/packing2d.h"

namespace granwave::render {

/// What a granwave HDF5 file holds.
enum class FileKind { packing, run };

/// packing.h5 has /grains, run.h5 has /reference. Throws InputError for a missing file, a
/// file that is not HDF5, or an HDF5 file that is neither.
FileKind detect_file_kind(const std::string& path);

/// A component of the 2D response stress tensor.
enum class StressComponent { xx, yy, xy };

/// "sigma_xx", "sigma_yy", "sigma_xy" (the dataset names of run.h5).
const char* component_name(StressComponent c);
/// The symbol in font markup, e.g. "σ_{yy}".
std::string component_symbol(StressComponent c);
/// Colour-bar title with units, e.g. "σ_{yy} response [N/m]" (font markup).
std::string component_title(StressComponent c);
/// Parses "sigma_yy" (also "yy"); throws InputError listing the choices otherwise.
StressComponent parse_component(const std::string& name);

/// The reference packing of packing.h5 (/grains, /box, /contacts), periodic in x.
Packing2D read_packing_picture(const std::string& path);

/// The response grid of run.h5 (/grid): cell (ix, iy) is centred at origin + (ix, iy)·cell.
struct ResponseGrid {
  double cell = 0.0;                      ///< [m] side l
  double origin_x = 0.0, origin_y = 0.0;  ///< [m] centre of cell (0, 0): the perturbed grain
  int ix_min = 0, iy_min = 0;
  int nx = 0, ny = 0;
  std::size_t size() const { return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny); }
  /// The cells as a CellField (in metres) holding `values` (row-major, ny × nx).
  CellField field(std::vector<double> values) const;
};

/// A run.h5 opened for reading. Snapshots are read one at a time, so a long run with a large
/// grid never has to fit in memory at once.
class RunReader {
 public:
  /// Opens `path`; throws InputError unless it is a run.h5 of this layout (io::RunFile).
  explicit RunReader(const std::string& path);

  const std::string& path() const { return path_; }
  /// Root attributes (empty when absent).
  std::string scene_name() const;
  std::string scene_text() const;
  std::string status() const;
  /// The grain the point force acts on (root attribute force_grain), if recorded.
  std::optional<std::size_t> force_grain() const;

  const ResponseGrid& grid() const { return grid_; }

  /// The reference packing with its contacts and forces (/reference) in the box /box.
  /// `box_note` says where the box came from.
  Packing2D reference(std::string* box_note = nullptr) const;

  /// Whether the final state (/static) is present (an interrupted run may lack it).
  bool has_static_field() const;
  bool has_force_changes() const;
  /// The final response field (/static/sigma_*).
  CellField static_field(StressComponent c) const;
  /// δf_n per reference contact (/static/dfn with /reference/contact_i, contact_j).
  std::vector<ContactChange> force_changes() const;

  /// Number of stored snapshots (0 without /snapshots).
  std::size_t snapshot_count() const { return file_.snapshot_times().size(); }
  /// [s] time of each snapshot.
  const std::vector<double>& snapshot_times() const { return file_.snapshot_times(); }
  /// Snapshot k of one component, read alone from the file.
  CellField snapshot(std::size_t k, StressComponent c) const;
  /// Snapshot k's values only (row-major ny × nx), into `out` (resized).
  void read_snapshot_values(std::size_t k, StressComponent c, std::vector<double>& out) const;

 private:
  std::string path_;
  io::RunFile file_;
  ResponseGrid grid_;
};

}  // namespace granwave::render
