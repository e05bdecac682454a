// granwave export: a packing.h5 or run.h5 in the formats of LAMMPS, OVITO and ParaView (io/).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>

#include "cli/commands.h"
#include "cli/common.h"
#include "run/scene.h"
#include "io/export_source.h"
#include "io/grain_tables.h"
#include "io/lammps.h"
#include "io/run_file.h"
#include "io/text_file.h"
#include "io/xdmf.h"
#include "core/errors.h"
#include "core/progress.h"

namespace granwave::cli {

namespace {

struct ExportOptions {
  std::string input, format, out;
  bool force = false;
  bool quiet = false;
};

// format → the file name beside the input when --out is not given (%s: the input's stem).
const std::map<std::string, std::string> default_names = {
    {"lammps-data", "%s.data"}, {"lammps-dump", "%s.dump"}, {"lammps-local", "%s.contacts.dump"},
    {"xyz", "%s.xyz"},          {"csv", "%s.csv"},          {"lammps-input", "in.%s.lmp"},
    {"xdmf", "%s.xdmf"}};

void run_export(const ExportOptions& o) {
  namespace fs = std::filesystem;
  const std::string kind = io::granwave_file_kind(o.input);
  if (o.format == "xdmf" && kind == "packing")
    throw InputError(o.input + ": --format xdmf describes a run.h5 or analysis.h5 (their fields), not a packing");
  if (o.format != "xdmf" && kind == "analysis")
    throw InputError(o.input + ": an analysis.h5 holds fields, no grains: it exports only as --format xdmf");
  std::string out = o.out;
  const std::string stem = fs::path(o.input).stem().string();
  if (out.empty()) {
    char name[512];
    std::snprintf(name, sizeof name, default_names.at(o.format).c_str(), stem.c_str());
    out = (fs::path(o.input).parent_path() / name).string();
  }
  // Written over its own input, even with --force, the export would destroy what it reads.
  auto refuse_own_input = [&](const std::string& path) {
    std::error_code ec;
    if (fs::equivalent(path, o.input, ec))
      throw InputError("--out: " + path + " is the input file " + o.input +
                       " itself; the export would overwrite what it reads (choose another --out)");
  };
  refuse_own_input(out);
  {
    // The folder of --out is made when missing (as `prepare --out` makes its folder).
    const std::string folder = fs::path(out).parent_path().string();
    if (!folder.empty()) fs::create_directories(folder);
    lock_folder_for_process(folder.empty() ? "." : folder, "export");
  }
  std::vector<std::string> wrote, up_to_date;
  // Writes `path`; an existing file is kept, no error, when it holds what this export would write
  // (`granwave run` and `analyze` write NAME.xdmf beside their file, `--format lammps-data` the data
  // file that `--format lammps-input` reads); a different one needs --force.
  auto write_unless_same = [&](const std::string& path, const std::function<void(const std::string&)>& write) {
    std::error_code ec;
    if (o.force || !fs::exists(path, ec)) {
      write(path);
      wrote.push_back(path);
      return;
    }
    const std::string fresh = path + ".export";
    write(fresh);
    const bool same = io::same_bytes(fresh, path);
    fs::remove(fresh, ec);
    if (!same) io::refuse_existing(path, false);
    up_to_date.push_back(path);
  };
  if (o.format == "xdmf") {
    write_unless_same(out, [&](const std::string& path) {
      kind == "run" ? io::write_run_xdmf(o.input, path) : io::write_analysis_xdmf(o.input, path);
    });
  } else {
    io::refuse_existing(out, o.force);
    wrote.push_back(out);
    io::ExportSource src;
    if (kind == "packing") {
      src = io::read_packing_source(o.input);
    } else {
      const Scene scene = parse_scene(io::RunFile(o.input).attributes().scene_text, o.input + " (attribute scene)");
      src = io::read_run_source(o.input, scene.material, scene.run);
    }
    // Frames of many grain snapshots can take a while: a bar once the export has taken 1 s.
    Progress bar("export", !o.quiet);
    const auto start = std::chrono::steady_clock::now();
    bool shown = false;
    const io::FrameProgress progress = [&](std::size_t done, std::size_t total) {
      if (!shown && std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < 1.0) return;
      shown = true;
      bar.update(static_cast<double>(done) / static_cast<double>(total),
                 std::to_string(done) + "/" + std::to_string(total) + " frames");
    };
    if (o.format == "lammps-data") io::write_lammps_data(out, src);
    if (o.format == "lammps-dump") io::write_lammps_dump(out, src, progress);
    if (o.format == "lammps-local") io::write_lammps_local(out, src, progress);
    if (o.format == "xyz") io::write_xyz(out, src, progress);
    if (shown) bar.finish();
    if (o.format == "csv") io::write_csv(out, src);
    if (o.format == "lammps-input") {
      // The input reads a data file of the same grains beside it: in.NAME.lmp reads NAME.data.
      std::string prefix = fs::path(out).stem().string();
      if (prefix.rfind("in.", 0) == 0) prefix = prefix.substr(3);
      const std::string data = (fs::path(out).parent_path() / (prefix + ".data")).string();
      refuse_own_input(data);
      write_unless_same(data, [&](const std::string& path) { io::write_lammps_data(path, src); });
      io::write_lammps_input(out, fs::path(data).filename().string(), src);
    }
  }
  if (!o.quiet) {
    for (const auto& w : wrote) std::printf("wrote           %s\n", w.c_str());
    for (const auto& w : up_to_date) std::printf("up to date      %s\n", w.c_str());
  }
}

}  // namespace

void register_export(CLI::App& app) {
  auto o = std::make_shared<ExportOptions>();
  auto* cmd = app.add_subcommand(
      "export",
      "Write a packing.h5 or run.h5 in the formats of other tools: a LAMMPS data file (atom_style sphere), a "
      "LAMMPS dump of the grains or a dump local of the contacts (OVITO), extended XYZ (OVITO, ASE), CSV, a LAMMPS "
      "input that reruns it with pair_style gran/hertz/history, or an XDMF file of a run (ParaView, time series) "
      "or analysis. "
      "Numbers with 17 significant digits. A packing, or a run without grain snapshots: one frame, the grains at "
      "their reference positions [m], a run adding its final displacement [m] and contact force changes [N]. A run "
      "with grain snapshots (probes.grain_snapshot_every > 0): lammps-dump and xyz hold one frame per snapshot "
      "(its time [s] and step; the positions then [m] and the displacement, velocity and force change), "
      "lammps-local the reference contacts in every frame (run.h5 records no contact force per snapshot) with "
      "their final force change.");
  cmd->add_option("input", o->input, "packing.h5, run.h5 (every format) or analysis.h5 (xdmf)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--format", o->format,
                  "lammps-data | lammps-dump (frames: OVITO, ASE) | lammps-local (contacts, as bonds) | xyz (frames, "
                  "extended XYZ) | csv | lammps-input (writes the input and the data file NAME.data it reads) | xdmf "
                  "(run.h5, analysis.h5)")
      ->required()
      ->check(CLI::IsMember({"lammps-data", "lammps-dump", "lammps-local", "xyz", "csv", "lammps-input", "xdmf"}));
  cmd->add_option("--out", o->out,
                  "output file, its folder made when missing (default beside the input: NAME.data, .dump, .contacts.dump, .xyz, .csv, in.NAME.lmp, "
                  ".xdmf); an XDMF file refers to the run.h5 by its relative path");
  cmd->add_flag("--force", o->force,
                "replace existing output files (refused otherwise; an existing XDMF or lammps-input data file "
                "identical to the one exported, as run, analyze and --format lammps-data write it, is left as it is)");
  cmd->add_flag("--quiet", o->quiet, "print nothing on success");
  cmd->callback([o] { run_export(*o); });
}

}  // namespace granwave::cli
