#pragma once
/// What the analysis takes from one run.h5 (read through io/run_file.h): provenance, geometry,
/// probe series, the static field per unit force and the stored events.
#include <string>
#include <vector>

#include <optional>

#include "analysis/dispersion.h"
#include "analysis/ensemble.h"
#include "io/run_file.h"

namespace granwave::analysis {

/// One row of the run's /events table.
using StoredEvent = io::RunEvent;

/// What a run is, besides its series and fields: provenance and geometry.
struct RunInfo {
  std::string path;              ///< the run file
  std::string scene_name;        ///< root @scene_name
  std::string scene_text;        ///< root @scene: the resolved scene (TOML)
  std::string status;            ///< root @status: complete | interrupted | unstable
  std::string granwave_version;  ///< of the run
  std::string git_hash;          ///< of the run
  long seed = 0;                 ///< [1]
  double force_x = 0.0, force_y = 0.0;  ///< [N] the point force
  std::string source = "point", source_pulse = "step";  ///< root @source, @source_pulse
  double mean_force = 0.0;       ///< [N] ⟨f⟩ of the reference packing
  double timestep = 0.0;         ///< [s]
  double friction = 0.0;         ///< [1] μ_f during the run
  double damping = 0.0;          ///< [1/s]
  double cell = 0.0;             ///< [m] coarse-graining cell l
  double lx = 0.0;               ///< [m] period in x
  std::string lx_source;         ///< where lx came from (see read_run)
  double wall_bottom = 0.0;      ///< [l] height of the bottom wall's boundary relative to the force (< 0)
  double wall_top = 0.0;         ///< [l] height of the top wall's boundary relative to the force (> 0)
  std::string wall_source;       ///< how the walls were located (see read_run)

  /// |f| [N].
  double force() const;
};

/// The packing's elastic moduli from its stiffness matrix, as the run recorded them beside its
/// wave field (sim/modes.h stiffness_moduli).
struct WaveModuli {
  double bulk = 0.0, shear = 0.0;  ///< B, G [N/m]
  double density = 0.0;            ///< [kg/m²]
  double c_l = 0.0, c_t = 0.0;     ///< √((B + G)/ρ), √(G/ρ) [m/s]
};

/// Everything the analysis reads from one run.h5.
struct RunData {
  RunInfo info;
  std::vector<double> probe_x, probe_y;           ///< [l] probe cells relative to the force
  std::vector<double> time;                       ///< [s] T samples, t = 0 when the force switches on
  std::vector<std::vector<double>> sigma_xx, sigma_yy, sigma_xy;  ///< [N/m] [probe][sample]
  ResponseField field;                    ///< /static per unit force σ·l/f [1]
  std::vector<StoredEvent> events;                ///< /events (empty if the run has none)
  std::optional<WaveField> wavefield;             ///< /wavefield (probes.wave_every), y in m from the source
  WaveModuli moduli;                              ///< its attributes
};

/// Reads a run file (io::RunFile: InputError for a file of an earlier layout). The period L_x is
/// /box[0]. The walls' boundaries are the mean height of the wall grains
/// (/reference is_wall) that touch a mobile grain in the reference contacts — the centres the
/// contact forces reach — else the innermost wall-grain centres, else the grid's outer cell edges.
/// Throws InputError naming the file and what is missing or inconsistent.
RunData read_run(const std::string& path);

}  // namespace granwave::analysis
