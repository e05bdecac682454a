#pragma once
/// The speed/accuracy trade (`granwave trade`, issue 11): what one run is judged by, its error
/// against the most accurate setting of a knob, the standard error of a realisation average, and
/// the choice of settings for a target error (`--target-error`).
#include <string>
#include <vector>

#include "analysis/analysis.h"

namespace granwave::analysis {

/// The quantities of one run that a trade point is judged by.
struct TradeMeasure {
  double width_slope = 0.0;              ///< W/|y| below the force (slope through the origin) [-]
  double speed = 0.0;                    ///< event-front wave speed [m/s] (NaN without a transient)
  std::vector<double> a_time, b_time;    ///< [s] the run's A and B per probe (NaN if none)
  std::vector<double> probe_x, probe_y;  ///< [m] probe cells from the force
  std::vector<double> x, y;              ///< [m] cells of the analysed rows below the force, from the force
  std::vector<double> yy;                ///< σ_yy / f at those cells [1/m]
  std::vector<double> row_y;             ///< [m] the analysed rows below the force, ascending
  std::vector<double> col_x;             ///< [m] the column centres, ascending
};

/// The measure of an analysed run (one realisation).
TradeMeasure trade_measure(const Analysis& a);

/// The errors of a trade point, each relative to the reference's value [-]; NaN where the point or
/// the reference has no such quantity (a static run has no transient; probes at other places).
struct TradeError {
  double width_slope = 0.0;  ///< |W/y − ref| / ref
  double profile = 0.0;      ///< ‖σ_yy − ref‖₂ / ‖ref‖₂ below the force, the reference interpolated
                             ///< (bilinear, in metres) at the point's cells inside its rows
  double a_time = 0.0;       ///< max over probes |t_A − ref| / ref
  double b_time = 0.0;       ///< max over probes |t_B − ref| / ref
  double speed = 0.0;        ///< |c − ref| / ref
  std::vector<double> a_time_s, b_time_s;  ///< [s] t − ref per probe (NaN if either has none)
  /// The error in a quantity by its name: "W" (W/y), "profile", "arrival" (the larger of A and B),
  /// "speed". InputError for another name.
  double of(const std::string& quantity) const;
};

/// `test` against `reference` (the knob's most accurate setting). Arrival times are compared
/// probe by probe only when both runs have their probes at the same places.
TradeError trade_error(const TradeMeasure& test, const TradeMeasure& reference);

/// σ_yy / f of `m` at (x, y) [m] below the force, bilinear between its rows and columns; NaN
/// outside them.
double interpolate_below(const TradeMeasure& m, double x, double y);

/// The standard error of the mean of `n` realisations, relative to the mean of all of them: the
/// standard deviation of `runs` (all realisations, n ≤ runs.size() ≥ 2) over √n; the profile's
/// is ‖SE per cell‖₂ / ‖mean‖₂ on the first realisation's cells.
TradeError realisation_error(const std::vector<TradeMeasure>& runs, int n);

/// One measured point of a knob.
struct TradePoint {
  std::string knob;       ///< "dt_safety", "tolerances", "method", "every", "cell", "realizations", "N"
  std::string value;      ///< the setting, as its --set text (or the count)
  std::vector<std::string> sets;  ///< the scene overrides that make it ("key=value")
  double cost_s = 0.0;    ///< wall time of the point [s] (run; with preparation where the knob changes the packing)
  double cpu_s = 0.0;     ///< CPU time of the same, all threads [s]
  double steps = 0.0;     ///< timesteps of the run(s) [-]
  TradeError error;
  bool failed = false;    ///< unstable or refused (error infinite)
  std::string note;
};

/// What `--target-error` chose from a trade table.
struct TradeChoice {
  std::vector<std::string> sets;  ///< the scene overrides chosen
  std::vector<std::string> why;   ///< per knob: the value, its error and cost, the budget
  double predicted_error = 0.0;   ///< sum of the chosen points' errors [-]
  int realizations = 1;           ///< green: realisations for a standard error below the target
  double realization_error = 0.0; ///< the standard error predicted for them [-]
};

/// The fastest settings of the run knobs (dt_safety, tolerances, method, every) whose errors in
/// `quantity` add up to less than `target`: each knob gets an equal share of it and takes its
/// cheapest value (in CPU time) under that share (its most accurate value if none is). With `ensemble`, the
/// fewest realisations whose predicted standard error (σ/√n from the table's realisation sweep)
/// is below `target` too. The packing knobs (cell, N) are not chosen: they change what is measured.
TradeChoice choose_settings(const std::vector<TradePoint>& table, double target, const std::string& quantity,
                            bool ensemble);

}  // namespace granwave::analysis
