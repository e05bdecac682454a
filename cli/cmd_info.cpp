// granwave info: what a scene resolves to, or what an output file holds.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <tuple>

#include "cli/commands.h"
#include "cli/common.h"
#include "run/scene.h"
#include "io/analysis_file.h"
#include "io/granwave_file.h"
#include "io/packing_io.h"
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
  if (std::isfinite(a.static_solve)) std::printf("%-22s %.3g s\n", "static solve", a.static_solve);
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
void print_analysis(const std::string& path) {
  const io::AnalysisContent a = io::read_analysis_h5(path);
  if (a.waves)
    for (auto [m, s] : {std::pair{"envelope", &a.waves->envelope}, {"correlation", &a.waves->correlation},
                        {"front", &a.waves->front}})
      std::printf("%-22s %.4g +- %.2g m/s\n", (std::string("wave speed ") + m).c_str(), s->speed, s->speed_error);
  const io::StaticsContent& s = a.statics;
  for (auto [side, k, e] : {std::tuple{"below", s.width_slope_below, s.width_slope_below_error},
                            {"above", s.width_slope_above, s.width_slope_above_error}})
    std::printf("%-22s %.4g +- %.2g\n", (std::string("W/|y| ") + side).c_str(), k, e);
}

// The statistics of a packing.h5, with their units.
void print_packing(const std::string& path) {
  const PackingStats s = read_packing_h5(path).stats;
  for (auto [name, v, unit] : {std::tuple{"phi", s.phi, "1"}, {"z", s.z, "1"}, {"z_all", s.z_all, "1"},
                               {"rattlers", double(s.rattlers), "1"}, {"contacts", double(s.contacts), "1"},
                               {"pressure", s.pressure, "N/m"}, {"mean_force", s.mean_force, "N"},
                               {"max_residual_force", s.max_residual, "N"},
                               {"max_residual_relative", s.max_residual_rel, "1"}, {"wall_seconds", s.wall_seconds, "s"}})
    std::printf("%-22s %.6g %s\n", name, v, unit);
}

// Every dataset with its shape (as h5py's .shape), type, unit, the dimension scales of its axes
// (the dimensions xarray shows) and its description where short: `h5ls -r` with units.
void print_datasets(const std::string& path) {
  std::vector<std::array<std::string, 6>> rows{{"dataset", "shape", "type", "unit", "axes", "description"}};
  for (const io::DatasetEntry& e : io::list_datasets(path)) {
    std::string shape = "(", axes;
    for (std::size_t k = 0; k < e.shape.size(); ++k) {
      shape += (k ? ", " : "") + std::to_string(e.shape[k]);
      axes += (k ? "," : "") + (e.scales[k].empty() ? std::string("-") : e.scales[k]);
    }
    shape += e.shape.size() == 1 ? ",)" : ")";
    if (axes.find_first_not_of("-,") == std::string::npos) axes.clear();  // no dimension scale
    std::size_t cut = 57;  // a long description is cut, not inside a UTF-8 character
    while (cut > 0 && cut < e.description.size() && (static_cast<unsigned char>(e.description[cut]) & 0xC0) == 0x80) --cut;
    rows.push_back({e.name, shape, e.type, e.unit, axes,
                    e.description.size() <= 60 ? e.description : e.description.substr(0, cut) + "..."});
  }
  std::array<int, 5> width{};
  for (const auto& r : rows)
    for (std::size_t c = 0; c < width.size(); ++c) width[c] = std::max(width[c], static_cast<int>(r[c].size()));
  std::printf("\n");
  for (const auto& r : rows)
    std::printf("%-*s  %-*s  %-*s  %-*s  %-*s  %s\n", width[0], r[0].c_str(), width[1], r[1].c_str(), width[2],
                r[2].c_str(), width[3], r[3].c_str(), width[4], r[4].c_str(), r[5].c_str());
}

}  // namespace

void register_info(CLI::App& app) {
  auto opts = std::make_shared<CommonOptions>();
  auto* cmd = app.add_subcommand("info",
                                 "Print the fully resolved scene (every key with its unit), or the provenance and "
                                 "statistics stored in a granwave HDF5 file, then every dataset with its shape, type, "
                                 "unit and axes.");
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
      const io::FileKind kind = io::file_kind(opts->input);
      const io::StoredProvenance p = io::read_provenance(opts->input);
      if (kind == io::FileKind::other && !p.granwave_version)
        throw InputError(opts->input + ": an HDF5 file, but not one of granwave's: no granwave_version attribute and "
                         "none of /grains (packing.h5), /reference (run.h5), /statics (analysis.h5)");
      for (auto [name, v] : {std::pair{"granwave_version", &p.granwave_version}, {"git_hash", &p.git_hash},
                             {"scene_name", &p.scene_name}}) {
        if (*v) std::printf("%-16s %s\n", name, (*v)->c_str());
      }
      if (p.seed) std::printf("%-16s %.0f\n", "seed", *p.seed);
      if (p.command) std::printf("%-16s %s\n", "command", p.command->c_str());
      if (kind == io::FileKind::packing) print_packing(opts->input);
      if (kind == io::FileKind::run) print_run(opts->input);
      if (kind == io::FileKind::analysis) print_analysis(opts->input);
      print_datasets(opts->input);
      return;
    }
    Scene s = load_scene(opts->input, opts->sets);
    std::printf("# resolved scene from %s\n%s", opts->input.c_str(), resolved_scene_toml(s).c_str());
  });
}

}  // namespace granwave::cli
