#pragma once
/// One writer per output folder. Every command that writes a folder (prepare, run, analyze,
/// render, figures, export, green, paper, trade, elastic) holds its FolderLock for the whole
/// command, taken before it opens any file there; temporary files have names unique to their
/// process, and only a holder of the lock cleans up the ones left by killed processes.
#include <memory>
#include <string>

namespace granwave::io {

/// The lock file of every output folder.
inline const char* const lock_file_name = ".granwave.lock";

/// An exclusive flock(2) on `<dir>/.granwave.lock`, held while the object (or another one on the
/// same folder in this process) lives.
///
/// Why this scheme: flock is released by the kernel when the process ends however it ends
/// (SIGKILL, a crash), so a dead holder never blocks anyone; the file is created with O_CREAT
/// and never truncated on open nor unlinked, so every process locks the same inode (a lock file
/// removed on release lets a process that opened the old inode and one that creates a new file
/// both "hold" the lock). The file is opened close-on-exec: a program this process starts (the
/// `green --jobs` sub-processes) does not inherit it. Within one process the lock is re-entrant:
/// a stage that locks its folder (stage_run inside `green`) shares the command's lock.
///
/// On taking it (first in this process) it completes a result set whose commit was cut short
/// (ResultSet's journal) and removes temporary and staged files of granwave's naming left by
/// killed writers, naming each on stderr.
///
/// Refused (InputError, exit 2) when another process holds it: the message names the folder, the
/// holder's pid and command (written into the file after locking).
class FolderLock {
 public:
  FolderLock(const std::string& dir, const std::string& command);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  FolderLock(FolderLock&&) noexcept = default;

  struct Held;

 private:
  std::shared_ptr<Held> held_;
};

/// Whether this process holds the lock of `dir`.
bool holds_folder_lock(const std::string& dir);

/// A temporary name for writing `path`, unique to this process and call:
/// `<path>.<pid>-<8 hex>.tmp`, in the same folder (so a rename commits it).
std::string temporary_name(const std::string& path);

/// Whether `name` (a file name, no folder) is one of granwave's temporary or staged names.
bool is_temporary_name(const std::string& name);

}  // namespace granwave::io
