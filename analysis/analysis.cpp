#include "analysis/analysis.h"

#include "core/errors.h"

namespace granwave::analysis {

AnalysisOptions analysis_options(const EventSpec& events, const RunInfo& info) {
  AnalysisOptions o;
  o.rules = probes::event_rules(events, info.force(), info.cell);
  return o;
}

Analysis analyze_run(const RunData& run, double nu, const AnalysisOptions& options) {
  // The statics read the final field as the response to a point force (its Green function): a
  // row source or a pulse has none, and its widths and fits would be reported as one.
  if (run.info.source != "point" || run.info.source_pulse != "step")
    throw InputError(run.info.path + ": made with run.source = \"" + run.info.source + "\", run.source_pulse = \"" +
                     run.info.source_pulse + "\": analyze reads a run's static response as the Green function of a "
                     "point force (a step), which this run has not; nothing analysed");
  Analysis a;
  a.kind = "run";
  a.info = run.info;
  a.options = options;
  a.geometry = geometry_of(run.info, nu);
  if (run.info.status != "complete")
    a.notes.push_back("the run's status is '" + run.info.status + "', not 'complete': its static field may not be final");
  a.waves = analyze_waves(run, options);
  a.statics = analyze_static(run.field, a.geometry, options);
  a.estimates = static_estimates({run.field}, a.statics, a.geometry);
  return a;
}

}  // namespace granwave::analysis
