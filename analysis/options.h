#pragma once
/// The parameters of the analysis.
#include <cstddef>

#include "analysis/spectrum.h"
#include "probes/events.h"
#include "probes/probe_spec.h"

namespace granwave {

/// What a scene's `analysis` keys set (DESIGN §4; run/scene.h parses them).
struct AnalysisSpec {
  double elastic_nu = 0.28;           ///< Poisson ratio of the elastic reference [1]
  int realizations = 20;              ///< seeds for `granwave green` [1]
};

}  // namespace granwave

namespace granwave::analysis {

/// Parameters of the analysis; every one has a unit.
struct AnalysisOptions {
  double load_width = 0.5;          ///< [l] standard deviation of the Gaussian load of the references
  double wall_margin = 0.5;         ///< [l] rows whose centre is closer to a wall are not analysed
  double peak_prominence = 0.25;    ///< [1] a peak counts if its prominence ≥ this × the maximum
  std::size_t dominant_count = 3;   ///< [1] dominant frequencies reported per probe
  double envelope_fraction = 0.5;   ///< [1] envelope arrival: fraction of the envelope's maximum
  double event_tolerance = 2.0;     ///< [samples] offline and stored event times match within this
  SpectralWindow window = SpectralWindow::hann;  ///< taper of the spectra
  probes::EventRules rules;         ///< event rules for the offline detection (probes::event_rules() of the run's scene)
};

}  // namespace granwave::analysis
