#include "cli/common.h"

#include <fcntl.h>
#include <omp.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <thread>

#include "io/folder_lock.h"
#include "core/errors.h"
#include "core/interrupt.h"

namespace granwave::cli {

namespace {

/// Why n is not a thread count, or "" if it is one: more threads than 4 x the cores only wait on
/// each other (spinning OpenMP barriers then take seconds each, which looks like a hang).
std::string threads_problem(long n) {
  const int cores = omp_get_num_procs();
  const long cap = 4L * cores;
  if (n >= 0 && n <= cap) return "";
  return std::to_string(n) + " is not a thread count: use 1 to " + std::to_string(cap) + " (4 x the " +
         std::to_string(cores) + " cores of this machine), or 0 for all cores";
}
}  // namespace

CLI::Validator thread_count() {
  return CLI::Validator(
      [](std::string& text) {
        long n = 0;
        return CLI::detail::lexical_cast(text, n) ? threads_problem(n) : "'" + text + "' is not an integer";
      },
      "INT in 0..4 x cores");
}

void add_common_options(CLI::App* cmd, CommonOptions& o) {
  cmd->add_option("--set", o.sets, "override a scene key, e.g. --set packing.pressure=2e2 (repeatable)");
  cmd->add_option("--out", o.out, "output folder (default outputs/<scene name>)");
  cmd->add_option("--threads", o.threads, "OpenMP threads (default: scene 'threads', else all cores)")
      ->check(thread_count());
  cmd->add_flag("--quiet", o.quiet, "no progress bar");
}

void lock_folder_for_process(const std::string& dir, const std::string& command) {
  // Held until exit: the command writes the folder to its end; the kernel releases it then.
  static auto* held = new std::vector<std::unique_ptr<io::FolderLock>>;
  held->push_back(std::make_unique<io::FolderLock>(dir, command));
}

void check_out_folder(const std::string& dir, const std::string& flag, bool create) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status link = fs::symlink_status(dir, ec);
  const fs::file_status target = fs::status(dir, ec);
  if (ec == std::errc::too_many_symbolic_link_levels)
    throw InputError(flag + ": a loop of symbolic links (" + ec.message() + ")");
  if (ec && ec != std::errc::no_such_file_or_directory)  // ENOTDIR, EACCES, ...
    throw InputError(flag + ": " + ec.message());
  if (fs::is_symlink(link) && !fs::exists(target))
    throw InputError(flag + ": a symbolic link to " + fs::read_symlink(dir, ec).string() + ", which does not exist");
  if (fs::exists(target) && !fs::is_directory(target)) throw InputError(flag + ": exists and is not a folder");
  if (!create) return;
  fs::create_directories(dir, ec);
  // Made or not writable for want of rights or a writable file system: the I/O error (4) the
  // first write would give, before any work; any other reason is in the path given (2).
  const bool io = ec == std::errc::read_only_file_system || ec == std::errc::permission_denied ||
                  ec == std::errc::operation_not_permitted || ec == std::errc::no_space_on_device;
  if (ec && io) throw IoError(flag + ": cannot create the folder: " + ec.message());
  if (ec) throw InputError(flag + ": cannot create the folder: " + ec.message());
  if (::access(dir.c_str(), W_OK) != 0)
    throw IoError(flag + ": cannot write in the folder: " + std::string(std::strerror(errno)));
}

std::string output_dir(const CommonOptions& o, const Scene& s, const std::string& command) {
  const std::string dir = o.out.empty() ? "outputs/" + s.name : o.out;
  check_out_folder(dir, o.out.empty() ? "key 'name': outputs/" + s.name : "--out " + dir);
  if (!command.empty()) lock_folder_for_process(dir, command);
  return dir;
}

void apply_threads(const CommonOptions& o, const Scene& s) {
  if (o.threads == 0 && !threads_problem(s.threads).empty())
    throw InputError("key 'threads': " + threads_problem(s.threads));
  const int n = o.threads > 0 ? o.threads : s.threads;
  if (n > 0) omp_set_num_threads(n);
}

int start_program(const std::vector<std::string>& argv, const std::vector<std::pair<std::string, std::string>>& env,
                  const std::string& output, const std::string& program) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  ::prctl(PR_SET_PDEATHSIG, SIGTERM);
  for (const auto& [k, v] : env) ::setenv(k.c_str(), v.c_str(), 1);
  if (!output.empty()) {
    const int fd = ::open(output.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) {
      std::fprintf(stderr, "granwave: error: cannot write %s: %s\n", output.c_str(), std::strerror(errno));
      std::_Exit(127);
    }
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
  }
  const char* file = program.empty() ? args[0] : program.c_str();
  ::execv(file, args.data());
  std::fprintf(stderr, "granwave: error: cannot start %s: %s\n", file, std::strerror(errno));
  std::_Exit(127);
}

int wait_program(int pid, bool block) {
  if (pid < 0) return -1;
  int status = 0;
  for (;;) {
    const pid_t r = ::waitpid(pid, &status, block ? 0 : WNOHANG);
    if (r == 0) return -2;
    if (r > 0) break;
    if (errno != EINTR) return -1;
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

int run_program(const std::vector<std::string>& argv, const std::vector<std::pair<std::string, std::string>>& env) {
  return wait_program(start_program(argv, env));
}

std::string self_path() {
  std::error_code ec;
  const std::filesystem::path p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? "granwave" : p.string();
}

void run_processes(const std::vector<ProcessTask>& tasks, int jobs, const ProcessEvents& on) {
  using clock = std::chrono::steady_clock;
  struct Running {
    std::size_t task;
    int pid;
    clock::time_point start;
  };
  std::vector<Running> running;
  std::vector<std::size_t> ids;
  std::size_t next = 0;
  bool stopping = false;
  while (true) {
    if (interrupt_requested() && !stopping) {
      stopping = true;
      for (const Running& r : running) ::kill(r.pid, SIGTERM);
    }
    while (!stopping && next < tasks.size() && static_cast<int>(running.size()) < jobs) {
      const std::size_t t = next++;
      if (on.starting) on.starting(t);
      const int pid = start_program(tasks[t].argv, {}, tasks[t].log, "/proc/self/exe");
      if (pid < 0) throw std::runtime_error("cannot start a process for " + tasks[t].label + ": " + std::strerror(errno));
      running.push_back({t, pid, clock::now()});
    }
    if (running.empty()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    for (std::size_t i = 0; i < running.size();) {
      const int code = wait_program(running[i].pid, false);
      if (code == -2) {
        ++i;
        continue;
      }
      const Running r = running[i];
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
      if (on.ended) on.ended(r.task, code, std::chrono::duration<double>(clock::now() - r.start).count(), stopping);
    }
    if (on.poll) {
      ids.clear();
      for (const Running& r : running) ids.push_back(r.task);
      on.poll(ids);
    }
  }
  if (stopping) throw Interrupted();
}

}  // namespace granwave::cli
