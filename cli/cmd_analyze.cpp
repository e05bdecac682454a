// granwave analyze: the analysis of one run.h5 (DESIGN §1, §4) → analysis.h5, summary.json and
// report.md, each written under a temporary name and renamed when complete.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "analysis/analysis.h"
#include "analysis/report.h"
#include "analysis/analysis_file.h"
#include "cli/commands.h"
#include "cli/common.h"
#include "run/scene.h"
#include "io/granwave_file.h"
#include "core/errors.h"

namespace granwave::cli {

namespace {

struct AnalyzeOptions {
  std::string input;               // run.h5
  std::string out;                 // default: the run file's folder
  std::vector<std::string> sets;   // --set overrides of the run's stored scene
  int threads = 0;                 // --threads (0: the stored scene's, else all cores)
  bool quiet = false;
};

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

void run_analyze(const AnalyzeOptions& o) {
  check_set_sections(o.sets, {"analysis", "events", "threads"}, "analyze");
  std::string dir = o.out;
  if (dir.empty()) {
    dir = std::filesystem::path(o.input).parent_path().string();
    if (dir.empty()) dir = ".";
  }
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError("--out " + dir + ": cannot create the folder: " + ec.message());
  lock_folder_for_process(dir, "analyze");
  // Every dataset once, the ones the analysis does not use too: a damaged run is refused whole.
  const std::size_t verified = io::verify_checksums(o.input);
  const analysis::RunData run = analysis::read_run(o.input);
  // ν and the event rules come from the scene the run was made with (its root @scene), so the
  // offline events are judged by the rules the online detector used.
  const Scene scene = parse_scene(run.info.scene_text, o.input + " (scene attribute)", o.sets);
  CommonOptions threads;
  threads.threads = o.threads;
  apply_threads(threads, scene);
  const analysis::AnalysisOptions options = analysis::analysis_options(scene.events, run.info);
  const analysis::Analysis a = analysis::analyze_run(run, scene.analysis.elastic_nu, options);
  const auto paths = analysis::write_analysis(a, dir);
  if (o.quiet) return;
  const analysis::StaticAnalysis& s = a.statics;
  if (a.waves && !a.waves->probes.empty()) {
    const analysis::WaveAnalysis& w = *a.waves;
    std::printf("wave speed      %s +- %s m/s (envelope), %s +- %s m/s (cross-correlation), %s +- %s m/s (event front)\n",
                num(w.envelope.speed).c_str(), num(w.envelope.speed_error).c_str(), num(w.correlation.speed).c_str(),
                num(w.correlation.speed_error).c_str(), num(w.front.speed).c_str(), num(w.front.speed_error).c_str());
    std::printf("events          %s\n", !w.has_stored_events ? "the run stored none (offline only)"
                                        : w.events_match     ? "offline A, B, A', B' match the run's"
                                                             : "offline A, B, A', B' do NOT match the run's (see report.md)");
  }
  std::printf("checksums       all %zu datasets of %s read and verified\n", verified, o.input.c_str());
  if (a.dispersion) std::fputs(analysis::dispersion_lines(*a.dispersion).c_str(), stdout);
  if (!a.has_statics) {
    for (const auto& n : a.notes) std::printf("note            %s\n", n.c_str());
    std::printf("wrote           %s, %s, %s\n", paths[0].c_str(), paths[1].c_str(), paths[2].c_str());
    return;
  }
  std::fputs(analysis::width_estimate_lines(a.estimates).c_str(), stdout);
  std::fputs(analysis::reference_lines(s, a.estimates).c_str(), stdout);
  std::printf("follows         the %s (%s walls); single peak at every depth: %s\n", s.follows.c_str(),
              a.geometry.rough ? "rough" : "smooth", s.single_peak ? "yes" : "no");
  if (s.has_fits_below)
    std::printf("best fit        %s below the force%s%s\n", analysis::to_string(s.fits_below.best),
                s.has_fits_above ? ", " : "", s.has_fits_above ? (std::string(analysis::to_string(s.fits_above.best)) + " above").c_str() : "");
  for (const auto& n : a.notes) std::printf("note            %s\n", n.c_str());
  std::printf("wrote           %s, %s, %s\n", paths[0].c_str(), paths[1].c_str(), paths[2].c_str());
}

}  // namespace

void register_analyze(CLI::App& app) {
  auto o = std::make_shared<AnalyzeOptions>();
  auto* cmd = app.add_subcommand(
      "analyze",
      "Analyse a run.h5: per-probe spectra [Hz], arrival times [s] (envelope, cross-correlation, event front) and "
      "the wave speed [m/s] with its error; A/B/A'/B' re-derived offline and checked against the run's events; "
      "the static sigma_xx, sigma_yy, sigma_xy profiles above and below the force, FWHM W(y) and the slope W/|y|, "
      "peaks, up-down symmetry; the elastic layer and strip references (rough and smooth walls) with the run's "
      "geometry and which one the run follows; elastic, parabolic and hyperbolic fits; with a wave field "
      "(probes.wave_every) the dispersion omega(k) [rad/s] of both branches along x, line widths, Q [1], "
      "attenuation lengths [m], the long-wavelength speeds [m/s] against the packing's moduli, the Ioffe-Regel "
      "frequency, the coherent fraction [1] and the depth decay (a row-source or pulsed run: these only). Writes "
      "analysis.h5, summary.json and report.md.");
  cmd->add_option("run", o->input, "run file (run.h5)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", o->out, "output folder (default: the run file's folder)");
  cmd->add_option("--set", o->sets,
                  "override a key of the run's stored scene, e.g. --set analysis.elastic_nu=0.3 (repeatable)");
  cmd->add_option("--threads", o->threads, "OpenMP threads (default: the run's scene 'threads', else all cores)")
      ->check(thread_count());
  cmd->add_flag("--quiet", o->quiet, "print nothing");
  cmd->footer(
      "Scene keys read (from the run file's 'scene' attribute): analysis.elastic_nu, events.*.\n"
      "report.md ends with the documentation of summary.json's keys and units.");
  cmd->callback([o] { run_analyze(*o); });
}

}  // namespace granwave::cli
