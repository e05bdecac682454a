// granwave green: the Green function averaged over realisations (DESIGN §1; paper: "we average the
// stress response functions over many configurations of particles (about 20)"). For seeds seed,
// seed + 1, … it runs prepare + run + analyze into DIR/realization_<k>/, skipping the stages whose
// output exists (resume), then averages the /static fields per unit force cell by cell with
// standard errors and writes DIR/analysis.h5, summary.json and report.md for the mean field.
//
// The realisations are independent, so they are made side by side: --jobs J processes at once on
// one machine (this program again with --only k: HDF5 is not thread-safe), or the ranks of
// mpirun. Either way each realisation is the same computation as in turn, and the average is
// gathered in the order k = 0, 1, … by one process, so the results are the serial run's bits.
#include <omp.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#ifdef GRANWAVE_MPI
#define OMPI_SKIP_MPICXX 1  // the C API only: the deprecated C++ bindings are a library we do not link
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

#include "analysis/analysis.h"
#include "analysis/analysis_file.h"
#include "analysis/ensemble.h"
#include "analysis/report.h"
#include "cli/commands.h"
#include "cli/common.h"
#include "core/process.h"
#include "core/progress.h"
#include "run/scene.h"
#include "cli/job_split.h"
#include "cli/stage_output.h"
#include "run/stages.h"
#include "cli/target_error.h"
#include "io/folder_lock.h"
#include "io/granwave_file.h"
#include "probes/recorder.h"
#include "core/errors.h"
#include "core/interrupt.h"

