// granwave info: what a scene resolves to, or what an output file holds.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "cli/commands.h"
#include "cli/common.h"
#include "run/scene.h"
#include "io/h5.h"
#include "io/run_file.h"
#include "core/errors.h"

namespace granwave::cli {
namespace {

// The numbers of a run.h5 a reader looks for first (docs/commands/info.md), with their units,
// through the one run reader (io/run_file.h): a run of an earlier layout is refused by name.
void print_run(const std::string& path) {
  const io::RunFile run(path);
  const io::RunAttributes a = run.attributes();
  if (!a.status.empty()) std::printf("%-22s %s\n", "status", a.status.c_str());
  std::printf("%-22s %.6g s\n", "timestep", a.timestep);
  const double f = std::hypot(a.force_x, a.force_y);
  std::printf("%-22s %.6g N (f/<f> = %.6g, <f> = %.6g N)\n", "force", f, f / a.mean_force, a.mean_force);
  if (run.file().has_attr("/", "static_solve_s"))
    std::printf("%-22s %.3g s\n", "static solve", run.file().read_attr_double("/", "static_solve_s"));
  if (run.has_probes()) {
    const io::ProbeSeries p = run.probes();
    if (!p.time.empty()) std::printf("%-22s %zu samples up to t = %.6g s\n", "probe series", p.time.size(), p.time.back());
  }
  if (!run.has_events()) return;
  const std::vector<io::RunEvent> events = run.events();
  long steps = 0;
  for (const io::RunEvent& e : events) steps = std::max(steps, e.step);
  std::printf("%-22s %zu\n", "events", events.size());
  if (!events.empty()) std::printf("%-22s %ld\n", "steps", steps);
  for (const io::RunEvent& e : events)
    if (e.kind == "equilibrium") std::printf("%-22s %.6g s\n", "equilibrium at", e.time);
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
  cmd->add_option("input", opts->input, "scene.toml or a granwave .h5 file")->check(CLI::ExistingFile);
  cmd->add_option("--set", opts->sets, "override a scene key (scene input only)");
  auto keys = std::make_shared<bool>(false);
  cmd->add_flag("--keys", *keys, "print every scene key with its default, unit, range and meaning as a Markdown table "
                                 "(docs/scene_keys.md), instead of reading an input");
  cmd->callback([opts, keys] {
    if (*keys) {
      if (!opts->input.empty() || !opts->sets.empty()) throw InputError("--keys takes no input and no --set");
      std::fputs(scene_key_markdown().c_str(), stdout);
      return;
    }
    if (opts->input.empty()) throw InputError("info: give a scene.toml or a granwave .h5 file (or --keys)");
    const auto ext = std::filesystem::path(opts->input).extension().string();
    if (ext == ".h5") {
      if (!opts->sets.empty()) throw InputError("--set applies to a scene input, not to " + opts->input);
      auto f = h5::File::open(opts->input);
      bool granwave_file = f.has_attr("/", "granwave_version");
      for (const char* g : {"/grains", "/reference", "/probes", "/events", "/waves", "/statics"}) granwave_file |= f.exists(g);
      if (!granwave_file)
        throw InputError(opts->input + ": an HDF5 file, but not one of granwave's: no granwave_version attribute and "
                         "none of /grains (packing.h5), /reference, /probes (run.h5), /statics (analysis.h5)");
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
      if (f.exists("/probes") || f.exists("/events")) print_run(opts->input);
      if (f.exists("/waves") || f.exists("/statics")) print_analysis(f);
      return;
    }
    Scene s = load_scene(opts->input, opts->sets);
    std::printf("# resolved scene from %s\n%s", opts->input.c_str(), resolved_scene_toml(s).c_str());
  });
}

}  // namespace granwave::cli
