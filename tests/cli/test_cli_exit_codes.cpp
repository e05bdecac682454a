// The real executable on bad and good inputs (DESIGN §6 exit codes: 0 ok, 2 bad input):
// messages name what is wrong, and a failed command writes no output file.
#include <gtest/gtest.h>

#include "../scratch_dir.h"
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {

/// A fresh temporary folder for one test, removed afterwards.
struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& name) {
    path = fs::temp_directory_path() / ("granwave_cli_test_" + std::to_string(::getpid()) + "_" + name);
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

using granwave::test::slurp;

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

struct Result {
  int code = -1;
  std::string out, err;
};

/// Runs `granwave <args>` with stdout and stderr captured in files of `dir`.
Result run(const TempDir& dir, const std::string& args) {
  const fs::path out = dir.path / "stdout.txt", err = dir.path / "stderr.txt";
  const std::string cmd = "\"" GRANWAVE_BINARY "\" " + args + " > \"" + out.string() + "\" 2> \"" + err.string() + "\"";
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

std::string q(const fs::path& p) { return "\"" + p.string() + "\""; }

/// A tiny scene: 200 grains, prepared in well under a second.
const char* kTinyScene =
    "name = \"tiny\"\nseed = 1\n[packing]\nn_grains = 200\npressure = 2e3\n";

}  // namespace

TEST(CliExitCodes, UnknownKeyExits2AndNamesTheKey) {
  TempDir d("unknown_key");
  write(d.path / "scene.toml", "name = \"bad\"\n[packing]\nn_grains = 200\nbogus_key = 1\n");
  const Result r = run(d, "prepare " + q(d.path / "scene.toml") + " --out " + q(d.path / "out") + " --quiet --threads 1");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("packing.bogus_key"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(":4"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d.path / "out" / "packing.h5"));
}

TEST(CliExitCodes, MissingSceneFileExits2) {
  TempDir d("missing");
  const fs::path missing = d.path / "no_such_scene.toml";
  const Result r = run(d, "prepare " + q(missing) + " --out " + q(d.path / "out") + " --quiet");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("no_such_scene.toml"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d.path / "out" / "packing.h5"));
}

TEST(CliExitCodes, NegativePressureOverrideExits2AndWritesNothing) {
  TempDir d("negative");
  write(d.path / "scene.toml", kTinyScene);
  const fs::path out = d.path / "out";
  const Result r = run(d, "prepare " + q(d.path / "scene.toml") + " --set packing.pressure=-5 --out " + q(out) +
                              " --quiet --threads 1");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("packing.pressure"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "packing.h5"));
}

TEST(CliExitCodes, UnknownSetKeyExits2) {
  TempDir d("unknown_set");
  write(d.path / "scene.toml", kTinyScene);
  const Result r = run(d, "prepare " + q(d.path / "scene.toml") + " --set packing.presure=5 --out " +
                              q(d.path / "out") + " --quiet --threads 1");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("packing.presure"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d.path / "out" / "packing.h5"));
}

TEST(CliExitCodes, UnknownSubcommandOrFlagExits2) {
  TempDir d("flags");
  EXPECT_EQ(run(d, "no-such-command").code, 2);
  write(d.path / "scene.toml", kTinyScene);
  EXPECT_EQ(run(d, "prepare " + q(d.path / "scene.toml") + " --no-such-flag").code, 2);
}

TEST(CliExitCodes, TinySceneExits0AndWritesPacking) {
  TempDir d("tiny");
  write(d.path / "scene.toml", kTinyScene);
  const fs::path out = d.path / "out";
  const Result r = run(d, "prepare " + q(d.path / "scene.toml") + " --out " + q(out) + " --quiet --threads 1");
  EXPECT_EQ(r.code, 0) << r.err << r.out;
  EXPECT_TRUE(fs::exists(out / "packing.h5"));
  EXPECT_GT(fs::file_size(out / "packing.h5"), 0u);
}
