#include "cli/target_error.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "analysis/trade_file.h"
#include "sim/errors.h"

namespace granwave::cli {

void add_target_options(CLI::App* cmd, TargetOptions& o) {
  cmd->add_option("--target-error", o.error,
                  "choose the fastest settings (run.dt_safety, the equilibrium tolerances, run.method, probes.every"
                  "; green: and the realisations) whose measured relative error in --quantity stays below this, from "
                  "a trade table (granwave trade); --set keys still win")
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
}

std::string trade_table_path(const TargetOptions& o, const std::string& scene_path) {
  if (!o.trade.empty()) return o.trade;
  std::filesystem::path p(scene_path);
  p.replace_extension(".trade.h5");
  if (std::filesystem::exists(p)) return p.string();
  throw InputError("--target-error: no trade table for " + scene_path + " (looked for " + p.string() +
                   "); measure one with 'granwave trade " + scene_path + "' and pass its trade.h5 with --trade");
}

analysis::TradeChoice choose_for_target(const TargetOptions& o, const std::string& scene_path, bool ensemble,
                                        bool quiet, std::vector<std::pair<std::string, std::string>>& attributes) {
  const std::string table = trade_table_path(o, scene_path);
  const analysis::TradeChoice c = analysis::choose_settings(analysis::read_trade(table), o.error, o.quantity, ensemble);
  std::string sets, why;
  for (const auto& s : c.sets) sets += (sets.empty() ? "" : "; ") + s;
  for (const auto& w : c.why) why += (why.empty() ? "" : "\n") + w;
  char head[200];
  std::snprintf(head, sizeof head, "%.3g in %s (predicted %.3g%s)", o.error, o.quantity.c_str(), c.predicted_error,
                ensemble ? " per run" : "");
  attributes.push_back({"target_error", head});
  attributes.push_back({"target_trade_table", table});
  attributes.push_back({"target_settings", sets});
  attributes.push_back({"target_why", why});
  if (!quiet) {
    std::printf("target error    %s, from %s\n", head, table.c_str());
    for (const auto& w : c.why) std::printf("  chose         %s\n", w.c_str());
  }
  return c;
}

}  // namespace granwave::cli
