#pragma once
/// `--target-error E [--quantity Q] [--trade FILE] [--trade-anyway]` of `run` and `green`: the
/// fastest settings whose measured error stays under E, from a trade table (analysis/trade.h)
/// measured on this scene.
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "analysis/trade.h"
#include "run/scene.h"

namespace granwave::cli {

struct TargetOptions {
  double error = 0.0;            ///< --target-error, relative [1]; 0 = not asked
  std::string quantity = "W";    ///< --quantity: W, profile, arrival or speed
  std::string trade;             ///< --trade trade.h5; default: the scene's <scene>.trade.h5 beside it
  bool trade_anyway = false;     ///< --trade-anyway: use a table measured on another scene (warns)
};

/// Adds --target-error, --quantity, --trade and --trade-anyway to a subcommand.
void add_target_options(CLI::App* cmd, TargetOptions& o);

/// The trade table for `scene_path`: --trade, else <scene without .toml>.trade.h5 beside the scene
/// file (the committed model of scenes/default.toml). InputError saying how to make one if none.
std::string trade_table_path(const TargetOptions& o, const std::string& scene_path);

/// The scene keys a trade table's errors depend on, in order, each with its value as TOML text:
/// what the packing is (N, pressure, preparation friction, walls, tiling) and how it is run
/// (friction, method). The other keys either are the knobs the table measures or do not change the
/// errors the table records much; a table is only valid for scenes that agree on these.
std::vector<std::pair<std::string, std::string>> trade_dependencies(const Scene& scene);

/// The keys of trade_dependencies where `table`'s scene and `scene` differ, as "key: V in the
/// table, W in this scene" (empty if none). A table that records neither depends_on nor its scene
/// differs in "scene: not recorded".
std::vector<std::string> trade_scene_differences(const std::string& table, const Scene& scene);

/// When --target-error was given: refuses (InputError, exit 2) a table measured on a scene that
/// differs from the scene of `scene_path` with the user's `sets` in a key of trade_dependencies,
/// naming each key and saying how to make this scene's table, unless --trade-anyway (then warns);
/// chooses the settings (and, with `ensemble`, the realisations), prints the choice and why unless
/// `quiet`, and returns it; the caller adds its `sets` before the user's own --set (which win).
/// `attributes` receives what to record in the outputs.
analysis::TradeChoice choose_for_target(const TargetOptions& o, const std::string& scene_path,
                                        const std::vector<std::string>& sets, bool ensemble, bool quiet,
                                        std::vector<std::pair<std::string, std::string>>& attributes);

}  // namespace granwave::cli
