#pragma once
/// Each granwave subcommand lives in its own cli/cmd_<name>.cpp and registers itself here.
#include <CLI/CLI.hpp>

namespace granwave::cli {

void register_prepare(CLI::App& app);
void register_run(CLI::App& app);
void register_analyze(CLI::App& app);
void register_render(CLI::App& app);
void register_figures(CLI::App& app);
void register_elastic(CLI::App& app);
void register_green(CLI::App& app);
void register_info(CLI::App& app);
void register_export(CLI::App& app);
void register_trade(CLI::App& app);
void register_paper(CLI::App& app);
void register_modes(CLI::App& app);

}  // namespace granwave::cli
