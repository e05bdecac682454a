// granwave run: apply the point force to a packing and record the transient into run.h5 (the
// stage itself is run/stages.h's; here its flags are read and its work shown).
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/common.h"
#include "cli/stage_output.h"
#include "cli/target_error.h"
#include "core/errors.h"
#include "run/scene.h"
#include "run/stages.h"

namespace granwave::cli {

void register_run(CLI::App& app) {
  auto opts = std::make_shared<CommonOptions>();
  auto packing = std::make_shared<std::string>();
  auto flags = std::make_shared<RunFlags>();
  auto* cmd = app.add_subcommand(
      "run",
      "Apply the point force (run.force_amplitude x <f>, default 1e-6, downward on the grain nearest the centre) "
      "to a prepared packing with friction run.friction (or, with run.source = \"row\", a force on every grain of "
      "one row, uniform or cos(2 pi m x / L_x), as a step or a Ricker pulse run.source_pulse), and record the "
      "transient until equilibrium: probe "
      "series of the response stress [N/m], snapshots, events (A, B, A', B', equilibrium) and the final static "
      "response into <out>/run.h5 and events.jsonl.");
  cmd->add_option("scene", opts->input, "scene file (TOML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--packing", *packing, "packing.h5 or packing.csv (default <out>/packing.h5)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--resume", flags->resume,
                "continue an interrupted run from <out>/run.interrupted.h5 or <out>/run.checkpoint.h5 (the later "
                "one; written every run.checkpoint_every s of wall time); same scene, packing and threads give the "
                "bits of the uninterrupted run");
  cmd->add_flag("--allow-material-change", flags->allow_material_change,
                "run a packing.h5 prepared with another material with the scene's (G, nu; masses rescaled to its "
                "density); refused otherwise");
  add_test_interrupt_option(cmd, flags->test_interrupt);
  auto target = std::make_shared<TargetOptions>();
  add_target_options(cmd, *target);
  add_common_options(cmd, *opts);
  cmd->callback([opts, packing, flags, target] {
    std::vector<std::string> sets = opts->sets;
    if (target->error > 0.0) {
      const auto choice = choose_for_target(*target, opts->input, opts->sets, false, opts->quiet, flags->attributes);
      sets.insert(sets.begin(), choice.sets.begin(), choice.sets.end());
    }
    Scene scene = load_scene(opts->input, sets);
    apply_threads(*opts, scene);
    const std::string dir = output_dir(*opts, scene, "run");
    const std::string pk = packing->empty() ? dir + "/packing.h5" : *packing;
    if (!std::filesystem::exists(pk))
      throw InputError(pk + ": no packing; run 'granwave prepare " + opts->input + "' first or pass --packing");
    stage_run(scene, pk, dir, opts->quiet, *flags, stage_output("run", !opts->quiet));
  });
}

}  // namespace granwave::cli
