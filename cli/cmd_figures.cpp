// granwave figures: the paper's plots (Figs. 2, 3a, 4a, 4b, spectra) and the wave field's
// (dispersion, coherence) drawn with matplotlib by
// scripts/figures.py (a driver; one module per figure beside it, scripts/figures_*.py) from
// whatever the given analysis.h5 / run.h5 / packing.h5 files contain.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/common.h"
#include "io/granwave_file.h"
#include "io/packing_io.h"
#include "io/run_file.h"
#include "core/errors.h"
#include "core/process.h"

namespace granwave::cli {

namespace fs = std::filesystem;

namespace {

struct FiguresOptions {
  std::vector<std::string> inputs;
  std::string out;     // default: <folder of the first input>/figures
  std::string python;  // default: $GRANWAVE_PYTHON, else /usr/bin/python3
  std::string script;  // default: found as described in find_script
  bool quiet = false;  // --quiet: figures.py prints only warnings and errors
  std::string formats = "png,pdf,svg";
};

// Debian's python3 has matplotlib and h5py; the `python3` first on PATH may be a bare pyenv.
constexpr const char* default_python = "/usr/bin/python3";

fs::path executable_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

// scripts/figures.py: $GRANWAVE_FIGURES_SCRIPT; the source tree this file was compiled from
// (__FILE__ is cli/cmd_figures.cpp there); ../scripts and scripts beside the executable; the
// current folder's scripts/.
std::string find_script(std::vector<std::string>& tried) {
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("GRANWAVE_FIGURES_SCRIPT"); env && *env) candidates.emplace_back(env);
  const fs::path source = fs::path(__FILE__).parent_path().parent_path();
  if (source.is_absolute()) candidates.push_back(source / "scripts" / "figures.py");
  const fs::path exe = executable_dir();
  if (!exe.empty()) {
    candidates.push_back(exe.parent_path() / "scripts" / "figures.py");
    candidates.push_back(exe / "scripts" / "figures.py");
  }
  candidates.push_back(fs::current_path() / "scripts" / "figures.py");
  for (const auto& c : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(c, ec)) return c.string();
    tried.push_back(c.string());
  }
  return {};
}


void run_figures(const FiguresOptions& o) {
  // Checked here, before Python starts: missing, not HDF5, truncated, a checksum that fails, a
  // run's or packing's chunk zeroed with its checksum. Each an InputError naming the file, where
  // h5py would end the script in a traceback.
  for (const auto& in : o.inputs) {
    io::verify_checksums(in);
    const io::FileKind kind = io::file_kind(in);
    if (kind == io::FileKind::run) io::RunFile(in).reference();
    else if (kind == io::FileKind::packing) read_packing_h5(in);
  }
  std::string python = o.python;
  if (python.empty()) {
    const char* env = std::getenv("GRANWAVE_PYTHON");
    python = env && *env ? env : default_python;
  }
  if (::access(python.c_str(), X_OK) != 0)
    throw InputError(python + " is not installed (figures need Debian's python3 with matplotlib and h5py: "
                     "apt-get install python3-matplotlib python3-h5py; or --python / $GRANWAVE_PYTHON)");
  std::string script = o.script;
  if (script.empty()) {
    std::vector<std::string> tried;
    script = find_script(tried);
    if (script.empty()) {
      std::string list;
      for (const auto& t : tried) list += "\n  " + t;
      throw InputError("scripts/figures.py not found; looked at:" + list + "\n(set GRANWAVE_FIGURES_SCRIPT or --script)");
    }
  } else if (!fs::is_regular_file(script)) {
    throw InputError("--script " + script + ": no such file");
  }
  fs::path out = o.out;
  if (out.empty()) {
    const fs::path parent = fs::path(o.inputs.front()).parent_path();
    out = (parent.empty() ? fs::path(".") : parent) / "figures";
  }
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw InputError("--out " + out.string() + ": cannot create the folder: " + ec.message());
  lock_folder_for_process(out.string(), "figures");

  std::vector<std::string> argv{python, script, "--out", out.string()};
  if (o.quiet) argv.push_back("--quiet");
  argv.insert(argv.end(), {"--formats", o.formats});
  argv.insert(argv.end(), o.inputs.begin(), o.inputs.end());
  const int rc = run_program(argv, {{"MPLBACKEND", "Agg"}});  // no display needed, whatever DISPLAY says
  if (rc == 0) return;
  if (rc == 2)
    throw InputError("figures.py refused: see its message above (an input it cannot use, or a Python module "
                     "missing from " + python + ")");
  std::fprintf(stderr, "granwave: error: %s %s failed (exit status %d)\n", python.c_str(), script.c_str(), rc);
  std::exit(rc > 0 && rc < 256 ? rc : 1);
}

}  // namespace

void register_figures(CLI::App& app) {
  auto opts = std::make_shared<FiguresOptions>();
  auto* cmd = app.add_subcommand(
      "figures",
      "Plot the paper's figures as PNG, PDF and SVG with matplotlib (scripts/figures.py, run by /usr/bin/python3) from "
      "whatever the files contain: sigma_yy(t) at the probes with the A, B, A', B' events (Fig. 3a, run.h5; its inset, "
      "the static sigma_yy l/f with the wall rows masked, from the run's analysis.h5); "
      "static profiles sigma_xx, sigma_yy, sigma_xy at several depths (Fig. 4a, with the elastic curves of an "
      "analysis.h5); the width W against depth (Fig. 4b); Z and phi against p (Fig. 2, several packing.h5); "
      "probe spectra; with a wave field, omega(k) of both branches over their power map with the moduli's c_L k and "
      "c_T k (dispersion.png) and the coherent fraction with the depth decay (coherence.png). What is missing is "
      "skipped and said.");
  cmd->add_option("inputs", opts->inputs, "analysis.h5, run.h5 and/or packing.h5 files")->required();
  cmd->add_option("--out", opts->out, "output folder (default: <folder of the first input>/figures)");
  cmd->add_option("--python", opts->python, "Python interpreter (default $GRANWAVE_PYTHON, else /usr/bin/python3)");
  cmd->add_option("--script", opts->script, "figures script (default: scripts/figures.py of the source tree)");
  cmd->add_flag("--quiet", opts->quiet, "print nothing but warnings and errors");
  cmd->add_option("--formats", opts->formats, "comma-separated file formats of every figure: png, pdf, svg")
      ->capture_default_str()
      ->check([](const std::string& v) {
        std::size_t start = 0;
        while (start <= v.size()) {
          const std::size_t end = std::min(v.find(',', start), v.size());
          const std::string f = v.substr(start, end - start);
          if (f != "png" && f != "pdf" && f != "svg") return "'" + f + "' is not one of png, pdf, svg";
          start = end + 1;
        }
        return std::string();
      });
  cmd->callback([opts] { run_figures(*opts); });
}

}  // namespace granwave::cli
