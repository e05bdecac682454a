#include "cli/common.h"

#include <omp.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <memory>

#include "core/errors.h"
#include "io/folder_lock.h"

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

}  // namespace granwave::cli
