#pragma once
/// Options shared by the subcommands: scene, --set, --out, --threads.
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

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
}  // namespace granwave::cli
