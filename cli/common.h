#pragma once
/// Options shared by the subcommands: scene, --set, --out, --threads.
#include <CLI/CLI.hpp>
#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "core/command_line.h"
#include "run/scene.h"

namespace granwave::cli {

struct CommonOptions {
  std::string input;                 ///< scene.toml or a file of an earlier stage
  std::vector<std::string> sets;     ///< --set key=value
  std::string out;                   ///< --out DIR (default outputs/<scene name>)
  int threads = 0;                   ///< --threads N (0 = scene or all cores)
  bool quiet = false;                ///< no progress bar
};

/// CLI check of a thread count: 0 (all cores) or 1 .. 4 x the cores, with the reason otherwise.
CLI::Validator thread_count();
/// Adds --set, --out, --threads, --quiet to a subcommand.
void add_common_options(CLI::App* cmd, CommonOptions& o);
/// Output folder: --out or outputs/<scene name>, checked (check_out_folder) and created if missing,
/// then locked for the rest of the process (io::FolderLock, named for `command`; none if empty)
/// before any file in it is touched.
std::string output_dir(const CommonOptions& o, const Scene& s, const std::string& command);
/// Locks `dir` (io::FolderLock) until the process ends; for folders a command writes besides its --out.
void lock_folder_for_process(const std::string& dir, const std::string& command);
/// Creates output folder `dir` (named `flag` in messages: "--out DIR") unless `create` is false,
/// after checking it can be one: a dangling symbolic link, a loop of them or a file is bad input
/// (2); a folder that cannot be made or written (read-only file system, permissions) an I/O
/// error (4), both before any work.
void check_out_folder(const std::string& dir, const std::string& flag, bool create = true);
/// Applies the thread count (option, else scene, else all cores).
void apply_threads(const CommonOptions& o, const Scene& s);
/// Runs a program with arguments (no shell) and extra environment variables; returns its exit
/// status, 127 if it could not start, 128 + signal if it was killed, −1 if fork failed.
int run_program(const std::vector<std::string>& argv,
                const std::vector<std::pair<std::string, std::string>>& env = {});
/// run_program in two halves, for programs that run side by side (`green --jobs`). Starts it and
/// returns its pid (−1 if fork failed); with `output` its stdout and stderr go to that file
/// (truncated); `program` is the file run (default argv[0]). It gets SIGTERM if this process
/// dies, so no orphan goes on writing.
int start_program(const std::vector<std::string>& argv,
                  const std::vector<std::pair<std::string, std::string>>& env = {}, const std::string& output = "",
                  const std::string& program = "");
/// Its status as run_program's once it ended; −2 while it runs and `block` is false.
int wait_program(int pid, bool block = true);
/// This program's path (read from /proc/self/exe; "granwave" if it cannot be read), for the
/// command lines of the processes it starts.
std::string self_path();

/// One process of run_processes: this binary (/proc/self/exe, even if a rebuild has replaced the
/// file) with `argv` (argv[0] included), its stdout and stderr into `log`.
struct ProcessTask {
  std::vector<std::string> argv;
  std::string log;
  std::string label;  ///< names it in an error
};
/// What run_processes tells its caller, each from the calling thread; any may be empty.
struct ProcessEvents {
  std::function<void(std::size_t task)> starting;  ///< just before task starts (may throw: nothing more starts)
  /// Task ended with run_program's status; `stopping`: after an interrupt, when the pool had
  /// sent SIGTERM to what ran.
  std::function<void(std::size_t task, int code, double seconds, bool stopping)> ended;
  std::function<void(const std::vector<std::size_t>& running)> poll;  ///< every 100 ms while any runs
};
/// Runs the tasks in order, at most `jobs` at once, until all have ended; a failed one does not
/// stop the others (what to make of exit codes is the caller's, in `ended`). On SIGINT/SIGTERM
/// (core/interrupt.h) nothing more starts, the running ones get SIGTERM, and once they have all
/// ended it throws Interrupted. std::runtime_error if a process cannot be started.
void run_processes(const std::vector<ProcessTask>& tasks, int jobs, const ProcessEvents& on = {});

}  // namespace granwave::cli
