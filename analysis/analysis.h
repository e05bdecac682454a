#pragma once
/// The analysis of one run, or of an ensemble of runs, as library functions (DESIGN §1 analyze and
/// green, §4, §5): what `granwave analyze` and `granwave green` compute and write.
///
/// The stages: analysis/run_data.h (reading run.h5), analysis/waves.h, analysis/statics.h; their
/// files: analysis/summary.h (summary.json), analysis/report.h (report.md),
/// analysis/analysis_file.h (analysis.h5 and the three files together).
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "analysis/dispersion.h"
#include "analysis/ensemble.h"
#include "analysis/estimators.h"
#include "analysis/options.h"
#include "analysis/run_data.h"
#include "analysis/statics.h"
#include "analysis/waves.h"

namespace granwave::analysis {

/// The options a scene's `events` keys imply for one of its runs: the offline event rules
/// (event_rules with the run's |f| and l), everything else at its default.
AnalysisOptions analysis_options(const EventSpec& events, const RunInfo& info);

/// What an ensemble adds: the realisations and the spread of per-realisation results.
struct EnsembleInfo {
  std::vector<long> seeds;
  std::vector<std::string> runs;         ///< run files
  ScalarStats speed_envelope, speed_correlation, speed_front;  ///< [m/s] over realisations
  ScalarStats lx, force_height, strip_height;  ///< [l] geometry over realisations
};

/// The wave-field analysis of a run or an ensemble (analysis/dispersion.h) beside the packing's
/// long-wavelength speeds from its stiffness matrix (run.h5 /wavefield attributes).
struct DispersionAnalysis {
  Dispersion dispersion;
  Coherence coherence;
  DepthDecay decay;
  WaveModuli moduli;     ///< of the (first) run's packing
  std::string source;    ///< point | row
  double bin = 0.0;      ///< [m] bin width along x
  double lx = 0.0;       ///< [m]
  double damping = 0.0;  ///< [1/s] the run's global damping γ: the line width it alone gives
  std::vector<std::string> notes;  ///< what the ensemble's coherence left out
  /// (measured long-wavelength speed − the moduli's) / its error, per branch [1]; NaN without
  /// a fit or moduli.
  double pull_l = 0.0, pull_t = 0.0;
};

/// Dispersion, coherence and the depth decay of the wave fields of one or more runs of a scene
/// (`moduli` of the first run's packing, `source` point | row). InputError if a field is too
/// short for the transforms.
DispersionAnalysis analyze_dispersion(const std::vector<WaveField>& fields, const WaveModuli& moduli,
                                      const std::string& source);

/// The analysis of a run (kind "run") or of an ensemble mean (kind "ensemble").
struct Analysis {
  std::string kind = "run";
  RunInfo info;                          ///< the run's (ensemble: the first realisation's)
  Geometry geometry;
  AnalysisOptions options;
  std::optional<WaveAnalysis> waves;     ///< run only
  std::optional<DispersionAnalysis> dispersion;  ///< runs with a wave field
  /// false for a row-source or pulsed run: no Green function, so `statics` and `estimates` are
  /// empty and only its waves are analysed
  bool has_statics = true;
  StaticAnalysis statics;
  StaticEstimates estimates;             ///< of the ensemble's mean response (one run: k = 1)
  std::optional<EnsembleInfo> ensemble;  ///< ensemble only
  std::vector<std::string> notes;
  std::vector<std::pair<std::string, std::string>> attributes;  ///< extra text root attributes of analysis.h5
};

/// analyze_waves + analyze_static (+ analyze_dispersion with a wave field) of one run; a
/// row-source or pulsed run (no Green function) gets its wave field analysed only, and is an
/// InputError without one.
Analysis analyze_run(const RunData& run, double nu, const AnalysisOptions& options = {});

}  // namespace granwave::analysis
