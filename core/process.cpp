#include "core/process.h"

#include <fcntl.h>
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
#include <stdexcept>
#include <thread>

#include "core/errors.h"
#include "core/interrupt.h"

namespace granwave {

namespace {
std::string g_command;
}  // namespace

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

std::string command_line() { return g_command; }

void remember_command_line(int argc, char** argv) {
  g_command.clear();
  for (int i = 0; i < argc; ++i) {
    if (i) g_command += ' ';
    g_command += argv[i];
  }
}

}  // namespace granwave