namespace granwave::cli {

namespace {

namespace fs = std::filesystem;

struct GreenOptions {
  CommonOptions common;
  int realizations = 0;  // 0: the scene's analysis.realizations
  int jobs = 0;          // 0: split_cores chooses
  int only = -1;         // >= 0: make this realisation only (a process started by --jobs)
  TargetOptions target;  // --target-error
  TestInterrupt test_interrupt;  // tests only: --test-interrupt-at-step, in each realisation's run
  std::vector<std::pair<std::string, std::string>> attributes;  // recorded in analysis.h5 (the choice)
};

/// The relative standard error of the ensemble in `quantity` (NaN where the ensemble does not
/// measure it: the A and B times are per realisation only).
double ensemble_error(const analysis::Analysis& e, const std::string& quantity) {
  const analysis::EnsembleInfo& ens = *e.ensemble;
  auto rel = [](const analysis::ScalarStats& s) { return s.mean != 0.0 ? s.std_error / std::abs(s.mean) : NAN; };
  if (quantity == "W") {
    const analysis::Estimate& w = e.estimates.width_slope_below;
    return w.value != 0.0 ? w.error / std::abs(w.value) : NAN;
  }
  if (quantity == "speed") return rel(ens.speed_front);
  if (quantity == "profile") {
    double se2 = 0.0, m2 = 0.0;
    for (const auto& r : e.statics.rows) {
      if (r.y >= 0.0) continue;
      for (std::size_t k = 0; k < r.yy.size() && k < r.yy_error.size(); ++k) se2 += r.yy_error[k] * r.yy_error[k], m2 += r.yy[k] * r.yy[k];
    }
    return m2 > 0.0 ? std::sqrt(se2 / m2) : NAN;
  }
  return NAN;
}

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

/// Realisation k of the ensemble: its scene (seed + k), folder and name in messages.
struct Realisation {
  Scene scene;
  std::string dir, label;
};

Realisation realisation(const Scene& base, const std::string& dir, int k, int n) {
  Realisation r;
  r.scene = base;
  r.scene.seed = base.seed + static_cast<std::uint64_t>(k);
  r.dir = dir + "/realization_" + std::to_string(k);
  r.label = "realisation " + std::to_string(k + 1) + "/" + std::to_string(n) + " (seed " +
            std::to_string(r.scene.seed) + ")";
  return r;
}

bool realisation_complete(const Realisation& r) { return fs::exists(r.dir + "/run.h5") && analysis_complete(r.dir); }

/// What one realisation contributes to the ensemble.
struct Outcome {
  analysis::Analysis analysis;
  analysis::ResponseField field;
  std::string run_path;
  std::optional<analysis::WaveField> wavefield;  // with probes.wave_every
  analysis::WaveModuli moduli;
};

/// Prepares and runs realisation k where its outputs are missing, analyses it and writes the
/// analysis if missing. `at` and `share` place it on the bar.
Outcome process(const Realisation& r, bool quiet, Progress& bar, double at, double share, const TestInterrupt& test) {
  std::error_code ec;
  fs::create_directories(r.dir, ec);
  if (ec) throw InputError(r.dir + ": cannot create the folder: " + ec.message());
  // Its own folder's lock (a `green --jobs` process takes it; the parent holds only <out>'s).
  const io::FolderLock lock(r.dir, "green");
  const std::string run_path = r.dir + "/run.h5", packing_path = r.dir + "/packing.h5";
  std::string done;
  if (!fs::exists(run_path)) {
    if (fs::exists(packing_path)) {
      check_same_scene(packing_path, io::read_provenance(packing_path).scene_text.value_or(""), r.scene);
      done += "packing resumed";
    } else {
      bar.update(at, r.label + ": prepare");
      stage_prepare(r.scene, r.dir, quiet, {}, stage_output("prepare", !quiet));
      done += "prepared";
    }
    bar.update(at + 0.2 * share, r.label + ": run");  // a run usually takes a few times its preparation
    RunFlags flags;  // an interrupted run goes on from its resume file (the bits of an uninterrupted one)
    flags.test_interrupt = test;
    try {
      const bool resumable = r.scene.run.method != RunMethod::static_solve && r.scene.run.method != RunMethod::linear;
      flags.resume = resumable && !RunRecorder::resume_source(r.dir).empty();
    } catch (const InputError&) {  // none, or unreadable: the run starts afresh and replaces it
    }
    stage_run(r.scene, packing_path, r.dir, quiet, flags, stage_output("run", !quiet));
    done += flags.resume ? ", run resumed from its interruption" : ", run";
  } else {
    done += "run resumed";
  }
  bar.update(at + 0.95 * share, r.label + ": analyze");
  const analysis::RunData run = analysis::read_run(run_path);
  check_same_scene(run_path, run.info.scene_text, r.scene);
  const analysis::AnalysisOptions options = analysis::analysis_options(r.scene.events, run.info);
  Outcome out{analysis::analyze_run(run, r.scene.analysis.elastic_nu, options), run.field, run_path, run.wavefield,
              run.moduli};
  if (!analysis_complete(r.dir)) {
    analysis::write_analysis(out.analysis, r.dir);
    done += ", analysed";
  } else {
    done += ", analysis resumed";
  }
  const analysis::Analysis& a = out.analysis;
  bar.note(r.label + ": " + done +
           (a.has_statics ? "; W/|y| = " + num(a.statics.slope_below.slope_origin) + ", c = " +
                                num(a.waves ? a.waves->envelope.speed : NAN) + " m/s"
                          : "; waves only (no Green function)"));
  bar.update(at + share, r.label + ": done");
  return out;
}

/// The error main turns into exit code `code`, with `message`.
[[noreturn]] void throw_for_exit_code(int code, const std::string& message) {
  switch (code) {
    case exit_code::bad_input: throw InputError(message);
    case exit_code::numerical_failure: throw NumericalError(message);
    case exit_code::io_error: throw IoError(message);
    case exit_code::interrupted: throw Interrupted();
    default: throw std::runtime_error(message);
  }
}

/// The exit code main gives an error, and its message.
int exit_code_of(const std::exception_ptr& e, std::string& message) {
  try {
    std::rethrow_exception(e);
  } catch (const std::exception& x) {
    message = x.what();
  } catch (...) {
    message = "unknown error";
  }
  try {
    std::rethrow_exception(e);
  } catch (const InputError&) {
    return exit_code::bad_input;
  } catch (const NumericalError&) {
    return exit_code::numerical_failure;
  } catch (const IoError&) {
    return exit_code::io_error;
  } catch (const fs::filesystem_error&) {
    return exit_code::io_error;
  } catch (const Interrupted&) {
    return exit_code::interrupted;
  } catch (...) {
    return 1;
  }
}

/// The failed realisations of a loop that goes on after a failure (they are independent, and a
/// rerun makes only what is missing): each is named with its folder as it fails, and the first
/// one's exit code is the command's.
struct Failures {
  int count = 0, code = 0;
  std::string first;
  void add(const std::string& why, int exit_code) {
    std::fprintf(stderr, "%sgranwave: %s\n", isatty(STDERR_FILENO) ? "\r\033[K" : "", why.c_str());
    if (count++ == 0) code = exit_code, first = why;
  }
  /// Failure of the whole: throws with the first exit code if any realisation failed.
  void throw_if_any(int of) const {
    if (count == 0) return;
    throw_for_exit_code(code, std::to_string(count) + " of " + std::to_string(of) +
                                  " realisations failed, the first: " + first +
                                  "; the others are kept and a rerun makes only what is missing");
  }
  /// Records the exception being handled, a failure of realisation r; an interruption goes up.
  void add_current(const Realisation& r) {
    std::string what;
    const int c = exit_code_of(std::current_exception(), what);
    if (c == exit_code::interrupted) throw;
    add(r.label + " in " + r.dir + " failed: " + what, c);
  }
};

/// The MPI world when granwave was built with MPI and started by mpirun (or another launcher);
/// otherwise one rank. MPI is initialised only then, so a plain `granwave green` (and each
/// process it starts) never needs an MPI runtime.
class World {
 public:
  World() {
    const bool launched = std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK");
#ifdef GRANWAVE_MPI
    if (!launched) return;
    MPI_Init(nullptr, nullptr);
    initialised_ = true;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    MPI_Comm node;
    MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
    MPI_Comm_size(node, &node_size_);
    MPI_Comm_free(&node);
#else
    const char* size = std::getenv("OMPI_COMM_WORLD_SIZE") ? std::getenv("OMPI_COMM_WORLD_SIZE") : std::getenv("PMI_SIZE");
    if (launched && size && std::atoi(size) > 1)
      throw InputError("started by mpirun with " + std::string(size) +
                       " ranks, but this granwave was built without MPI (every rank would make every "
                       "realisation): reconfigure with an MPI (Debian: libopenmpi-dev), or run without mpirun and "
                       "use --jobs");
#endif
  }
  ~World() {
#ifdef GRANWAVE_MPI
    if (initialised_) MPI_Finalize();
#endif
  }
  World(const World&) = delete;
  World& operator=(const World&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  int node_size() const { return node_size_; }  ///< ranks on this machine
  /// The largest `value` over the ranks. Waits by polling, not spinning: a rank that is done
  /// leaves its core to the ranks still computing.
  int max(int value) const {
#ifdef GRANWAVE_MPI
    if (!initialised_) return value;
    int out = value;
    MPI_Request request;
    MPI_Iallreduce(&value, &out, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD, &request);
    for (int done = 0;;) {
      MPI_Test(&request, &done, MPI_STATUS_IGNORE);
      if (done) return out;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
#else
    return value;
#endif
  }

 private:
  bool initialised_ = false;
  int rank_ = 0, size_ = 1, node_size_ = 1;
};

/// The last progress line a realisation's process wrote to its log ("run [###...] 40.0% ..."), as
/// "run 40%"; "" if none yet.
std::string log_status(const std::string& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (line.find("% elapsed") != std::string::npos) last = line;
  const std::size_t bracket = last.find(" ["), pct = last.find("% elapsed");
  if (bracket == std::string::npos || pct == std::string::npos || pct < bracket) return "";
  const std::size_t num_start = last.find_last_of(' ', pct);
  return last.substr(0, bracket) + " " + last.substr(num_start + 1, pct - num_start - 1) + "%";
}

/// The lines a failed realisation's process wrote about its failure ("granwave: ..."), else its
/// last line.
std::string log_errors(const std::string& log) {
  std::ifstream in(log);
  std::string line, last, errors;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
    if (line.rfind("granwave: ", 0) == 0 && line.find("warning") == std::string::npos)
      errors += (errors.empty() ? "" : " ") + line.substr(10);
  }
  return errors.empty() ? last : errors;
}

/// Makes the missing realisations `split.jobs` at a time, each in its own process (`green
/// --only k`, HDF5 is not thread-safe) with `split.threads` threads and its output in
/// realization_<k>/green.log. A failed realisation is named with its folder and the others go
/// on (they are independent; a rerun makes only what is missing); the first failure's exit code
/// is the command's. SIGINT/SIGTERM stop them all (exit 130, resumable).
void make_concurrently(const GreenOptions& o, const Scene& base, const std::string& dir, int n, const JobSplit& split) {
  std::vector<int> todo;
  for (int k = 0; k < n; ++k)
    if (!realisation_complete(realisation(base, dir, k, n))) todo.push_back(k);
  if (todo.empty()) return;
  const std::string exe = self_path();
  Progress bar("green", !o.common.quiet);
  bar.note(std::to_string(todo.size()) + " realisations to make, " + std::to_string(split.jobs) +
           " at a time with " + std::to_string(split.threads) + " threads each (--jobs, --threads)");
  std::vector<ProcessTask> tasks;
  for (const int k : todo) {
    const Realisation r = realisation(base, dir, k, n);
    ProcessTask t{{exe, "green", o.common.input, "--out", dir, "--only", std::to_string(k), "--realizations",
                   std::to_string(n), "--threads", std::to_string(split.threads)},
                  r.dir + "/green.log", r.label};
    for (const auto& s : o.common.sets) t.argv.insert(t.argv.end(), {"--set", s});
    if (o.test_interrupt.step >= 0)
      t.argv.insert(t.argv.end(), {"--test-interrupt-at-step",
                                   std::to_string(o.test_interrupt.step) + (o.test_interrupt.kill ? ",kill" : "")});
    tasks.push_back(std::move(t));
  }
  std::size_t finished = 0;
  Failures failed;
  auto last_shown = std::chrono::steady_clock::now();
  ProcessEvents on;
  on.starting = [&](std::size_t i) {
    const Realisation r = realisation(base, dir, todo[i], n);
    std::error_code ec;
    fs::create_directories(r.dir, ec);
    if (ec) throw InputError(r.dir + ": cannot create the folder: " + ec.message());
    bar.note(r.label + ": started in " + r.dir);
  };
  on.ended = [&](std::size_t i, int code, double seconds, bool stopping) {
    const Realisation r = realisation(base, dir, todo[i], n);
    ++finished;
    if (code == 0) {
      bar.note(r.label + ": made in " + num(seconds) + " s");
    } else if (code == exit_code::interrupted || (stopping && code == 128 + SIGTERM)) {
      bar.note(r.label + ": stopped; it resumes from " + r.dir);
      if (!stopping) request_interrupt();  // a signal that reached a realisation first stops them all
    } else {
      failed.add(r.label + " in " + r.dir + " failed (exit " + std::to_string(code) + "): " +
                     log_errors(r.dir + "/green.log") + " (log: " + r.dir + "/green.log)",
                 code);
    }
  };
  on.poll = [&](const std::vector<std::size_t>& running) {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_shown <= std::chrono::seconds(1)) return;  // the logs are read once a second
    last_shown = now;
    std::string status = std::to_string(finished) + "/" + std::to_string(todo.size()) + " made";
    for (const std::size_t i : running) {
      const std::string s = log_status(realisation(base, dir, todo[i], n).dir + "/green.log");
      status += "; #" + std::to_string(todo[i]) + (s.empty() ? "" : " " + s);
    }
    bar.update(static_cast<double>(finished) / static_cast<double>(todo.size()), status);
  };
  run_processes(tasks, split.jobs, on);
  failed.throw_if_any(static_cast<int>(todo.size()));
  bar.finish(std::to_string(todo.size()) + " realisations made");
}

/// Under mpirun: this rank makes realisations k = rank, rank + size, ... in turn, going on after
/// a failed one as make_concurrently does; then all ranks agree on the worst exit code, so none
/// waits for one that failed.
void make_on_ranks(const World& world, const Scene& base, const std::string& dir, int n, bool quiet,
                   const TestInterrupt& test) {
  Progress bar("green rank " + std::to_string(world.rank()), !quiet);
  Failures failed;
  int mine = 0, code = 0;
  try {
    for (int k = world.rank(); k < n; k += world.size(), ++mine) {
      throw_if_interrupted();
      const Realisation r = realisation(base, dir, k, n);
      try {
        process(r, true, bar, static_cast<double>(k) / n, 1.0 / n, test);
      } catch (...) {
        failed.add_current(r);
      }
    }
    code = failed.code;
  } catch (const Interrupted&) {
    code = exit_code::interrupted;
  }
  const int worst = world.max(code);
  if (code == exit_code::interrupted) throw Interrupted();
  failed.throw_if_any(mine);
  if (worst != 0 && world.rank() == 0)
    throw_for_exit_code(worst, "a realisation on another rank failed (its message above); no average written");
}

/// Makes the ensemble; returns its relative standard error in --quantity when --target-error is
/// asked (ensemble_error), else NaN.
double run_green(const GreenOptions& o) {
  const Scene base = load_scene(o.common.input, o.common.sets);
  if (base.run.source != "point" || base.run.source_pulse != "step")
    throw InputError("key 'run.source' / 'run.source_pulse': green averages the Green function of a point force (a "
                     "step); this scene asks for run.source = \"" + base.run.source + "\", run.source_pulse = \"" +
                     base.run.source_pulse + "\"");
  apply_threads(o.common, base);
  const int n = o.realizations > 0 ? o.realizations : base.analysis.realizations;
  const std::string dir = output_dir(o.common, base, "");  // locked below where the average is written
  const bool quiet = o.common.quiet;
  if (o.only >= 0) {  // one realisation, in a process of `green --jobs`
    if (o.only >= n)
      throw InputError("--only " + std::to_string(o.only) + ": there are " + std::to_string(n) + " realisations");
    Progress bar("green", !quiet);
    process(realisation(base, dir, o.only, n), quiet, bar, 0.0, 1.0, o.test_interrupt);
    return NAN;
  }
  const int threads = o.common.threads > 0 ? o.common.threads : base.threads;
  World world;
  if (world.size() > 1) {
    if (o.jobs > 1) warn("--jobs " + std::to_string(o.jobs) + " is ignored under mpirun: each rank makes its "
                         "realisations in turn (use more ranks)");
    omp_set_num_threads(threads > 0 ? threads : std::max(1, omp_get_num_procs() / world.node_size()));
    if (world.rank() == 0) lock_folder_for_process(dir, "green");  // rank 0 writes the average
    make_on_ranks(world, base, dir, n, quiet, o.test_interrupt);
    if (world.rank() != 0) return NAN;
  } else {
    lock_folder_for_process(dir, "green");  // <out>: the average; each realisation's folder has its own
    const JobSplit split = split_cores(omp_get_num_procs(), n, o.jobs, threads);
    if (o.jobs > max_jobs(omp_get_num_procs()))
      warn("--jobs " + std::to_string(o.jobs) + " is capped at " + std::to_string(max_jobs(omp_get_num_procs())) +
           " processes (4 x the " + std::to_string(omp_get_num_procs()) + " cores): more would only share them, each "
           "with its own packing in memory");
    if (o.jobs > 0 && threads > 0 && o.jobs * threads > omp_get_num_procs())
      warn("--jobs " + std::to_string(o.jobs) + " x " + std::to_string(threads) + " threads is more than the " +
           std::to_string(omp_get_num_procs()) + " cores: the jobs share them");
    omp_set_num_threads(split.threads);
    if (split.jobs > 1) make_concurrently(o, base, dir, n, split);
  }

  // Every realisation is made (or, serially, is made here): gather them in order k = 0, 1, ...,
  // so the average is the same bits however they were made.
  Progress bar("green", !quiet);
  std::vector<analysis::ResponseField> fields;
  std::vector<double> c_env, c_cc, c_front, lx, h0, height;
  analysis::EnsembleInfo ens;
  std::optional<analysis::Analysis> first;
  // The wave fields, all in memory for the coherent fraction (samples × cells × 4 doubles each).
  std::vector<analysis::WaveField> wavefields;
  analysis::WaveModuli moduli;
  Failures failed;
  for (int k = 0; k < n; ++k) {
    throw_if_interrupted();
    const Realisation r = realisation(base, dir, k, n);
    std::optional<Outcome> made;
    try {
      made = process(r, quiet, bar, static_cast<double>(k) / n, 1.0 / n, o.test_interrupt);
    } catch (...) {
      failed.add_current(r);
      continue;
    }
    Outcome& out = *made;
    const analysis::Analysis& a = out.analysis;
    fields.push_back(std::move(out.field));
    if (out.wavefield) {
      if (wavefields.empty()) moduli = out.moduli;
      wavefields.push_back(std::move(*out.wavefield));
    }
    if (a.waves) {
      c_env.push_back(a.waves->envelope.speed);
      c_cc.push_back(a.waves->correlation.speed);
      c_front.push_back(a.waves->front.speed);
    }
    lx.push_back(a.geometry.lx);
    h0.push_back(a.geometry.force_height);
    height.push_back(a.geometry.strip_height);
    ens.seeds.push_back(static_cast<long>(r.scene.seed));
    ens.runs.push_back(out.run_path);
    if (!first) first = std::move(out.analysis);
  }
  failed.throw_if_any(n);

  // The ensemble: the mean field with its standard errors, analysed like one run on the mean
  // geometry, the errors weighting the fits.
  analysis::Analysis e;
  e.kind = "ensemble";
  e.info = first->info;
  e.options = first->options;
  ens.speed_envelope = analysis::scalar_stats(c_env);
  ens.speed_correlation = analysis::scalar_stats(c_cc);
  ens.speed_front = analysis::scalar_stats(c_front);
  ens.lx = analysis::scalar_stats(lx);
  ens.force_height = analysis::scalar_stats(h0);
  ens.strip_height = analysis::scalar_stats(height);
  e.geometry = first->geometry;
  e.geometry.lx = ens.lx.mean;
  e.geometry.force_height = ens.force_height.mean;
  e.geometry.strip_height = ens.strip_height.mean;
  e.has_statics = first->has_statics;  // a row source or a pulse: its waves only
  if (e.has_statics) {
    e.statics = analysis::analyze_static(analysis::average_fields(fields), e.geometry, e.options);
    e.estimates = analysis::static_estimates(fields, e.statics, e.geometry);
  }
  e.ensemble = ens;
  if (!wavefields.empty()) e.dispersion = analysis::analyze_dispersion(wavefields, moduli, e.info.source);
  e.attributes = o.attributes;
  const double achieved = o.target.error > 0.0 ? ensemble_error(e, o.target.quantity) : NAN;
  if (o.target.error > 0.0) {
    char b[160];
    std::snprintf(b, sizeof b, "%.3g in %s over %d realisations (target %.3g)", achieved, o.target.quantity.c_str(), n,
                  o.target.error);
    e.attributes.push_back({"target_achieved_standard_error", b});
  }
  const auto paths = analysis::write_analysis(e, dir);
  bar.finish(std::to_string(n) + " realisations");
  if (quiet) return achieved;
  const analysis::StaticAnalysis& s = e.statics;
  std::printf("realisations    %d (seeds %ld ... %ld) in %s/realization_*\n", n, ens.seeds.front(), ens.seeds.back(),
              dir.c_str());
  if (ens.speed_envelope.n > 0)
    std::printf("wave speed      %s +- %s m/s (envelope, mean +- standard error over realisations)\n",
                num(ens.speed_envelope.mean).c_str(), num(ens.speed_envelope.std_error).c_str());
  if (e.dispersion) std::fputs(analysis::dispersion_lines(*e.dispersion).c_str(), stdout);
  if (!e.has_statics) {
    std::printf("wrote           %s, %s, %s\n", paths[0].c_str(), paths[1].c_str(), paths[2].c_str());
    return achieved;
  }
  std::fputs(analysis::width_estimate_lines(e.estimates).c_str(), stdout);
  std::fputs(analysis::reference_lines(s, e.estimates).c_str(), stdout);
  std::printf("follows         the %s; single peak at every depth: %s; best fit below: %s\n", s.follows.c_str(),
              s.single_peak ? "yes" : "no", s.has_fits_below ? analysis::to_string(s.fits_below.best) : "n/a");
  std::printf("wrote           %s, %s, %s\n", paths[0].c_str(), paths[1].c_str(), paths[2].c_str());
  return achieved;
}

/// --target-error: the settings and the realisations the trade table predicts, then more
/// realisations (the finished ones are kept) until the ensemble's own standard error is below it.
void run_green_to_target(GreenOptions o) {
  if (o.target.error <= 0.0 || o.only >= 0) {
    run_green(o);
    return;
  }
  const analysis::TradeChoice c = choose_for_target(o.target, o.common.input, o.common.sets, true, o.common.quiet, o.attributes);
  o.common.sets.insert(o.common.sets.begin(), c.sets.begin(), c.sets.end());
  if (o.realizations > 0 && o.realizations != c.realizations && !o.common.quiet)
    std::printf("target error    --realizations %d replaced by the %d the target needs\n", o.realizations, c.realizations);
  o.realizations = c.realizations;
  for (;;) {
    const double achieved = run_green(o);
    if (!std::isfinite(achieved)) {
      if (!o.common.quiet)
        std::printf("target error    %s: the ensemble does not measure it itself; %d realisations by the trade's "
                    "prediction\n", o.target.quantity.c_str(), o.realizations);
      return;
    }
    if (achieved < o.target.error || o.realizations >= 100000) return;
    const int more = std::min(100000, static_cast<int>(std::ceil(o.realizations * std::pow(achieved / o.target.error, 2.0) * 1.1)) + 1);
    if (!o.common.quiet)
      std::printf("target error    standard error %.3g >= %.3g over %d realisations: going on to %d\n", achieved,
                  o.target.error, o.realizations, more);
    o.realizations = more;
  }
}

}  // namespace

int max_jobs(int cores) { return 4 * std::max(cores, 1); }

JobSplit split_cores(int cores, int realizations, int jobs, int threads) {
  cores = std::max(cores, 1);
  JobSplit s;
  s.jobs = jobs > 0 ? jobs : threads > 0 ? std::max(1, cores / threads) : cores;
  s.jobs = std::max(1, std::min({s.jobs, realizations, max_jobs(cores)}));
  s.threads = threads > 0 ? threads : std::max(1, cores / s.jobs);
  return s;
}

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
  cmd->add_option("--jobs", o->jobs,
                  "realisations made at once, each in its own process (default: the cores / --threads, or one per "
                  "core with one thread each; 1 = in turn in this process)")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--only", o->only, "make realisation K only, no average (what each --jobs process does)")
      ->check(CLI::NonNegativeNumber)
      ->group("");  // internal
  add_target_options(cmd, o->target);
  add_test_interrupt_option(cmd, o->test_interrupt);
  add_common_options(cmd, o->common);
  cmd->footer("Scene keys read: all (prepare, run), analysis.realizations, analysis.elastic_nu, events.*.\n"
              "Realisation k uses seed = seed + k and is the same bits however it is made (in turn, --jobs, "
              "mpirun) for the same --threads; here --threads defaults to the cores / --jobs. Under `mpirun -n K` (a build with MPI) rank r makes the "
              "realisations k = r, r + K, ... in turn and rank 0 writes the average; the folder must be shared.");
  cmd->callback([o] { run_green_to_target(*o); });
}

}  // namespace granwave::cli
