#pragma once
/// cli's side of the library's stages (run/stages.h): their work shown as a progress bar on
/// stderr and their summary on stdout, and the hidden test option of `run`.
#include <CLI/CLI.hpp>
#include <string>

#include "run/stages.h"

namespace granwave::cli {

/// A stage's output: a progress bar named `label` (core/progress.h; none unless `bar`), drawn from
/// the stage's first word about its work on; its summary to stdout.
StageOutput stage_output(const std::string& label, bool bar);
/// Adds the hidden --test-interrupt-at-step K[,kill] (tests only: an interrupt before step K, as
/// SIGINT would, or a SIGKILL there) to `cmd`.
void add_test_interrupt_option(CLI::App* cmd, TestInterrupt& test);

}  // namespace granwave::cli
