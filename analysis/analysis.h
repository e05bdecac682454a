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

/// The analysis of a run (kind "run") or of an ensemble mean (kind "ensemble").
struct Analysis {
  std::string kind = "run";
  RunInfo info;                          ///< the run's (ensemble: the first realisation's)
  Geometry geometry;
  AnalysisOptions options;
  std::optional<WaveAnalysis> waves;     ///< run only
  StaticAnalysis statics;
  StaticEstimates estimates;             ///< of the ensemble's mean response (one run: k = 1)
  std::optional<EnsembleInfo> ensemble;  ///< ensemble only
  std::vector<std::string> notes;
  std::vector<std::pair<std::string, std::string>> attributes;  ///< extra text root attributes of analysis.h5
};

/// analyze_waves + analyze_static of one run.
Analysis analyze_run(const RunData& run, double nu, const AnalysisOptions& options = {});

}  // namespace granwave::analysis
