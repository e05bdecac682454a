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

namespace granwave::io {

/// The errors of a trade point, each relative to the reference's value [1]; NaN where the point or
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

/// One measured point of a knob.
struct TradePoint {
  std::string knob;       ///< "dt_safety", "tolerances", "method", "every", "cell", "realizations", "N"
  std::string value;      ///< the setting, as its --set text (or the count)
  std::vector<std::string> sets;  ///< the scene overrides that make it ("key=value")
  double cost_s = 0.0;    ///< wall time of the point [s] (run; with preparation where the knob changes the packing)
  double cpu_s = 0.0;     ///< CPU time of the same, all threads [s]
  double steps = 0.0;     ///< timesteps of the run(s) [1]
  TradeError error;
  TradeError stated;      ///< realizations only: the groups' own stated standard errors
  bool failed = false;    ///< unstable or refused (error infinite)
  std::string note;
};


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

/// A trade.h5 read whole.
struct TradeTable {
  TradeProvenance provenance;  ///< how it was made (scene_text empty if it does not record it)
  std::vector<TradePoint> points;
};

/// Writes `path` (under a temporary name, renamed when complete).
void write_trade(const std::string& path, const std::vector<TradePoint>& points, const TradeProvenance& prov);
/// Reads a trade.h5; InputError naming the file if it is not one or holds no knob.
TradeTable read_trade(const std::string& path);

}  // namespace granwave::io
