// The HDF5 layer's write path (io/h5.h): a file replaces an earlier one only when committed,
// write failures are IoErrors naming the file and the cause (no crash, also at HDF5's shutdown),
// and a damaged dataset is refused by its Fletcher32 checksum.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstring>
#include <fstream>
#include <iterator>
#include <numeric>
#include <string>
#include <vector>

#include "../scratch_dir.h"
#include "io/h5.h"
#include "core/errors.h"

namespace granwave {
namespace {

namespace fs = std::filesystem;
const auto* kScratch = test::remove_scratch_at_exit("h5");

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

std::vector<double> ramp(std::size_t n) {
  std::vector<double> v(n);
  for (std::size_t k = 0; k < n; ++k) v[k] = 1.0 + 1e-3 * static_cast<double>(k);
  return v;
}

TEST(H5Write, AnEarlierFileSurvivesUntilTheNewOneIsCommitted) {
  const fs::path d = test::fresh_dir("h5", "commit");
  const std::string path = (d / "out.h5").string();
  {
    h5::File f = h5::File::create(path);
    f.write("/x", ramp(10), "m", "old");
    f.commit();
  }
  const std::string old = slurp(path);
  {
    h5::File f = h5::File::create(path);
    f.write("/x", ramp(20), "m", "new, abandoned");
    EXPECT_TRUE(slurp(path) == old);
  }  // destroyed without commit: the temporary file goes, the old one stays
  EXPECT_TRUE(slurp(path) == old);
  EXPECT_FALSE(granwave::test::has_temporary_of(path));
  {
    h5::File f = h5::File::create(path);
    f.write("/x", ramp(30), "m", "new, kept aside");
    f.commit((d / "aside.h5").string());
  }
  EXPECT_TRUE(slurp(path) == old);
  EXPECT_EQ(h5::File::open((d / "aside.h5").string()).read_doubles("/x").size(), 30u);
}

// Flipping one byte of a dataset's data makes the read fail with the file's name, for a plain
// dataset, a matrix, a string dataset and an appended table.
// Strings are read back whether stored fixed-length (a C writer, write_strings) or variable-length
// (h5py, write_variable_strings), empty strings included; numbers are not strings.
TEST(H5Strings, FixedAndVariableLengthReadBack) {
  const fs::path d = test::fresh_dir("h5", "strings");
  const std::vector<std::string> v{"A", "B'", "equilibrium", ""};
  {
    auto f = h5::File::create((d / "s.h5").string());
    f.write_variable_strings("/var/kind", v, "1", "variable-length");
    f.write_strings("/fixed/kind", v, "fixed-length, null-terminated, padded to the longest");
    f.write("/numbers", std::vector<double>{1, 2}, "1", "not strings");
    f.commit();
  }
  const auto f = h5::File::open((d / "s.h5").string());
  EXPECT_EQ(f.read_strings("/var/kind"), v);
  EXPECT_EQ(f.read_strings("/fixed/kind"), v);
  EXPECT_THROW(f.read_strings("/numbers"), InputError);
  EXPECT_THROW(f.read_strings("/missing"), InputError);
}

TEST(H5Write, DamagedDataIsRefusedByItsChecksum) {
  const fs::path d = test::fresh_dir("h5", "checksum");
  const std::string path = (d / "c.h5").string();
  const std::vector<double> v = ramp(64);
  {
    h5::File f = h5::File::create(path);
    f.write("/x", v, "m", "ramp");
    h5::Table t(f, "/t", 2, "m", "table");
    for (std::size_t k = 0; k < 32; ++k) t.append(&v[2 * k]);
    f.commit();
  }
  const std::string good = slurp(path);
  // Each double of the ramp occurs once in /x and once in /t; damage the first occurrence of
  // v[10] (in one dataset), then the second (in the other).
  std::string needle(reinterpret_cast<const char*>(&v[10]), sizeof(double));
  const auto first = good.find(needle);
  ASSERT_NE(first, std::string::npos);
  const auto second = good.find(needle, first + 1);
  ASSERT_NE(second, std::string::npos);
  for (auto at : {first, second}) {
    std::string bad = good;
    bad[at + 3] ^= 0x10;
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bad;
    const h5::File f = h5::File::open(path);
    int refused = 0;
    for (const char* name : {"/x", "/t"}) {
      try {
        f.read_doubles(name);
      } catch (const InputError& e) {
        ++refused;
        EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      }
    }
    EXPECT_EQ(refused, 1) << "exactly the damaged dataset is refused";
  }
}

// A file size limit (EFBIG, like a full disk: the write fails mid-file) in a child process: the
// writer throws IoError naming the temporary file and the cause, leaves nothing under the final
// name, and the process then exits normally through HDF5's shutdown (no crash).
TEST(H5Write, WriteFailureIsAnIoErrorAndNoCrash) {
  const fs::path d = test::fresh_dir("h5", "efbig");
  const std::string path = (d / "big.h5").string();
  const std::string msg_file = (d / "message.txt").string();
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit lim{64 * 1024, 64 * 1024};
    setrlimit(RLIMIT_FSIZE, &lim);
    int code = 10;
    try {
      h5::File f = h5::File::create(path);
      h5::Table t(f, "/t", 100, "m", "rows");
      const std::vector<double> row = ramp(100);
      for (int k = 0; k < 2000; ++k) t.append(row);  // 1.6 MB
      f.commit();
      code = 11;  // no error: wrong
    } catch (const IoError& e) {
      std::ofstream(msg_file) << e.what();
      code = 0;
    } catch (...) {
      code = 12;
    }
    std::exit(code);  // runs HDF5's atexit shutdown
  }
  int st = 0;
  waitpid(pid, &st, 0);
  ASSERT_TRUE(WIFEXITED(st)) << "killed by signal " << (WIFSIGNALED(st) ? WTERMSIG(st) : 0);
  ASSERT_EQ(WEXITSTATUS(st), 0) << "10: not reached, 11: no error, 12: not an IoError";
  const std::string msg = slurp(msg_file);
  EXPECT_NE(msg.find(path + "."), std::string::npos) << msg;
  EXPECT_NE(msg.find(std::strerror(EFBIG)), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(granwave::test::has_temporary_of(path));
}

}  // namespace
}  // namespace granwave
