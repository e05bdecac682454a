#include "analysis/options.h"

namespace granwave::analysis {

probes::EventRules event_rules(const EventSpec& spec, double force, double cell) {
  probes::EventRules r;
  r.arrival_fraction = spec.arrival_fraction;
  r.noise_factor = spec.noise_factor;
  r.min_amplitude = spec.threshold * force / cell;
  r.peak_window = spec.peak_window;
  r.settle_window = spec.settle_window;
  r.smooth_window = spec.smooth_window;
  r.rise_fraction = spec.rise_fraction;
  r.arrival_tolerance = spec.arrival_tolerance;
  return r;
}

}  // namespace granwave::analysis
