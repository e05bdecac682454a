#pragma once
/// The speed/accuracy trade (`granwave trade`): what one run is judged by, its error against the
/// most accurate setting of a knob, the measured error of an estimate from fewer realisations, and
/// the choice of settings for a target error (`--target-error`).
#include <functional>
#include <string>
#include <vector>

#include "analysis/analysis.h"
#include "io/trade_file.h"

namespace granwave::analysis {

using io::TradeError;  // a trade table's errors and points: the file's model (io/trade_file.h)
using io::TradePoint;

/// The quantities of one run that a trade point is judged by.
struct TradeMeasure {
  double width_slope = 0.0;              ///< W/|y| below the force (slope through the origin) [1]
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

/// `test` against `reference` (the knob's most accurate setting). Arrival times are compared
/// probe by probe only when both runs have their probes at the same places.
TradeError trade_error(const TradeMeasure& test, const TradeMeasure& reference);

/// σ_yy / f of `m` at (x, y) [m] below the force, bilinear between its rows and columns; NaN
/// outside them.
double interpolate_below(const TradeMeasure& m, double x, double y);

/// A quantity estimated from a group of realisations: its value and its stated standard error.
struct GroupEstimate {
  double value = 0.0;  ///< the estimate [unit of the quantity]
  double error = 0.0;  ///< its stated standard error (NaN where it has none) [same unit]
};

/// The W/|y| estimate of the realisations [first, first + count) of a sweep, as the ensemble makes
/// it (green: the estimator over the group's fields, bias and all).
using WidthEstimator = std::function<GroupEstimate(std::size_t first, std::size_t count)>;

/// The realisation counts a sweep of `largest` realisations measures: 1, 2, 4, … below `largest`,
/// then `largest` itself, the reference (error 0 by definition).
std::vector<int> realisation_counts(int largest);

/// The measured error of an estimate from `k` realisations, relative to the estimate from all K =
/// runs.size() (k ≤ K): for each of the max(1, ⌊K/k⌋) disjoint groups of k consecutive
/// realisations, the group's estimate against all K's as trade_error measures it; then the RMS
/// over the groups, so it holds the estimator's bias at k as well as its noise. W/y is estimated by
/// `width` (empty: the mean of the runs' own width_slope); the other quantities by the group's mean
/// (the profile: the mean field at the first realisation's cells; A, B and the speed: the mean
/// time and speed). As the group is part of all K, the noise part is √(1 − k/K) of a group's
/// against the infinite ensemble. `stated`, if given, receives the RMS over the groups of their
/// own stated relative errors (W/y: `width`'s; the others: the standard error of the mean; NaN
/// for k = 1).
TradeError realisation_error(const std::vector<TradeMeasure>& runs, int k, const WidthEstimator& width = {},
                             TradeError* stated = nullptr);

/// What `--target-error` chose from a trade table.
struct TradeChoice {
  std::vector<std::string> sets;  ///< the scene overrides chosen
  std::vector<std::string> why;   ///< per knob: the value, its error and cost, the budget
  double predicted_error = 0.0;   ///< sum of the chosen points' errors [1]
  int realizations = 1;           ///< green: the fewest realisations whose measured error is below the target
  double realization_error = 0.0; ///< the error measured (or, beyond the table, extrapolated) for them [1]
};

/// The fastest settings of the run knobs (dt_safety, tolerances, method, every) whose errors in
/// `quantity` add up to less than `target`: each knob gets an equal share of it and takes its
/// cheapest value (in CPU time) under that share (its most accurate value if none is). With
/// `ensemble`, the fewest realisations whose measured error in the table's realisation sweep (the
/// estimate of k against that of all K, realisation_error) is below `target`, the reference row K
/// excluded; if none is, the largest measured k scaled as noise, k · (error / target)², and says so. The packing knobs (cell, N) are not chosen: they change what is measured.
TradeChoice choose_settings(const std::vector<TradePoint>& table, double target, const std::string& quantity,
                            bool ensemble);

}  // namespace granwave::analysis
