#pragma once
/// The analysis of one run, or of an ensemble of runs, as library functions (DESIGN §1 analyze and
/// green, §4, §5): what `granwave analyze` and `granwave green` compute and write.
///
/// Waves (from the probe series of run.h5, component σ_yy as in the paper's Fig. 3a): per probe the
/// windowed amplitude spectrum of the response and its dominant frequencies [Hz] (the largest peaks
/// of the rate spectrum f·|X(f)|, i.e. of dσ/dt, so that a step's 1/f background and the ripple of
/// the echo do not outrank the oscillations; the amplitude reported is |X| of σ); the arrival time
/// [s] from the envelope of the analytic signal and from cross-correlation with the probe nearest
/// the force, and the front arrival of the event rules; the wave speed [m/s] as the inverse of the
/// fitted slope of arrival time against distance, with its standard error; A/B/A'/B' re-derived
/// offline by probes/events.h and compared with the run's /events.
///   The probe response is step-like (0 before the front, the static value at the end). The analytic
///   signal of a step has a logarithmic tail that reaches far ahead of the step, so the envelope and
///   the correlation are taken of the time derivative dσ/dt (central differences): a pulse at the
///   front that vanishes before it and at the end, which FFT-based transforms handle without edge
///   effects. The envelope arrival is the first time |analytic(dσ/dt)| reaches `envelope_fraction`
///   of its maximum; differences between probes, hence the speed, do not depend on that choice when
///   the pulse keeps its shape. The correlation is taken over the direct passage only (up to two
///   peak windows after the latest A of the offline events), so the reverberations do not decide
///   the lag.
///
/// Statics (from /static, per unit force σ·l/f [1/l], x and y in l from the force, y upward): the
/// rows strictly inside the elastic body (cell centre at least `wall_margin` from a wall), above
/// and below the force; per row the FWHM W of σ_yy (of −σ_yy above the force, where it is
/// dilatation) and the number of peaks; the slopes W/|y| below and above; the up–down symmetry
/// (analysis/static_profile.h symmetry, where it is defined).
///
/// Elastic references (analysis/elastic.h) with the run's geometry: (a) the layer between the force
/// and the bottom wall, height h₀ = force height above the bottom wall, loaded by the whole force;
/// (b) the whole strip, height H between the walls, the force at h₀; each with rough and with smooth
/// walls. Each is compared with the simulation over the rows below the force (the layer exists only
/// there) by its own W/|y| and the relative RMS difference of each component. The run "follows" the
/// one of (a), (b) with the run's walls (rough if friction > 0, else smooth) whose σ_yy is closer.
///
/// Theory fits (analysis/static_profile.h compare_theories): elastic (the strip with the run's walls),
/// parabolic and hyperbolic, per row and jointly, separately below and above the force (the sign
/// of the response flips across it). Ensemble averages pass their standard errors as per-point
/// uncertainties (absolute weights 1/err²; points with zero error get the smallest non-zero one).
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "analysis/elastic.h"
#include "probes/ensemble.h"
#include "probes/events.h"
#include "analysis/spectrum.h"
#include "analysis/static_profile.h"
#include "sim/scene.h"

namespace granwave::h5 {
class File;
}

