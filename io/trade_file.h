#pragma once
/// trade.h5 (`granwave trade`): one group per knob, one row per setting from cheapest to most
/// accurate, every dataset with its units; and the reader `--target-error --trade FILE` uses.
///   /                 attrs: layout = "granwave trade", scene, scene_name, seed, granwave_version,
///                            git_hash, command, quick, load_average (1 min, at start and end),
///                            depends_on ("key = value" lines: the scene keys the table holds for
///                            only, e.g. packing.pressure, run.friction; --target-error refuses a
///                            scene that differs in one)
///   /<knob>/value     the setting (text), /<knob>/sets the scene overrides ("a=1;b=2")
///   /<knob>/cost_s, cpu_s [s], steps [1], failed [1]
///   /<knob>/error_W, error_profile, error_a_time, error_b_time, error_speed [1] (relative; NaN: none;
///                     realizations: the estimate of n against that of all, analysis::realisation_error)
///   /realizations/stated_W, stated_profile, stated_a_time, stated_b_time, stated_speed [1]: the
///                     groups' own stated standard errors beside the measured ones
#include <string>
#include <utility>
#include <vector>

#include "analysis/trade.h"

namespace granwave::analysis {

/// What a trade.h5 says besides its points.
struct TradeProvenance {
  std::string scene_text, scene_name, command;
  long seed = 0;
  bool quick = false;
  double load_start = 0.0, load_end = 0.0;  ///< 1-min load average [1]
  /// The scene keys the measured errors depend on, with their values as TOML text, in order
  /// (cli/target_error.h trade_dependencies); empty in a table written before they were recorded.
  std::vector<std::pair<std::string, std::string>> depends_on;
  /// The realisation sweep holds measured errors (against all K, with stated_*); false in a table
  /// whose sweep is the standard error σ/√k of per-packing values, which misses the bias.
  bool measured_realisations = false;
};

/// Writes `path` (under a temporary name, renamed when complete).
void write_trade(const std::string& path, const std::vector<TradePoint>& points, const TradeProvenance& prov);
/// Reads the points of a trade.h5; InputError naming the file if it is not one.
std::vector<TradePoint> read_trade(const std::string& path);
/// Reads what a trade.h5 says about how it was made (scene_text empty if it does not record it).
TradeProvenance read_trade_provenance(const std::string& path);

}  // namespace granwave::analysis
