// granwave prepare: a jammed frictionless bidisperse packing at the target pressure -> packing.h5
// (the stage itself is run/stages.h's; here its flags are read and its work shown).
#include <memory>
#include <string>

#include "cli/commands.h"
#include "cli/common.h"
#include "cli/stage_output.h"
#include "run/scene.h"
#include "run/stages.h"

namespace granwave::cli {

namespace {

struct PrepareOptions {
  CommonOptions common;
  PrepareFlags flags;  // --from, --csv, --allow-material-change
};

void run_prepare(const PrepareOptions& o) {
  Scene scene = load_scene(o.common.input, o.common.sets);
  apply_threads(o.common, scene);
  const std::string dir = output_dir(o.common, scene, "prepare");
  // The statistics are printed even with --quiet, which silences only the progress bar.
  stage_prepare(scene, dir, false, o.flags, stage_output("prepare", !o.common.quiet));
}

}  // namespace

void register_prepare(CLI::App& app) {
  auto opts = std::make_shared<PrepareOptions>();
  auto* cmd = app.add_subcommand(
      "prepare",
      "Prepare a jammed bidisperse packing at the scene's target pressure (gas, compression, "
      "pressure servo, Newton equilibration to packing.force_tolerance x <f>; frictionless, or with the tangential "
      "springs in the equilibrium when packing.friction > 0), freeze the wall layers, and "
      "write <out>/packing.h5 with phi, Z, rattlers, p [N/m], <f> [N] and the max residual force.");
  cmd->add_option("scene", opts->common.input, "scene file (TOML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--from", opts->flags.from,
                  "import a packing (CSV '# box Lx=<m> Ly=<m>' + 'x,y,radius[,is_wall]', packing.h5, or a LAMMPS "
                  "data file NAME.data of atom_style sphere, types 1-2 mobile, 3-4 wall grains) instead of preparing one")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--csv", opts->flags.csv, "also export <out>/packing.csv");
  cmd->add_flag("--allow-material-change", opts->flags.allow_material_change,
                "--from a packing.h5 prepared with another material: use the scene's (masses rescaled to its density)");
  add_common_options(cmd, opts->common);
  cmd->footer("Scene keys read: material.*, packing.*, seed, threads.\n" + scene_key_reference());
  cmd->callback([opts] { run_prepare(*opts); });
}

}  // namespace granwave::cli
