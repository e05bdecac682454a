#include "io/folder_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <random>
#include <vector>

#include "io/result_set.h"
#include "core/errors.h"

namespace granwave::io {

namespace fs = std::filesystem;

struct FolderLock::Held {
  std::string key;
  int fd = -1;
  ~Held();
};

namespace {
std::mutex g_mutex;
// Never destroyed: a lock held until exit (cli's lock_folder_for_process) is released after
// every static object is gone, by the kernel.
std::map<std::string, std::weak_ptr<FolderLock::Held>>& held_locks() {
  static auto* m = new std::map<std::string, std::weak_ptr<FolderLock::Held>>;
  return *m;
}

/// One key per folder however it is spelled (relative, with "..", through a symlink).
std::string folder_key(const std::string& dir) {
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(fs::absolute(dir), ec);
  return ec ? fs::absolute(dir).lexically_normal().string() : p.string();
}

bool all_hex(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  return true;
}

bool all_digits(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (c < '0' || c > '9') return false;
  return true;
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

/// Removes the temporary and staged files of granwave's naming in `dir` (not its sub-folders:
/// those may be another writer's folder, with their own lock), naming each on stderr.
void remove_leftovers(const std::string& dir) {
  std::error_code ec;
  std::vector<fs::path> stale;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    std::error_code e2;
    if (!entry.is_regular_file(e2)) continue;
    if (is_temporary_name(entry.path().filename().string())) stale.push_back(entry.path());
  }
  for (const auto& p : stale) {
    std::fprintf(stderr, "granwave: note: removing %s, left by a granwave that did not finish (killed?)\n", p.c_str());
    fs::remove(p, ec);
  }
}
}  // namespace

FolderLock::Held::~Held() {
  if (fd >= 0) ::close(fd);  // releases the flock; the file stays (see the class comment)
}

bool is_temporary_name(const std::string& name) {
  // <name>.<pid>-<hex>.tmp (temporary_name) and .<name>.<pid>-<hex>.staged (ResultSet::stage)
  for (const char* tail : {".tmp", ".staged"}) {
    if (!ends_with(name, tail)) continue;
    const std::string stem = name.substr(0, name.size() - std::strlen(tail));
    const auto dot = stem.rfind('.');
    if (dot != std::string::npos) {
      const std::string tag = stem.substr(dot + 1);
      const auto dash = tag.find('-');
      if (dash != std::string::npos && all_digits(tag.substr(0, dash)) && all_hex(tag.substr(dash + 1))) return true;
    }
  }
  // The fixed names of earlier versions: <output>.tmp for the outputs granwave writes.
  if (!ends_with(name, ".tmp")) return false;
  const std::string stem = name.substr(0, name.size() - 4);
  for (const char* ext : {".h5", ".jsonl", ".json", ".md", ".xdmf", ".csv", ".png", ".txt", ".data", ".dump", ".in"})
    if (ends_with(stem, ext)) return true;
  return false;
}

std::string temporary_name(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  static const unsigned seed = std::random_device{}();
  std::mt19937 mix(seed ^ (counter.fetch_add(1) * 2654435761u) ^
                   static_cast<unsigned>(std::chrono::steady_clock::now().time_since_epoch().count()));
  char tag[40];
  std::snprintf(tag, sizeof tag, ".%ld-%08x.tmp", static_cast<long>(::getpid()), static_cast<unsigned>(mix()));
  return path + tag;
}

bool holds_folder_lock(const std::string& dir) {
  std::lock_guard<std::mutex> guard(g_mutex);
  const auto it = held_locks().find(folder_key(dir));
  return it != held_locks().end() && !it->second.expired();
}

FolderLock::FolderLock(const std::string& dir, const std::string& command) {
  const std::string key = folder_key(dir);
  {
    std::lock_guard<std::mutex> guard(g_mutex);
    auto& held = held_locks();
    if (const auto it = held.find(key); it != held.end()) held_ = it->second.lock();
    if (held_) return;  // this process holds it already
  }
  const std::string path = dir + "/" + lock_file_name;
  // O_CREAT without O_TRUNC: opening must never change a file another process has locked.
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw InputError(dir + ": cannot open the lock file " + path + ": " + std::strerror(errno));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int why = errno;
    char text[32] = {};
    const ssize_t n = ::pread(fd, text, sizeof text - 1, 0);
    ::close(fd);
    if (why != EWOULDBLOCK) throw InputError(dir + ": cannot lock " + path + ": " + std::strerror(why));
    const long pid = n > 0 ? std::strtol(text, nullptr, 10) : 0;
    const std::string who = pid > 0 ? "pid " + std::to_string(pid) : "pid not yet written";
    throw InputError(dir + ": another granwave (" + who + ") is writing to this folder (it holds " + path +
                     "); `granwave " + command + "` writes nothing here while it runs: wait for it to end, or stop it" +
                     (pid > 0 ? " (kill -INT " + std::to_string(pid) + ")" : "") +
                     " and rerun (a rerun goes on from what it made); or give another --out");
  }
  auto h = std::make_shared<Held>();
  h->key = key;
  h->fd = fd;
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size()))
    std::fprintf(stderr, "granwave: warning: cannot write the pid into %s: %s (the lock holds all the same)\n",
                 path.c_str(), std::strerror(errno));
  // Holding the lock, nobody else writes here: a commit journal is one cut short, and a
  // temporary or staged file is a killed writer's.
  complete_commit(dir);
  remove_leftovers(dir);
  std::lock_guard<std::mutex> guard(g_mutex);
  held_locks()[key] = h;
  held_ = std::move(h);
}

FolderLock::~FolderLock() {
  if (!held_) return;
  std::lock_guard<std::mutex> guard(g_mutex);
  if (held_.use_count() == 1) held_locks().erase(held_->key);
  held_.reset();
}

}  // namespace granwave::io
