// granwave modes: the elastic moduli, lowest eigenmodes and density of states of a prepared
// packing's stiffness into <out>/modes.h5 (the stage is run/modes_stage.h's).
#include <filesystem>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "cli/common.h"
#include "cli/stage_output.h"
#include "core/errors.h"
#include "run/modes_stage.h"
#include "run/scene.h"

namespace granwave::cli {

void register_modes(CLI::App& app) {
  auto opts = std::make_shared<CommonOptions>();
  auto packing = std::make_shared<std::string>();
  auto flags = std::make_shared<ModesFlags>();
  auto* cmd = app.add_subcommand(
      "modes",
      "Linear vibrations and moduli of a prepared packing from its stiffness K about the reference state (walls "
      "fixed, rattlers out; tangential springs and rotations when run.friction > 0): the 2D elastic constants "
      "C [N/m] with the bulk and shear moduli and the speeds sqrt((B+G)/rho), sqrt(G/rho) [m/s]; the lowest "
      "eigenmodes omega [rad/s] of M^-1/2 K M^-1/2; the density of states D(omega) [s/rad]; into <out>/modes.h5.");
  cmd->add_option("scene", opts->input, "scene file (TOML): the material and run.friction")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--packing", *packing, "packing.h5 or packing.csv (default <out>/packing.h5)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--count", flags->count, "lowest eigenmodes to find (shift-invert Lanczos)")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  cmd->add_option("--moments", flags->moments,
                  "Chebyshev moments of the density of states (resolution ~ pi omega_max^2 / (2 moments) in omega^2)")
      ->check(CLI::Range(2, 1000000))
      ->capture_default_str();
  cmd->add_option("--vectors", flags->vectors, "random vectors of its trace estimate (noise ~ 1/sqrt(vectors x unknowns))")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  cmd->add_option("--points", flags->points, "frequencies from 0 to omega_max the density is given at")
      ->check(CLI::Range(2, 1000000))
      ->capture_default_str();
  cmd->add_flag("--stiffness", flags->stiffness,
                "also write K (compressed sparse columns) and the masses to modes.h5 /stiffness, for scipy");
  cmd->add_flag("--allow-material-change", flags->allow_material_change,
                "use a packing.h5 prepared with another material with the scene's (G, nu; masses rescaled)");
  add_common_options(cmd, *opts);
  cmd->callback([opts, packing, flags] {
    Scene scene = load_scene(opts->input, opts->sets);
    apply_threads(*opts, scene);
    const std::string dir = output_dir(*opts, scene, "modes");
    const std::string pk = packing->empty() ? dir + "/packing.h5" : *packing;
    if (!std::filesystem::exists(pk))
      throw InputError(pk + ": no packing; run 'granwave prepare " + opts->input + "' first or pass --packing");
    stage_modes(scene, pk, dir, opts->quiet, *flags, stage_output("modes", !opts->quiet));
  });
}

}  // namespace granwave::cli
