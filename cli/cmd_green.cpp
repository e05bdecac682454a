// granwave green: the Green function averaged over realisations (DESIGN §1; paper: "we average the
// stress response functions over many configurations of particles (about 20)"). For seeds seed,
// seed + 1, … it runs prepare + run + analyze into DIR/realization_<k>/, skipping the stages whose
// output exists (resume), then averages the /static fields per unit force cell by cell with
// standard errors and writes DIR/analysis.h5, summary.json and report.md for the mean field.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/analysis.h"
#include "analysis/analysis_file.h"
#include "cli/commands.h"
#include "cli/common.h"
#include "cli/progress.h"
#include "cli/scene.h"
#include "cli/stages.h"
#include "probes/ensemble.h"
#include "probes/h5.h"
#include "sim/errors.h"
#include "sim/interrupt.h"

namespace granwave::cli {

namespace {

namespace fs = std::filesystem;

struct GreenOptions {
  CommonOptions common;
  int realizations = 0;  // 0: the scene's analysis.realizations
};

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

/// The resolved scene without the `threads` key (which does not change results).
std::string comparable(const Scene& s) {
  std::istringstream in(resolved_scene_toml(s));
  std::string line, out;
  while (std::getline(in, line))
    if (line.rfind("threads", 0) != 0) out += line + "\n";
  return out;
}

/// Resuming must not mix realisations of another scene: the file's stored scene must be this one.
void check_same_scene(const std::string& path, const std::string& stored, const Scene& expected) {
  const Scene s = parse_scene(stored, path + " (scene attribute)");
  if (comparable(s) == comparable(expected)) return;
  std::istringstream a(comparable(s)), b(comparable(expected));
  std::string la, lb;
  while (std::getline(a, la) && std::getline(b, lb))
    if (la != lb) break;
  throw InputError(path + " was made with another scene (it has '" + la + "', this realisation needs '" + lb +
                   "'); remove " + fs::path(path).parent_path().string() + " or choose another --out");
}

bool analysis_complete(const std::string& dir) {
  return fs::exists(dir + "/analysis.h5") && fs::exists(dir + "/summary.json") && fs::exists(dir + "/report.md");
}

void run_green(const GreenOptions& o) {
  const Scene base = load_scene(o.common.input, o.common.sets);
  apply_threads(o.common, base);
  const int n = o.realizations > 0 ? o.realizations : base.analysis.realizations;
  const std::string dir = output_dir(o.common, base);
  const bool quiet = o.common.quiet;

  Progress bar("green", !quiet);
  std::vector<probes::ResponseField> fields;
  std::vector<double> c_env, c_cc, c_front, slopes, lx, h0, height;
  analysis::EnsembleInfo ens;
  std::optional<analysis::Analysis> first;
  for (int k = 0; k < n; ++k) {
    throw_if_interrupted();
    Scene sc = base;
    sc.seed = base.seed + static_cast<std::uint64_t>(k);
    const std::string rdir = dir + "/realization_" + std::to_string(k);
    std::error_code ec;
    fs::create_directories(rdir, ec);
    if (ec) throw InputError(rdir + ": cannot create the folder: " + ec.message());
    const std::string label = "realisation " + std::to_string(k + 1) + "/" + std::to_string(n) + " (seed " +
                              std::to_string(sc.seed) + ")";
    const std::string run_path = rdir + "/run.h5", packing_path = rdir + "/packing.h5";
    std::string done;
    if (!fs::exists(run_path)) {
      if (fs::exists(packing_path)) {
        const h5::File pk = h5::File::open(packing_path);
        check_same_scene(packing_path, pk.read_attr_string("/", "scene"), sc);
        done += "packing resumed";
      } else {
        bar.update((k + 0.0) / n, label + ": prepare");
        stage_prepare(sc, rdir, quiet);
        done += "prepared";
      }
      bar.update((k + 0.2) / n, label + ": run");  // a run usually takes a few times its preparation
      stage_run(sc, packing_path, rdir, quiet);
      done += ", run";
    } else {
      done += "run resumed";
    }
    bar.update((k + 0.95) / n, label + ": analyze");
    const analysis::RunData run = analysis::read_run(run_path);
    check_same_scene(run_path, run.info.scene_text, sc);
    const analysis::AnalysisOptions options = analysis::analysis_options(sc, run.info);
    analysis::Analysis a = analysis::analyze_run(run, sc.analysis.elastic_nu, options);
    if (!analysis_complete(rdir)) {
      analysis::write_analysis(a, rdir);
      done += ", analysed";
    } else {
      done += ", analysis resumed";
    }
    fields.push_back(run.field);
    if (a.waves) {
      c_env.push_back(a.waves->envelope.speed);
      c_cc.push_back(a.waves->correlation.speed);
      c_front.push_back(a.waves->front.speed);
    }
    slopes.push_back(a.statics.slope_below.slope_origin);
    lx.push_back(a.geometry.lx);
    h0.push_back(a.geometry.force_height);
    height.push_back(a.geometry.strip_height);
    ens.seeds.push_back(static_cast<long>(sc.seed));
    ens.runs.push_back(run_path);
    bar.note(label + ": " + done + "; W/|y| = " + num(a.statics.slope_below.slope_origin) + ", c = " +
             num(a.waves ? a.waves->envelope.speed : NAN) + " m/s");
    bar.update((k + 1.0) / n, label + ": done");
    if (!first) first = std::move(a);
  }

  // The ensemble: the mean field with its standard errors, analysed like one run on the mean
  // geometry, the errors weighting the fits.
  analysis::Analysis e;
  e.kind = "ensemble";
  e.info = first->info;
  e.options = first->options;
  ens.speed_envelope = probes::scalar_stats(c_env);
  ens.speed_correlation = probes::scalar_stats(c_cc);
  ens.speed_front = probes::scalar_stats(c_front);
  ens.width_slope_below = probes::scalar_stats(slopes);
  ens.lx = probes::scalar_stats(lx);
  ens.force_height = probes::scalar_stats(h0);
  ens.strip_height = probes::scalar_stats(height);
  e.geometry = first->geometry;
  e.geometry.lx = ens.lx.mean;
  e.geometry.force_height = ens.force_height.mean;
  e.geometry.strip_height = ens.strip_height.mean;
  e.statics = analysis::analyze_static(probes::average_fields(fields), e.geometry, e.options);
  e.ensemble = ens;
  const auto paths = analysis::write_analysis(e, dir);
  bar.finish(std::to_string(n) + " realisations");
  if (quiet) return;
  const analysis::StaticAnalysis& s = e.statics;
  std::printf("realisations    %d (seeds %ld ... %ld) in %s/realization_*\n", n, ens.seeds.front(), ens.seeds.back(),
              dir.c_str());
  std::printf("wave speed      %s +- %s m/s (envelope, mean +- standard error over realisations)\n",
              num(ens.speed_envelope.mean).c_str(), num(ens.speed_envelope.std_error).c_str());
  std::printf("width           W/|y| = %s +- %s below the force (mean field), realisations %s +- %s\n",
              num(s.slope_below.slope_origin).c_str(), num(s.slope_below.slope_origin_error).c_str(),
              num(ens.width_slope_below.mean).c_str(), num(ens.width_slope_below.std_error).c_str());
  for (const auto& r : s.references)
    std::printf("elastic %-12s W/|y| = %s, relative RMS of sigma_yy %s\n", r.name.c_str(),
                num(r.slope_below.slope_origin).c_str(), num(r.rms_yy).c_str());
  std::printf("follows         the %s; single peak at every depth: %s; best fit below: %s\n", s.follows.c_str(),
              s.single_peak ? "yes" : "no", s.has_fits_below ? analysis::to_string(s.fits_below.best) : "n/a");
  std::printf("wrote           %s, %s, %s\n", paths[0].c_str(), paths[1].c_str(), paths[2].c_str());
}

}  // namespace

void register_green(CLI::App& app) {
  auto o = std::make_shared<GreenOptions>();
  auto* cmd = app.add_subcommand(
      "green",
      "The Green function over realisations: for seeds seed, seed+1, ... run prepare + run + analyze into "
      "<out>/realization_<k>/ (stages whose output exists are skipped, so an interrupted green resumes), then "
      "average the static response per unit force cell by cell with standard errors and analyse the mean "
      "(widths, peaks, elastic references, weighted theory fits) into <out>/analysis.h5, summary.json, report.md.");
  cmd->add_option("scene", o->common.input, "scene file (TOML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--realizations", o->realizations, "number of realisations (default: scene analysis.realizations)")
      ->check(CLI::Range(1, 100000));  // as analysis.realizations
  add_common_options(cmd, o->common);
  cmd->footer("Scene keys read: all (prepare, run), analysis.realizations, analysis.elastic_nu, events.*.\n"
              "Realisation k uses seed = seed + k; without MPI the realisations run in turn.");
  cmd->callback([o] { run_green(*o); });
}

}  // namespace granwave::cli
