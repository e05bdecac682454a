#pragma once
/// run.h5 (DESIGN §5): its layout, its one writer (the recorder and the test fixtures write
/// through it) and its one reader (analysis, render, export, info, figures' layout check).
///
/// Layout version 2 follows H5MD where it fits: every time series sits in a group with its own
/// `time` [s] and `step` (int64) datasets of the same length T, every dataset carries `unit` and
/// `description` attributes, counts and indices are integers, fields keep their shape. Strings are
/// variable-length UTF-8. Every axis of a series dataset is an HDF5 dimension scale of its group
/// (time; probe, axis; y, x; grain, axis), so xarray opens each series group with named axes.
/// `position_frame` on /reference, /grid, /grain_snapshots (m from the box's lower-left corner)
/// and /probes (l from the force) says what the positions are measured from.
///
///   /                      attrs: layout = "granwave run", layout_version = 2, granwave_version,
///                                 git_hash, scene_name, scene (resolved TOML), seed, command,
///                                 status = complete | interrupted | unstable, force_grain,
///                                 force_x_N, force_y_N, mean_force_N, timestep_s, friction,
///                                 damping_per_s, force_amplitude, static_solve_s (the suffix is the unit)
///   /box                   (2)        [m]   Lx (periodic), Ly
///   /grid                  attrs: cell [m], origin_x, origin_y [m] (centre of the perturbed grain),
///                                 ix_min, iy_min, nx, ny, lx, ly [m]; cell (ix, iy) is centred at
///                                 origin + (ix, iy)·cell
///   /reference/x, y, radius (N) [m];  is_wall (N) uint8;  contact_i, contact_j (C) int32;  fn (C) [N]
///   /reference/sigma_xx, sigma_yy, sigma_xy  (ny, nx) [N/m]  coarse-grained σ^ref, compression > 0
///   /probes/position       (P, 2)     [l]   probe cells (x, y) from the force, y upward
///   /probes/time (T) [s], step (T) int64;  sigma_xx, sigma_yy, sigma_xy (T, P) [N/m]
///                          (σ^per − σ^ref, compression > 0);  kinetic_energy (T) [J]
///                          probe (P) int64 0..P−1;  axis (2) strings "x", "y"
///   /snapshots/time (S) [s], step (S) int64;  sigma_xx, sigma_yy, sigma_xy (S, ny, nx) [N/m];
///                          y (ny), x (nx) [l] the cell centres from the force
///   /grain_snapshots/time (G) [s], step (G) int64;  grain (N) int64;  axis (2) "x", "y";
///                          position (G, N, 2) [m] (reference + u),
///                          displacement (G, N, 2) [m], velocity (G, N, 2) [m/s],
///                          force_change (G, N, 2) [N] (response force on each grain)
///   /wavefield/time (W) [s], step (W) int64;  values (W, wy, wx, 4) [m, m, m/s, m/s] the mobile
///                          grains' mean (ux, uy, vx, vy) per cell;  y (wy) [l] band centres from
///                          the force, y upward;  x (wx) [l] bin centres x − x_force in (−Lx/2, Lx/2]
///                          (bin order: 0, w, 2w, …, −w);  component (4) "ux", "uy", "vx", "vy";
///                          count (wy, wx) int32 grains per cell;  attrs bin_m, band_m, lx_m,
///                          damping [1/s], bulk, shear [N/m], density [kg/m²], c_l, c_t [m/s] (the
///                          packing's moduli, sim/modes.h), left_out, position_frame
///   /static/sigma_xx, sigma_yy, sigma_xy  (ny, nx) [N/m] final response field
///   /static/ux, uy (N) [m];  dfn, dft (C) [N] per reference contact
///   /events/kind, rule, unit (E) strings;  step (E) int64;  time (E) [s];  probe (E) int32 (−1: none);
///                          value (E) [its row's unit]
///   /resume                (run.interrupted.h5, run.checkpoint.h5) what `run --resume` needs:
///                          attrs description, reference_hash, threads, step, time [s], max_work,
///                          max_ke [J], nonlinear_opened, _slid, _closed, nonlinear_max_excess [N];
///                          /resume/engine/* the engine's state (ResponseEngine::State, SI);
///                          /resume/events the events so far (the table of /events)
///
/// A file without layout_version (granwave before layout 2) is refused with InputError naming
/// its layout and what to do: rerun `granwave run` (the scene is in its `scene` attribute).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "io/h5.h"
#include "io/packing_io.h"
#include "sim/response.h"