namespace granwave::analysis {

// ---------------------------------------------------------------------------------------------
// Reading run.h5 (layout: probes/run_file.h)

/// One row of the run's /events table.
struct StoredEvent {
  std::string kind;    ///< "perturb", "A", "B", "A'", "B'", "equilibrium", "unstable", …
  std::string rule;    ///< the sentence of the rule that fired
  long step = 0;       ///< [1]
  double time = 0.0;   ///< [s]
  int probe = -1;      ///< [1] probe index, −1: none
  double value = 0.0;  ///< [N/m] (or [1] for events without a stress)
};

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
  double mean_force = 0.0;       ///< [N] ⟨f⟩ of the reference packing
  double timestep = 0.0;         ///< [s]
  double friction = 0.0;         ///< [-] μ_f during the run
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

/// Everything the analysis reads from one run.h5.
struct RunData {
  RunInfo info;
  std::vector<double> probe_x, probe_y;           ///< [l] probe cells relative to the force
  std::vector<double> time;                       ///< [s] T samples, t = 0 when the force switches on
  std::vector<std::vector<double>> sigma_xx, sigma_yy, sigma_xy;  ///< [N/m] [probe][sample]
  probes::ResponseField field;                            ///< /static per unit force σ·l/f [1/l]
  std::vector<StoredEvent> events;                ///< /events (empty if the run has none)
};

/// Reads a run file. The period L_x is /grid@lx or /box[0] if the file has them; else it is
/// measured from the reference contacts that cross the periodic seam (L_x = |Δx| + √((R_i+R_j)² −
/// Δy²) for touching grains, median over those contacts, accurate to the overlaps); else nx·cell,
/// which exceeds it by up to 2 cells. The walls' boundaries are the mean height of the wall grains
/// (/reference is_wall) that touch a mobile grain in the reference contacts — the centres the
/// contact forces reach — else the innermost wall-grain centres, else the grid's outer cell edges.
/// Throws InputError naming the file and what is missing or inconsistent.
RunData read_run(const std::string& path);

/// Writes a 1-D variable-length string dataset with its `units` and `description`.
void write_strings(h5::File& file, const std::string& name, const std::vector<std::string>& values,
                   const std::string& units, const std::string& description);

// ---------------------------------------------------------------------------------------------
// Options and geometry

/// The event rules of a scene (its `events` keys) as the run applies them: the threshold is a
/// fraction of f/l, so min_amplitude = threshold · force / cell [N/m].
probes::EventRules event_rules(const EventSpec& spec, double force, double cell);

/// Parameters of the analysis; every one has a unit.
struct AnalysisOptions {
  double load_width = 0.5;          ///< [l] standard deviation of the Gaussian load of the references
  double wall_margin = 0.5;         ///< [l] rows whose centre is closer to a wall are not analysed
  double peak_prominence = 0.25;    ///< [-] a peak counts if its prominence ≥ this × the maximum
  std::size_t dominant_count = 3;   ///< [1] dominant frequencies reported per probe
  double envelope_fraction = 0.5;   ///< [-] envelope arrival: fraction of the envelope's maximum
  double event_tolerance = 2.0;     ///< [samples] offline and stored event times match within this
  SpectralWindow window = SpectralWindow::hann;  ///< taper of the spectra
  probes::EventRules rules;                 ///< event rules for the offline detection (event_rules() of the run's scene)
};

/// The options a scene implies for one of its runs: the offline event rules from its `events` keys
/// (event_rules with the run's |f| and l), everything else at its default.
AnalysisOptions analysis_options(const Scene& scene, const RunInfo& info);

/// The geometry of the elastic references, in units of l.
struct Geometry {
  double lx = 0.0;            ///< [l] period in x
  double force_height = 0.0;  ///< [l] h₀: force above the bottom wall (the layer's height)
  double strip_height = 0.0;  ///< [l] H: bottom wall to top wall
  double nu = 0.28;           ///< [-] Poisson ratio of the references (scene analysis.elastic_nu)
  bool rough = true;          ///< walls of the run: rough (friction > 0) or smooth
};

/// Geometry of a run with the given ν.
Geometry geometry_of(const RunInfo& info, double nu);

// ---------------------------------------------------------------------------------------------
// Waves

/// Offline event against the stored one of the same kind and probe.
struct EventCheck {
  std::string kind;                 ///< "A", "B", "A'", "B'"
  bool offline_found = false, stored_found = false;
  double offline_time = 0.0;        ///< [s] (NaN if not found)
  double stored_time = 0.0;         ///< [s] (NaN if not found)
  double offline_value = 0.0;       ///< [N/m]
  double stored_value = 0.0;        ///< [N/m]
  double delta = 0.0;               ///< [s] offline − stored (NaN unless both found)
  bool match = false;               ///< both found within the tolerance, or neither found
};

/// The waves at one probe.
struct ProbeWaves {
  double x = 0.0, y = 0.0;           ///< [l] probe cell relative to the force
  double distance = 0.0;             ///< [m] from the force
  double wall_distance = 0.0;        ///< [m] from the probe to the wall on its side
  Spectrum spectrum;                 ///< of σ_yy − its final value, t ≥ 0
  std::vector<SpectralPeak> dominant;  ///< largest first in f·|X(f)|; amplitude = |X| [N/m]
  double arrival_envelope = 0.0;     ///< [s] (NaN if the series is flat)
  double arrival_correlation = 0.0;  ///< [s] arrival_envelope(reference) + lag(reference → this)
  double correlation_coefficient = 0.0;  ///< [-] of that lag
  double arrival_front = 0.0;        ///< [s] front arrival of the event rules (NaN if none)
  probes::ResponseEvents offline;            ///< events re-derived from the stored series
  std::vector<EventCheck> checks;    ///< A, B, A', B'
  bool has_stored = false;           ///< the run stored events for this probe
  bool events_match = false;         ///< every check matched (false without stored events)
};

/// The waves of a run.
struct WaveAnalysis {
  double dt = 0.0;                   ///< [s] sampling interval
  double duration = 0.0;             ///< [s] time after the force covered by the series
  bool resampled = false;            ///< the times were not uniform and were interpolated
  std::vector<ProbeWaves> probes;
  int reference_probe = -1;          ///< the probe nearest the force (correlation reference)
  double correlation_window = 0.0;   ///< [s] correlated span after the force: to 2 peak windows after the latest A
  WaveSpeed envelope, correlation, front;  ///< c from each arrival set (NaN if fewer than 2 distances)
  bool has_stored_events = false;
  bool events_match = false;         ///< every probe with stored events matched
  std::vector<std::string> notes;    ///< what could not be computed, and why
};

/// Analyses the probe series (σ_yy). A run without probes gives an empty result with a note.
WaveAnalysis analyze_waves(const RunData& run, const AnalysisOptions& options = {});

// ---------------------------------------------------------------------------------------------
// Statics

/// One analysed row of the static field.
struct RowProfile {
  double y = 0.0;                        ///< [l] height relative to the force (< 0 below)
  int iy = 0;                            ///< row index
  std::vector<double> xx, yy, xy;        ///< [1/l] per unit force
  std::vector<double> xx_error, yy_error, xy_error;  ///< [1/l] (ensemble only)
  Fwhm fwhm;                             ///< of σ_yy (below) or −σ_yy (above) [l]
  int peaks = 0;                         ///< significant peaks of ±σ_yy
};

/// One elastic reference compared with the simulation.
struct ReferenceComparison {
  std::string name;                      ///< "layer_rough", "layer_smooth", "strip_rough", "strip_smooth"
  elastic::ElasticProblem problem;
  std::vector<double> y;                 ///< [l] rows where it was evaluated (heights relative to the force)
  std::vector<std::vector<double>> xx, yy, xy;  ///< [1/l] per row, on the simulation's x
  std::vector<double> fwhm;              ///< [l] W of ±σ_yy per row (NaN if unbounded)
  WidthSlope slope_below, slope_above;   ///< W/|y| (above: strip only)
  double rms_xx = 0, rms_yy = 0, rms_xy = 0;  ///< [-] ‖sim − ref‖/‖ref‖ over the rows below the force
  int modes = 0;                         ///< Fourier modes summed
};

/// Up–down symmetry at one distance from the force.
struct SymmetryAt {
  double distance = 0.0;                 ///< [l] |y|
  double xx = 0.0, yy = 0.0, xy = 0.0;   ///< [-] relative differences (0: mirror image)
};

/// The static response.
struct StaticAnalysis {
  std::vector<double> x;                 ///< [l] column centroids
  std::vector<RowProfile> rows;          ///< analysed rows, ascending y, y = 0 excluded
  WidthSlope slope_below, slope_above;   ///< W/|y| of the simulation [-]
  bool single_peak = false;              ///< every analysed row has exactly one peak
  std::vector<SymmetryAt> symmetry;
  probes::ScalarStats symmetry_xx, symmetry_yy, symmetry_xy;  ///< over the distances
  std::vector<ReferenceComparison> references;  ///< layer_rough, layer_smooth, strip_rough, strip_smooth
  std::string follows;                   ///< "layer" or "strip" (the run's walls), by σ_yy
  std::string closest;                   ///< the reference (of the four) with the smallest rms_yy
  bool has_fits_below = false, has_fits_above = false;
  TheoryComparison fits_below, fits_above;  ///< on σ_yy, elastic = strip with the run's walls
  std::vector<std::string> notes;
};

/// Analyses a static field (one run's, or an ensemble mean with its errors).
StaticAnalysis analyze_static(const probes::ResponseField& field, const Geometry& geometry,
                              const AnalysisOptions& options = {});

// ---------------------------------------------------------------------------------------------
// The whole analysis and its files

/// What an ensemble adds: the realisations and the spread of per-realisation results.
struct EnsembleInfo {
  std::vector<long> seeds;
  std::vector<std::string> runs;         ///< run files
  probes::ScalarStats speed_envelope, speed_correlation, speed_front;  ///< [m/s] over realisations
  probes::ScalarStats width_slope_below;         ///< [-] W/|y| of each realisation's own field
  probes::ScalarStats lx, force_height, strip_height;  ///< [l] geometry over realisations
};

/// The analysis of a run (kind "run") or of an ensemble mean (kind "ensemble").
struct Analysis {
  std::string kind = "run";
  RunInfo info;                          ///< the run's (ensemble: the first realisation's)
  Geometry geometry;
  AnalysisOptions options;
  std::optional<WaveAnalysis> waves;     ///< run only
  StaticAnalysis statics;
  std::optional<EnsembleInfo> ensemble;  ///< ensemble only
  std::vector<std::string> notes;
};

/// analyze_waves + analyze_static of one run.
Analysis analyze_run(const RunData& run, double nu, const AnalysisOptions& options = {});

/// A minimal JSON value (object keys keep their order); NaN and ±inf are written as null.
class Json {
 public:
  enum class Type { null, boolean, number, string, array, object };
  Json() = default;
  Json(bool v) : type_(Type::boolean), bool_(v) {}
  Json(double v) : type_(Type::number), number_(v) {}
  Json(int v) : Json(static_cast<double>(v)) {}
  Json(long v) : Json(static_cast<double>(v)) {}
  Json(unsigned long v) : Json(static_cast<double>(v)) {}
  Json(const char* v) : type_(Type::string), string_(v) {}
  Json(std::string v) : type_(Type::string), string_(std::move(v)) {}
  static Json object();
  static Json array();
  /// An array of numbers.
  static Json numbers(const std::vector<double>& v);
  /// Adds (or replaces) a member of an object; returns *this.
  Json& set(const std::string& key, Json value);
  /// Appends to an array; returns *this.
  Json& push(Json value);
  Type type() const { return type_; }
  /// A member of an object (throws std::out_of_range if absent).
  const Json& at(const std::string& key) const;
  bool has(const std::string& key) const;
  /// Pretty-printed JSON text.
  std::string dump(int indent = 2) const;

