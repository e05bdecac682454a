// `granwave modes` end to end: modes.h5 against an independent dense eigensolver (scipy), bad
// input refused with nothing written, and the same bits on a second run.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "../scratch_dir.h"
#include "../shared_folder.h"
#include "io/modes_file.h"

namespace granwave {
namespace {

namespace fs = std::filesystem;
const auto* kScratch = test::remove_scratch_at_exit("modes_cli");

/// A 500-grain packing with walls, prepared once per ctest run, and its scene.
fs::path packing_dir() {
  static const fs::path d = test::shared_packing(
      "name = \"modes\"\nseed = 5\n[packing]\nn_grains = 500\n[run]\nfriction = 0.3\n");
  return d;
}

fs::path modes_of(const std::string& name, const std::string& args) {
  const fs::path d = test::fresh_dir("modes_cli", name);
  fs::copy_file(packing_dir() / "packing.h5", d / "packing.h5");
  const auto r = test::run_granwave(d, "modes " + (packing_dir() / "scene.toml").string() + " --out " + d.string() +
                                           " --quiet " + args, "OMP_NUM_THREADS=1");
  EXPECT_EQ(r.code, 0) << r.err;
  return d / "modes.h5";
}

// Reference: LAPACK's dense symmetric eigensolver through scipy, on the K and M modes.h5 holds
// (tests/cli/check_modes.py says the tolerances), at N = 500 with friction (1.4 k unknowns).
TEST(ModesCli, LowestModesEqualADenseSolveInScipy) {
  if (std::system("/usr/bin/python3 -c 'import h5py, scipy' > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "/usr/bin/python3 has no h5py or scipy (python3-h5py, python3-scipy)";
  const fs::path h5 = modes_of("scipy", "--count 16 --stiffness");
  const std::string cmd = "/usr/bin/python3 " + std::string(GRANWAVE_SOURCE_DIR) + "/tests/cli/check_modes.py " + h5.string();
  EXPECT_EQ(std::system(cmd.c_str()), 0) << "see: " << cmd;
  const io::ModesContent m = io::read_modes(h5.string());
  EXPECT_EQ(m.modes.omega2.size(), 16u);
  EXPECT_TRUE(m.friction);
  for (std::size_t i = 1; i < m.modes.omega2.size(); ++i) EXPECT_LE(m.modes.omega2[i - 1], m.modes.omega2[i]);
  // Each unknown's grain and component: 3 per grain with rotations.
  ASSERT_EQ(m.grain.size() % 3, 0u);
  for (std::size_t u = 0; u < m.grain.size(); ++u) EXPECT_EQ(m.component[u], static_cast<int>(u % 3));
}

// Reference: determinism (the Lanczos start vector and the trace's random vectors are seeded):
// a second run writes the same numbers, bit for bit.
TEST(ModesCli, SecondRunGivesTheSameBits) {
  const io::ModesContent a = io::read_modes(modes_of("bits_a", "--count 4 --moments 100").string());
  const io::ModesContent b = io::read_modes(modes_of("bits_b", "--count 4 --moments 100").string());
  EXPECT_EQ(a.modes.omega2, b.modes.omega2);
  EXPECT_EQ(a.dos.dos, b.dos.dos);
  EXPECT_EQ(a.moduli.c11, b.moduli.c11);
}

// Bad input: more modes than the network has unknowns, or none, exits 2 naming the limit, and
// writes no modes.h5.
TEST(ModesCli, ImpossibleModeCountIsABadInputAndWritesNothing) {
  const fs::path d = test::fresh_dir("modes_cli", "bad");
  fs::copy_file(packing_dir() / "packing.h5", d / "packing.h5");
  for (const char* count : {"100000", "0"}) {
    const auto r = test::run_granwave(d, "modes " + (packing_dir() / "scene.toml").string() + " --out " + d.string() +
                                             " --quiet --count " + count, "OMP_NUM_THREADS=1");
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("count"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(d / "modes.h5"));
  }
}

}  // namespace
}  // namespace granwave
