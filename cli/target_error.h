#pragma once
/// `--target-error E [--quantity Q] [--trade FILE]` of `run` and `green` (issue 11 §2): the fastest
/// settings whose measured error stays under E, from a trade table (analysis/trade.h).
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "analysis/trade.h"

namespace granwave::cli {

struct TargetOptions {
  double error = 0.0;            ///< --target-error, relative [-]; 0 = not asked
  std::string quantity = "W";    ///< --quantity: W, profile, arrival or speed
  std::string trade;             ///< --trade trade.h5; default: the scene's <scene>.trade.h5 beside it
};

/// Adds --target-error, --quantity and --trade to a subcommand.
void add_target_options(CLI::App* cmd, TargetOptions& o);

/// The trade table for `scene_path`: --trade, else <scene without .toml>.trade.h5 beside the scene
/// file (the committed model of scenes/default.toml). InputError saying how to make one if none.
std::string trade_table_path(const TargetOptions& o, const std::string& scene_path);

/// When --target-error was given: chooses the settings (and, with `ensemble`, the realisations),
/// prints the choice and why unless `quiet`, and returns it; the caller adds its `sets` before the
/// user's own --set (which win). `attributes` receives what to record in the outputs.
analysis::TradeChoice choose_for_target(const TargetOptions& o, const std::string& scene_path, bool ensemble,
                                        bool quiet, std::vector<std::pair<std::string, std::string>>& attributes);

}  // namespace granwave::cli