 private:
  void write(std::string& out, int indent, int depth) const;
  Type type_ = Type::null;
  bool bool_ = false;
  double number_ = 0.0;
  std::string string_;
  std::vector<Json> items_;
  std::vector<std::pair<std::string, Json>> members_;
};

/// The numbers a script wants; keys carry their unit as a suffix (documented by summary_docs()).
Json summary_json(const Analysis& analysis);
/// The human report (Markdown), ending with the documentation of summary.json.
std::string report_markdown(const Analysis& analysis);
/// The `summary.json` documentation section (Markdown) that report_markdown() ends with.
std::string summary_docs();
/// Which of the three wave speeds to quote and when they agree (report.md; README "Outputs").
std::string wave_speed_guidance();
/// Writes <dir>/analysis.h5, <dir>/summary.json and <dir>/report.md, each under a temporary name
/// renamed when complete. Returns the three paths.
std::vector<std::string> write_analysis(const Analysis& analysis, const std::string& dir);

// ---------------------------------------------------------------------------------------------
// Synthetic runs (tests and demos)

/// A synthetic run.h5 written exactly as probes/run_file.h lays it out: /static is an elastic strip
/// solution (analysis/elastic.h) plus Gaussian noise; each probe sees a step response whose front
/// arrives at distance/c after `delay`, overshoots to a peak A, relaxes to B, rises again at the
/// reflection off the wall on its side (distance + 2·wall distance)/c, and settles (B'), with a
/// damped oscillation at `oscillation_frequency`. The events of the online detector
/// (probes/events.h, with the recorder's context: t0 = 0, σ(t0) = 0, distance, wall distance, sign
/// +1 below the downward force and −1 above) are stored in /events, preceded by `perturb` and
/// followed by `equilibrium`.
struct SyntheticRun {
  std::string scene_text = "name = \"synthetic\"\nseed = 1\n";  ///< stored as the root @scene
  long seed = 1;
  double lx = 41.0;                 ///< [l] period; the grid is probes::make_periodic_grid's (seam columns clipped
                                    ///<     unless lx is an odd integer); a contact crosses the seam
  double cell = 0.5e-3;             ///< [m]
  double strip_height = 40.0;       ///< [l] wall to wall
  double force_height = 20.0;       ///< [l] force above the bottom wall
  double nu = 0.28;                 ///< [-] of the stored elastic field
  bool rough = true;                ///< walls of the stored field; friction is 0.3 if rough, else 0
  double load_width = 0.5;          ///< [l]
  double force = 1e-6;              ///< [N] downward
  double noise = 0.0;               ///< [1/l] standard deviation of the noise on σ·l/f
  std::uint64_t noise_seed = 7;
  std::vector<std::pair<double, double>> probes = {{1, -2}, {1, -4}, {1, -6}, {1, -8}};  ///< [l]
  double wave_speed = 300.0;        ///< [m/s]
  double delay = 2e-6;              ///< [s] intercept of arrival time against distance
  double dt = 5e-8;                 ///< [s] sampling interval
  int samples = 4000;               ///< [1] (t = 0 … (samples − 1)·dt)
  double rise_time = 3e-7;          ///< [s] width of the front
  double relax_time = 5e-6;         ///< [s] relaxation after A and A'
  double oscillation_frequency = 5e5;  ///< [Hz]
  double oscillation_amplitude = 0.15;  ///< [-] relative to the static value
  double oscillation_decay = 3e-5;  ///< [s]
  probes::EventRules rules;                 ///< of the online detector that makes the stored events
  bool store_events = true;
  double event_shift = 0.0;         ///< [s] added to the stored A times (to test a mismatch)
  std::string status = "complete";
};

/// Writes `path` (atomically); returns the stored static field per unit force (before noise).
probes::ResponseField write_synthetic_run(const std::string& path, const SyntheticRun& spec);

}  // namespace granwave::analysis