namespace granwave::run_file {
inline const std::string status_complete = "complete";
inline const std::string status_interrupted = "interrupted";
inline const std::string status_unstable = "unstable";
/// The layout this granwave writes and reads (root attribute layout_version).
constexpr long layout_version = 2;
}  // namespace granwave::run_file

namespace granwave::io {

/// The response grid (/grid): cell (ix, iy) is centred at origin + (ix, iy)·cell.
struct RunGrid {
  double cell = 0.0;                      ///< [m] side l
  double origin_x = 0.0, origin_y = 0.0;  ///< [m] centre of cell (0, 0): the perturbed grain
  int ix_min = 0, iy_min = 0, nx = 0, ny = 0;
  double lx = 0.0, ly = 0.0;              ///< [m] the box (also /box)
  std::size_t size() const { return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny); }
};

/// The reference packing (/reference, /box).
struct RunReference {
  std::vector<double> x, y, radius;       ///< [m]
  std::vector<std::uint8_t> is_wall;      ///< 1 = frozen wall grain
  std::vector<int> contact_i, contact_j;  ///< touching pairs
  std::vector<double> fn;                 ///< [N] their normal forces
};

/// A field on the grid, row-major (iy − iy_min)·nx + (ix − ix_min) [N/m].
struct GridStress {
  std::vector<double> xx, yy, xy;
};

/// One grain snapshot: every grain's state, interleaved (x, y) per grain.
struct GrainState {
  std::vector<double> position;      ///< [m] reference + u, N × 2
  std::vector<double> displacement;  ///< [m] u, N × 2
  std::vector<double> velocity;      ///< [m/s] N × 2
  std::vector<double> force_change;  ///< [N] response force, N × 2
};

/// One row of /events (DESIGN §4).
struct RunEvent {
  std::string kind;   ///< perturb, A, B, A', B', front, front', equilibrium, hybrid_fallback, max_time, unstable
  long step = 0;
  double time = 0.0;  ///< [s]
  int probe = -1;     ///< probe index, −1 for engine events
  double value = 0.0; ///< [unit]
  std::string rule;   ///< the rule that fired, with its parameter values
  std::string unit;   ///< unit of value: N/m (probe events: σ_yy), N (a force), J (an energy), 1 (a count)
};

/// InputError unless `f` is of this granwave's run layout (root layout_version): a file of an
/// earlier layout is named with its version and what to do, a packing.h5 as a packing.
void check_layout(const h5::File& f);
/// The event table under `group` of `f` (/events, /resume/events).
std::vector<RunEvent> read_events(const h5::File& f, const std::string& group);

/// What `run --resume` continues from (/resume): everything the engine, the run loop and the
/// recorder carry between steps; the samples are the file's own time series.
struct ResumeState {
  std::string reference_hash;     ///< of the reference packing the state belongs to
  long threads = 0;               ///< OpenMP threads of the run that recorded it
  ResponseEngine::State engine;
  double max_work = 0.0;          ///< [J] the run loop's largest |f·u| so far
  double max_ke = 0.0;            ///< [J] its largest kinetic energy at a sample so far
  std::vector<RunEvent> events;   ///< recorded so far, before the online detectors were finished
};

/// A resume file (run.interrupted.h5 or run.checkpoint.h5) read for `run --resume`.
struct ResumeFile {
  ResumeState state;
  std::vector<double> time;      ///< [s] /probes/time of the samples so far
  std::vector<double> sigma_yy;  ///< [N/m] /probes/sigma_yy, T × P row-major (empty without probes)
};
/// Reads `path`: InputError naming it unless it is a run file of this layout with a resume state.
ResumeFile read_resume(const std::string& path);
/// /resume@step of `path`, or −1 if it holds no resume state; InputError if it is no HDF5 file.
double resume_step(const std::string& path);

