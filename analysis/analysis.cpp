#include "analysis/analysis.h"

#include <cmath>
#include <limits>

#include "core/errors.h"

namespace granwave::analysis {

AnalysisOptions analysis_options(const EventSpec& events, const RunInfo& info) {
  AnalysisOptions o;
  o.rules = probes::event_rules(events, info.force(), info.cell);
  return o;
}

namespace {

/// (measured − expected) / error; NaN when either is missing.
double pull(const LongWavelength& fit, double expected) {
  if (fit.points < 2 || !(fit.speed_error > 0.0) || !(expected > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  return (fit.speed - expected) / fit.speed_error;
}

}  // namespace

DispersionAnalysis analyze_dispersion(const std::vector<WaveField>& fields, const WaveModuli& moduli,
                                      const std::string& source) {
  const WaveField& first = fields.front();
  DispersionAnalysis d;
  d.source = source;
  d.moduli = moduli;
  d.lx = first.lx;
  d.bin = first.lx / first.nx;
  d.damping = first.damping;
  d.dispersion = fields.size() == 1 ? measure_dispersion(first) : measure_dispersion(fields);
  // The coherent field is a mean cell by cell: on the bands and bins all realisations share (one
  // run shares its own: no copy of its field).
  const CommonFields common = fields.size() > 1 ? common_bands(fields) : CommonFields{};
  const std::vector<WaveField>& shared = fields.size() > 1 ? common.fields : fields;
  d.coherence = coherent_fraction(shared);
  d.decay = depth_decay(shared, source == "point");
  if (common.left_out > 0)
    d.notes.push_back(std::to_string(common.left_out) + " realisation(s) with another number of bins along x left out "
                      "of the coherent fraction and the depth decay (set probes.wave_bins to give them one grid)");
  d.pull_l = pull(d.dispersion.longitudinal.long_wavelength, d.moduli.c_l);
  d.pull_t = pull(d.dispersion.transverse.long_wavelength, d.moduli.c_t);
  return d;
}

Analysis analyze_run(const RunData& run, double nu, const AnalysisOptions& options) {
  // The statics read the final field as the response to a point force (its Green function): a
  // row source or a pulse has none, and its widths and fits would be reported as one.
  const bool green = run.info.source == "point" && run.info.source_pulse == "step";
  if (!green && !run.wavefield)
    throw InputError(run.info.path + ": made with run.source = \"" + run.info.source + "\", run.source_pulse = \"" +
                     run.info.source_pulse + "\" and without a wave field: analyze reads a run's static response as the "
                     "Green function of a point force (a step), which this run has not, and its waves from /wavefield "
                     "(record it with probes.wave_every); nothing analysed");
  Analysis a;
  a.kind = "run";
  a.info = run.info;
  a.options = options;
  a.geometry = geometry_of(run.info, nu);
  if (run.info.status != "complete")
    a.notes.push_back("the run's status is '" + run.info.status + "', not 'complete': its static field may not be final");
  if (run.wavefield) a.dispersion = analyze_dispersion({*run.wavefield}, run.moduli, run.info.source);
  if (!green) {
    a.has_statics = false;
    a.notes.push_back("a row source or a pulse has no Green function of a point force: only the wave field is analysed");
    return a;
  }
  a.waves = analyze_waves(run, options);
  a.statics = analyze_static(run.field, a.geometry, options);
  a.estimates = static_estimates({run.field}, a.statics, a.geometry);
  return a;
}

}  // namespace granwave::analysis
