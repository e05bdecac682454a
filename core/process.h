#pragma once
/// Processes this program starts (a program run to its end, side-by-side runs of this binary) and
/// the command line it was started with, for provenance.
#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace granwave {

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

/// The command line, for provenance.
std::string command_line();
void remember_command_line(int argc, char** argv);

}  // namespace granwave