/// The wave field's grid and medium (/wavefield without its samples): nx bins along x by ny
/// bands, cell (j, i) row-major j·nx + i (probes/wave_field.h's grid).
struct WaveFieldLayout {
  int nx = 0, ny = 0;
  std::vector<double> y;    ///< [l] band centres from the force, y upward (ny)
  std::vector<double> x;    ///< [l] bin centres x − x_force in (−Lx/2, Lx/2], bin order (nx)
  std::vector<int> count;   ///< grains per cell (ny × nx)
  double bin = 0.0;         ///< [m] bin width Lx / nx
  double band = 0.0;        ///< [m] band height l
  double lx = 0.0;          ///< [m] period along x
  double damping = 0.0;     ///< [1/s] the run's global viscous damping
  double bulk = 0.0, shear = 0.0;  ///< [N/m] the packing's relaxed moduli B, G (sim/modes.h)
  double density = 0.0;     ///< [kg/m²] its areal mass density
  double c_l = 0.0, c_t = 0.0;     ///< [m/s] sqrt((B + G)/rho), sqrt(G/rho)
  std::string left_out;     ///< the grains no cell holds: "wall grains and rattlers" or "wall grains"
  std::size_t cells() const { return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny); }
};

/// The wave field of a run file (/wavefield).
struct WaveFieldSeries {
  WaveFieldLayout layout;
  std::vector<double> time;         ///< [s] W samples
  std::vector<std::int64_t> step;   ///< W
  /// (ux, uy [m], vx, vy [m/s]) per cell: values[((t·ny + j)·nx + i)·4 + c].
  std::vector<double> values;
};

/// "ux", "uy", "vx", "vy": the wave field's components, in the order of its last axis.
inline const char* const wave_components[4] = {"ux", "uy", "vx", "vy"};

/// Which time series a run file holds.
struct RunSeries {
  std::size_t probes = 0;
  bool snapshots = false;
  bool grain_snapshots = false;
  const WaveFieldLayout* wavefield = nullptr;  ///< the wave field's layout; none when null
};

/// Writes a run file: `<path>.tmp` until commit (h5::File). The constructor writes the layout
/// version, the reference, grid, box and probe positions and opens the time series.
class RunWriter {
 public:
  RunWriter(const std::string& path, const RunReference& ref, const RunGrid& grid,
            const std::vector<double>& probe_position, const GridStress* reference_stress, RunSeries series);
  ~RunWriter();

  /// The file, for provenance, root attributes and the resume state.
  h5::File& file() { return *file_; }
  /// One probe sample: `xx`, `yy`, `xy` hold one value per probe [N/m].
  void sample(double time, long step, double kinetic_energy, const std::vector<double>& xx,
              const std::vector<double>& yy, const std::vector<double>& xy);
  void snapshot(double time, long step, const GridStress& field);
  void grain_snapshot(double time, long step, const GrainState& state);
  /// One wave field sample: cells × 4 values (WaveFieldSeries::values' row).
  void wave_sample(double time, long step, const std::vector<double>& values);
  /// Flushes what was written so far to disk (an interrupted run keeps it).
  void flush() { file_->flush(); }
  /// The final state (/static).
  void write_static(const GridStress& field, const std::vector<double>& ux, const std::vector<double>& uy,
                    const std::vector<double>& dfn, const std::vector<double>& dft);
  /// The event table under `group` (/events, /resume/events). std::logic_error for an event without a unit.
  static void write_events(h5::File& f, const std::string& group, const std::vector<RunEvent>& events);

  /// The resume state (/resume) of this file (an interrupted run).
  void write_resume(const ResumeState& state) { write_resume(*file_, state); }
  /// Writes the checkpoint `path` atomically: provenance, status "checkpoint", every time series
  /// so far and the resume state.
  void write_checkpoint(const std::string& path, const Provenance& provenance, const ResumeState& state) const;
  /// Appends the time series of the file `from` (a checkpoint or interrupted file) to this
  /// file's, which must be empty; InputError naming `from` if they do not fit.
  void append_series(const std::string& from);
  std::size_t samples() const;

  /// Closes the series and renames the file to `final_path`.
  void commit(const std::string& final_path);

