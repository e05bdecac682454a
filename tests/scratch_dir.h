#pragma once
// Scratch folders for tests: one root per test process, removed when the tests end.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace granwave::test {

/// The process's scratch root for `suite` (e.g. "analysis"), under the system temp folder.
inline std::filesystem::path scratch_root(const std::string& suite) {
  return std::filesystem::temp_directory_path() / ("granwave_test_" + suite + "_" + std::to_string(getpid()));
}

/// Registers removal of the root at the end of the test program; call once per suite.
inline ::testing::Environment* remove_scratch_at_exit(const std::string& suite) {
  struct Remove : ::testing::Environment {
    explicit Remove(std::string s) : suite(std::move(s)) {}
    void TearDown() override {
      std::error_code ec;
      std::filesystem::remove_all(scratch_root(suite), ec);
    }
    std::string suite;
  };
  return ::testing::AddGlobalTestEnvironment(new Remove(suite));
}

/// Whether a temporary file of `path` is left beside it: `<path>.<pid>-<hex>.tmp`
/// (io::temporary_name) or the fixed `<path>.tmp` of earlier versions.
inline bool has_temporary_of(const std::string& path) {
  const std::filesystem::path p(path);
  const std::filesystem::path dir = p.parent_path().empty() ? std::filesystem::path(".") : p.parent_path();
  const std::string name = p.filename().string();
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string f = e.path().filename().string();
    if (f.rfind(name + ".", 0) == 0 && f.size() > 4 && f.compare(f.size() - 4, 4, ".tmp") == 0) return true;
  }
  return false;
}

/// A fresh, empty folder `name` under the suite's root.
inline std::filesystem::path fresh_dir(const std::string& suite, const std::string& name) {
  const auto d = scratch_root(suite) / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

/// The whole content of a file, byte for byte ("" if it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

#ifdef GRANWAVE_BINARY
/// What a granwave process returned: its exit code (1000 + the signal if one killed it) and its
/// standard error.
struct RunResult {
  int code = -1;
  std::string err;
};

/// `env granwave <args>` through the shell, stdout dropped, stderr captured in dir/stderr.txt.
inline RunResult run_granwave(const std::filesystem::path& dir, const std::string& args, const std::string& env = "") {
  const std::filesystem::path err = dir / "stderr.txt";
  const std::string cmd = env + " \"" GRANWAVE_BINARY "\" " + args + " > /dev/null 2> \"" + err.string() + "\"";
  const int st = std::system(cmd.c_str());
  RunResult r;
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : 1000 + WTERMSIG(st);
  r.err = slurp(err);
  return r;
}
#endif

}  // namespace granwave::test
