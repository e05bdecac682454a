// granwave info: what a scene resolves to, or what an output file holds.
#include <cstdio>
#include <filesystem>

#include "cli/commands.h"
#include "cli/common.h"
#include "cli/scene.h"
#include "probes/h5.h"
#include "sim/errors.h"

namespace granwave::cli {

void register_info(CLI::App& app) {
  auto opts = std::make_shared<CommonOptions>();
  auto* cmd = app.add_subcommand("info",
                                 "Print the fully resolved scene (every key with its unit), or the provenance and "
                                 "statistics stored in a granwave HDF5 file.");
  cmd->add_option("input", opts->input, "scene.toml or a granwave .h5 file")->required()->check(CLI::ExistingFile);
  cmd->add_option("--set", opts->sets, "override a scene key (scene input only)");
  cmd->callback([opts] {
    const auto ext = std::filesystem::path(opts->input).extension().string();
    if (ext == ".h5") {
      if (!opts->sets.empty()) throw InputError("--set applies to a scene input, not to " + opts->input);
      auto f = h5::File::open(opts->input);
      for (const char* a : {"granwave_version", "git_hash", "scene_name", "seed", "command"}) {
        if (!f.has_attr("/", a)) continue;
        if (std::string(a) == "seed")
          std::printf("%-16s %.0f\n", a, f.read_attr_double("/", a));
        else
          std::printf("%-16s %s\n", a, f.read_attr_string("/", a).c_str());
      }
      for (const char* s : {"phi", "z", "z_all", "rattlers", "contacts", "pressure", "mean_force",
                            "max_residual_force", "max_residual_relative", "wall_seconds"}) {
        const std::string name = std::string("/stats/") + s;
        if (!f.exists(name)) continue;
        std::printf("%-22s %.6g %s\n", s, f.read_scalar(name), f.read_attr_string(name, "units").c_str());
      }
      return;
    }
    Scene s = load_scene(opts->input, opts->sets);
    std::printf("# resolved scene from %s\n%s", opts->input.c_str(), resolved_scene_toml(s).c_str());
  });
}

}  // namespace granwave::cli