 private:
  std::vector<h5::Table*> tables() const;
  static void write_resume(h5::File& f, const ResumeState& state);
  std::unique_ptr<h5::File> file_;
  RunGrid grid_;
  std::size_t grains_ = 0;
  std::unique_ptr<h5::Table> p_time_, p_step_, p_ke_, p_xx_, p_yy_, p_xy_;
  std::unique_ptr<h5::Table> s_time_, s_step_, s_xx_, s_yy_, s_xy_;
  std::unique_ptr<h5::Table> g_time_, g_step_, g_pos_, g_u_, g_v_, g_f_;
  std::unique_ptr<h5::Table> w_time_, w_step_, w_values_;
};

/// The root attributes of a run file.
struct RunAttributes {
  std::string scene_name, scene_text, status, granwave_version, git_hash, command;
  long seed = 0;
  double force_x = 0.0, force_y = 0.0;  ///< [N] the point force
  double mean_force = 0.0;              ///< [N] ⟨f⟩ of the reference (NaN if absent)
  double timestep = 0.0;                ///< [s] (NaN if absent)
  double friction = 0.0;                ///< [1]
  double damping = 0.0;                 ///< [1/s] (NaN if absent)
  double static_solve = 0.0;            ///< [s] wall time of the static solve (NaN if absent)
  std::optional<std::size_t> force_grain;
  std::string source = "point", source_pulse = "step";  ///< run.source, run.source_pulse (absent: these)
};

/// The probe time series (/probes): sigma_* are T × P row-major [N/m].
struct ProbeSeries {
  std::vector<double> position;  ///< [l] P × 2
  std::vector<double> time;      ///< [s] T
  std::vector<std::int64_t> step;
  std::vector<double> kinetic_energy;  ///< [J] T
  std::vector<double> sigma_xx, sigma_yy, sigma_xy;
  std::size_t probes() const { return position.size() / 2; }
};

/// A run file opened for reading. Every accessor checks shapes against the grid and the grains
/// and throws InputError naming the file and the dataset.
class RunFile {
 public:
  /// Opens `path`: InputError unless it is a run file of layout_version 2.
  explicit RunFile(const std::string& path);
  const std::string& path() const { return file_.path(); }
  const h5::File& file() const { return file_; }

  RunAttributes attributes() const;
  const RunGrid& grid() const { return grid_; }
  std::size_t grains() const { return grains_; }
  RunReference reference() const;
  bool has_reference_stress() const;
  GridStress reference_stress() const;

  bool has_probes() const;
  ProbeSeries probes() const;

  /// Snapshot times [s] (empty without /snapshots); one field at a time from the file.
  const std::vector<double>& snapshot_times() const { return snapshot_times_; }
  /// Row k of /snapshots/<component> ("sigma_xx", …), ny × nx row-major, into `out`.
  void read_snapshot(std::size_t k, const std::string& component, std::vector<double>& out) const;

  const std::vector<double>& grain_snapshot_times() const { return grain_times_; }
  /// The run's step of each grain snapshot (/grain_snapshots/step), as many as the times.
  std::vector<std::int64_t> grain_snapshot_steps() const;
  GrainState grain_snapshot(std::size_t k) const;

  bool has_wavefield() const { return file_.exists("/wavefield/values"); }
  /// /wavefield whole; InputError naming the file and the dataset or attribute that is missing or
  /// of the wrong shape.
  WaveFieldSeries read_wavefield() const;

  bool has_static() const;
  bool has_force_changes() const;
  /// /static/<component> (ny × nx) [N/m].
  std::vector<double> static_field(const std::string& component) const;
  std::vector<double> static_displacement_x() const { return grain_vector("/static/ux"); }
  std::vector<double> static_displacement_y() const { return grain_vector("/static/uy"); }
  /// /static/dfn or dft: one per reference contact [N].
  std::vector<double> contact_change(const std::string& name) const;

  bool has_events() const { return file_.exists("/events/kind"); }
  std::vector<RunEvent> events() const { return read_events(file_, "/events"); }

 private:
  std::vector<double> grain_vector(const std::string& name) const;
  h5::File file_;
  RunGrid grid_;
  std::size_t grains_ = 0;
  std::vector<double> snapshot_times_, grain_times_;
};

/// "sigma_xx", "sigma_yy", "sigma_xy": the components as the datasets name them.
inline const char* const stress_components[3] = {"sigma_xx", "sigma_yy", "sigma_xy"};

}  // namespace granwave::io
