#pragma once
// Inputs shared by the test processes (prepared packings, runs, ensembles), made once per ctest
// run. ctest runs every test in its own process, so a `static` made inside the process is made
// again by every test that uses it.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "tests/scratch_dir.h"

namespace granwave::test {

/// The folder that `make(folder)` fills for `key` (the full spec of what it makes: scene text,
/// command, options), made by the first test process that asks and read by every later one.
/// Its root is GRANWAVE_TEST_SHARED_DIR, the build tree's folder that the fixture test
/// `shared_test_data` empties at the start of every ctest run (tests/CMakeLists.txt); the name
/// also holds the size and time of the granwave binary and of the test program, so a test run
/// by hand after a rebuild does not read what older binaries made. The making holds an exclusive
/// lock, so a test that asks meanwhile waits for it instead of making it again; a making that
/// failed a check is not marked complete and is made again by the next test. The folder is read
/// only: a test copies what it writes into its own scratch folder.
inline std::filesystem::path shared_folder(const std::string& name, const std::string& key,
                                           const std::function<void(const std::filesystem::path&)>& make) {
  namespace fs = std::filesystem;
  const fs::path root = GRANWAVE_TEST_SHARED_DIR;
  fs::create_directories(root);
  std::string stamped = key;
  std::error_code ec;
  for (const fs::path& program : {fs::path(GRANWAVE_BINARY), fs::read_symlink("/proc/self/exe", ec)}) {
    stamped += "\n" + program.string() + " " + std::to_string(fs::file_size(program, ec)) + " " +
               std::to_string(fs::last_write_time(program, ec).time_since_epoch().count());
  }
  std::uint64_t hash = 14695981039346656037ull;  // FNV-1a: the same name for the same key in every program
  for (const unsigned char c : stamped) hash = (hash ^ c) * 1099511628211ull;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
  const fs::path dir = root / (name + "_" + hex), complete = dir / ".complete";
  const int lock = ::open((dir.string() + ".lock").c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
  if (lock < 0 || ::flock(lock, LOCK_EX) != 0) ADD_FAILURE() << "cannot lock " << dir << ".lock";
  if (!fs::exists(complete)) {
    fs::remove_all(dir);
    fs::create_directories(dir);
    make(dir);
    if (!::testing::Test::HasFailure()) std::ofstream(complete) << stamped;
  }
  if (lock >= 0) ::close(lock);  // releases the lock
  return dir;
}

/// The shared folder of `scene` (TOML text): scene.toml and the packing.h5 `granwave prepare`
/// makes of it.
inline std::filesystem::path shared_packing(const std::string& scene) {
  return shared_folder("packing", scene, [&](const std::filesystem::path& d) {
    std::ofstream(d / "scene.toml") << scene;
    const RunResult r = run_granwave(d, "prepare \"" + (d / "scene.toml").string() + "\" --quiet --out \"" + d.string() + "\"");
    EXPECT_EQ(r.code, 0) << r.err;
  });
}

}  // namespace granwave::test
