#include "cli/target_error.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "cli/common.h"
#include "core/errors.h"
#include "io/trade_file.h"

namespace granwave::cli {

namespace {

/// A value as the TOML text --set takes; doubles to 12 digits, so that a value written and read
/// back compares equal.
std::string toml(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.12g", v);
  return b;
}
std::string toml(int v) { return std::to_string(v); }
std::string toml(bool v) { return v ? "true" : "false"; }
std::string toml(const std::string& v) { return "\"" + v + "\""; }

/// `text` as one shell word: in single quotes unless it is plain.
std::string shell_word(const std::string& text) {
  if (text.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_.,=+-/:") == std::string::npos)
    return text;
  std::string q = "'";
  for (char c : text) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

void add_target_options(CLI::App* cmd, TargetOptions& o) {
  cmd->add_option("--target-error", o.error,
                  "choose the fastest settings (run.dt_safety, the equilibrium tolerances, run.method, probes.every"
                  "; green: and the realisations) whose measured relative error in --quantity stays below this, from "
                  "a trade table (granwave trade) of this scene; --set keys still win")
      ->check(CLI::Validator(
          [](std::string& v) {  // CLI::Range lets NaN through (every comparison with it is false)
            const double e = std::strtod(v.c_str(), nullptr);
            return std::isfinite(e) ? std::string() : "must be a finite number, got " + v;
          },
          "FINITE"))
      ->check(CLI::Range(1e-12, 10.0));
  cmd->add_option("--quantity", o.quantity, "what --target-error bounds: W (W/y), profile (sigma_yy, relative L2), "
                                            "arrival (A and B times) or speed")
      ->check(CLI::IsMember({"W", "profile", "arrival", "speed"}))
      ->capture_default_str();
  cmd->add_option("--trade", o.trade, "trade.h5 of granwave trade for --target-error (default: <scene>.trade.h5 "
                                      "beside the scene file)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--trade-anyway", o.trade_anyway,
                "use the trade table even if it was measured on a scene that differs in a key its errors depend on "
                "(packing.n_grains, pressure, friction, walls, tile_x, tile_y; run.friction, method), or (green) whose "
                "realisation sweep predates the measured error of k realisations, with a warning: refused otherwise "
                "(exit 2), as its errors need not hold");
}

std::string trade_table_path(const TargetOptions& o, const std::string& scene_path) {
  if (!o.trade.empty()) return o.trade;
  std::filesystem::path p(scene_path);
  p.replace_extension(".trade.h5");
  if (std::filesystem::exists(p)) return p.string();
  throw InputError("--target-error: no trade table for " + scene_path + " (looked for " + p.string() +
                   "); measure one with 'granwave trade " + scene_path + "' and pass its trade.h5 with --trade");
}

std::vector<std::pair<std::string, std::string>> trade_dependencies(const Scene& s) {
  return {
      {"packing.n_grains", toml(s.packing.n_grains)},
      {"packing.pressure", toml(s.packing.pressure)},
      {"packing.friction", toml(s.packing.friction)},
      {"packing.walls", toml(s.packing.walls)},
      {"packing.tile_x", toml(s.packing.tile_x)},
      {"packing.tile_y", toml(s.packing.tile_y)},
      {"run.friction", toml(s.run.friction)},
      {"run.method", toml(std::string(run_method_name(s.run.method)))},
  };
}

std::vector<std::string> trade_scene_differences(const std::string& table, const Scene& scene) {
  const io::TradeProvenance prov = io::read_trade(table).provenance;
  std::vector<std::pair<std::string, std::string>> recorded = prov.depends_on;
  if (recorded.empty()) {  // a table from before depends_on: its resolved scene, if it has one
    if (prov.scene_text.empty()) return {"scene: not recorded in the table"};
    try {
      recorded = trade_dependencies(parse_scene(prov.scene_text, table + " (scene attribute)"));
    } catch (const InputError& e) {
      return {std::string("scene: the table's cannot be read (") + e.what() + ")"};
    }
  }
  std::vector<std::string> out;
  for (const auto& [key, value] : trade_dependencies(scene)) {
    std::string theirs = "not recorded";
    for (const auto& [k, v] : recorded)
      if (k == key) theirs = v;
    if (theirs != value) out.push_back(key + ": " + theirs + " in the table, " + value + " in this scene");
  }
  return out;
}

analysis::TradeChoice choose_for_target(const TargetOptions& o, const std::string& scene_path,
                                        const std::vector<std::string>& sets, bool ensemble, bool quiet,
                                        std::vector<std::pair<std::string, std::string>>& attributes) {
  const std::string table = trade_table_path(o, scene_path);
  const std::vector<std::string> differ = trade_scene_differences(table, load_scene(scene_path, sets));
  if (!differ.empty()) {
    std::string list, how = "granwave trade " + scene_path;
    for (const auto& d : differ) list += "\n  " + d;
    for (const auto& s : sets) how += " --set " + shell_word(s);
    const std::string what = "--target-error: the trade table " + table +
                             " was measured on another scene; its errors need not hold for this one:" + list;
    if (!o.trade_anyway)
      throw InputError(what + "\nMeasure this scene's own table with '" + how +
                       " [--quick] --out DIR' and pass it with --trade DIR/trade.h5, or pass --trade-anyway to use "
                       "this one regardless");
    warn(what + "\n(--trade-anyway: used regardless)");
    std::string joined;
    for (const auto& d : differ) joined += (joined.empty() ? "" : "; ") + d;
    attributes.push_back({"target_trade_scene_differs", joined});
  }
  if (ensemble && !io::read_trade(table).provenance.measured_realisations) {
    const std::string what = "--target-error: the realisation sweep of " + table +
                             " is the standard error sigma/sqrt(k) of per-packing values, which misses the bias "
                             "of the ensemble's estimator";
    if (!o.trade_anyway)
      throw InputError(what + "; rerun the granwave trade that made it (its command attribute; into the same --out, "
                              "the points it measured are reused) to measure the error of k realisations against all, or pass "
                              "--trade-anyway to use it regardless");
    warn(what + " (--trade-anyway: used regardless)");
    attributes.push_back({"target_trade_realisations", "standard errors, no bias"});
  }
  const analysis::TradeChoice c = analysis::choose_settings(io::read_trade(table).points, o.error, o.quantity, ensemble);
  std::string chosen, why;
  for (const auto& s : c.sets) chosen += (chosen.empty() ? "" : "; ") + s;
  for (const auto& w : c.why) why += (why.empty() ? "" : "\n") + w;
  char head[200];
  std::snprintf(head, sizeof head, "%.3g in %s (predicted %.3g%s)", o.error, o.quantity.c_str(), c.predicted_error,
                ensemble ? " per run" : "");
  attributes.push_back({"target_error", head});
  attributes.push_back({"target_trade_table", table});
  attributes.push_back({"target_settings", chosen});
  attributes.push_back({"target_why", why});
  if (!quiet) {
    std::printf("target error    %s, from %s\n", head, table.c_str());
    for (const auto& w : c.why) std::printf("  chose         %s\n", w.c_str());
  }
  return c;
}

}  // namespace granwave::cli
