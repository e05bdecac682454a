#pragma once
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
#include <string>
#include <vector>

#include "analysis/options.h"
#include "analysis/run_data.h"
#include "analysis/spectrum.h"
#include "probes/events.h"

namespace granwave::analysis {

/// The events compared offline with the stored ones, in the column order of the event tables.
inline const std::vector<std::string> kEventKinds = {"A", "B", "A'", "B'"};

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
  Spectrum spectrum;                 ///< of σ_yy − final_value, t ≥ 0
  double final_value = 0.0;          ///< [N/m] σ_yy(t → ∞) − the level before the force: the run's static field
                                     ///<        at the probe cell (see final_from_static), else the last tenth's mean
  bool final_from_static = false;    ///< final_value is the static field's (for hybrid runs: the solve's)
  std::vector<SpectralPeak> dominant;  ///< largest first in f·|X(f)|; amplitude = |X| [N/m]
  double arrival_envelope = 0.0;     ///< [s] (NaN if the series is flat)
  double arrival_correlation = 0.0;  ///< [s] arrival_envelope(reference) + lag(reference → this)
  double correlation_coefficient = 0.0;  ///< [1] of that lag
  double arrival_front = 0.0;        ///< [s] front arrival of the event rules (NaN if none)
  probes::ResponseEvents offline;    ///< events re-derived from the stored series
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

}  // namespace granwave::analysis
