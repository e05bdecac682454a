// granwave info: what a scene resolves to, or what an output file holds.
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "cli/commands.h"
#include "cli/common.h"
#include "cli/scene.h"
#include "io/h5.h"
#include "sim/errors.h"

namespace granwave::cli {
namespace {

// The numbers of a run.h5 a reader looks for first (README "granwave info"), with their units.
void print_run(const h5::File& f) {
  auto attr = [&](const char* name) { return f.has_attr("/", name) ? f.read_attr_double("/", name) : std::nan(""); };
  if (f.has_attr("/", "status")) std::printf("%-22s %s\n", "status", f.read_attr_string("/", "status").c_str());
  std::printf("%-22s %.6g s\n", "timestep", attr("timestep_s"));
  std::printf("%-22s %.6g N (f/<f> = %.6g, <f> = %.6g N)\n", "force",
              std::hypot(attr("force_x_N"), attr("force_y_N")), attr("force_amplitude"), attr("mean_force_N"));
  if (f.exists("/probes/time")) {
    const auto t = f.read_doubles("/probes/time");
    if (!t.empty()) std::printf("%-22s %zu samples up to t = %.6g s\n", "probe series", t.size(), t.back());
  }
  if (!f.exists("/events/kind")) return;
  const auto kind = f.read_strings("/events/kind");
  const auto step = f.read_doubles("/events/step"), time = f.read_doubles("/events/time");
  std::printf("%-22s %zu\n", "events", kind.size());
  if (!step.empty()) std::printf("%-22s %.0f\n", "steps", step.back());
  for (std::size_t k = 0; k < kind.size() && k < time.size(); ++k)
    if (kind[k] == "equilibrium") std::printf("%-22s %.6g s\n", "equilibrium at", time[k]);
}

// The headline results of an analysis.h5: the wave speeds and the width slopes.
void print_analysis(const h5::File& f) {
  for (const char* m : {"envelope", "correlation", "front"}) {
    const std::string g = std::string("/waves/speed/") + m;
    if (!f.exists(g + "/speed")) continue;
    std::printf("%-22s %.4g +- %.2g m/s\n", (std::string("wave speed ") + m).c_str(), f.read_scalar(g + "/speed"),
                f.exists(g + "/speed_error") ? f.read_scalar(g + "/speed_error") : std::nan(""));
  }
  for (const char* side : {"below", "above"}) {
    const std::string d = std::string("/statics/width_slope_") + side;
    if (!f.exists(d)) continue;
    std::printf("%-22s %.4g +- %.2g\n", (std::string("W/|y| ") + side).c_str(), f.read_scalar(d),
                f.exists(d + "_error") ? f.read_scalar(d + "_error") : std::nan(""));
  }
}

}  // namespace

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
        std::printf("%-22s %.6g %s\n", s, f.read_scalar(name), (f.has_attr(name, "unit") ? f.read_attr_string(name, "unit") : std::string()).c_str());
      }
      if (f.exists("/probes") || f.exists("/events")) print_run(f);
      if (f.exists("/waves") || f.exists("/statics")) print_analysis(f);
      return;
    }
    Scene s = load_scene(opts->input, opts->sets);
    std::printf("# resolved scene from %s\n%s", opts->input.c_str(), resolved_scene_toml(s).c_str());
  });
}

}  // namespace granwave::cli
