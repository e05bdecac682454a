#include "cli/stage_output.h"

#include <cstdio>
#include <memory>
#include <optional>

#include "core/progress.h"

namespace granwave::cli {

StageOutput stage_output(const std::string& label, bool bar) {
  StageOutput out;
  out.print = [](const std::string& text) { std::fputs(text.c_str(), stdout); };
  if (!bar) return out;
  // Made at the first word, so its elapsed time and ETA count the stage's loop, not its set-up.
  auto progress = std::make_shared<std::optional<Progress>>();
  auto shown = [progress, label]() -> Progress& {
    if (!*progress) progress->emplace(label);
    return **progress;
  };
  out.note = [shown](const std::string& line) { shown().note(line); };
  out.update = [shown](double fraction, const std::string& status) { shown().update(fraction, status); };
  out.finish = [shown](const std::string& status) { shown().finish(status); };
  return out;
}

void add_test_interrupt_option(CLI::App* cmd, TestInterrupt& test) {
  cmd->add_option_function<std::string>(
         "--test-interrupt-at-step",
         [&test](const std::string& v) {
           test.step = std::stol(v);
           test.kill = v.find(",kill") != std::string::npos;
         },
         "tests only: interrupt before step K, as SIGINT would (K,kill: SIGKILL there)")
      ->group("");  // hidden
}

}  // namespace granwave::cli
