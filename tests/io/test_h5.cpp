// The HDF5 layer's write path (io/h5.h): a file replaces an earlier one only when committed,
// write failures are IoErrors naming the file and the cause (no crash, also at HDF5's shutdown),
// and a damaged dataset is refused by its Fletcher32 checksum; every string is written as
// variable-length UTF-8 and earlier fixed-length ones still read; dimension scales name the axes.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstring>
#include <fstream>
#include <iterator>
#include <numeric>
#include <string>
#include <utility>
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
// dataset and an appended table.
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

// What granwave wrote before variable-length strings: a fixed-length, null-terminated ASCII
// string of `value`'s length, as attribute `name` of `object` or as dataset `name` of `rows`.
void write_fixed_attr(hid_t object, const char* name, const std::string& value) {
  const hid_t type = H5Tcopy(H5T_C_S1), space = H5Screate(H5S_SCALAR);
  H5Tset_size(type, value.size());
  H5Tset_strpad(type, H5T_STR_NULLTERM);
  const hid_t a = H5Acreate2(object, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, type, value.c_str());
  H5Aclose(a), H5Sclose(space), H5Tclose(type);
}
void write_fixed_strings(hid_t file, const char* name, const std::vector<std::string>& rows) {
  std::size_t len = 1;
  for (const auto& r : rows) len = std::max(len, r.size() + 1);
  std::vector<char> buf(len * rows.size(), '\0');
  for (std::size_t i = 0; i < rows.size(); ++i) std::copy(rows[i].begin(), rows[i].end(), buf.begin() + long(i * len));
  const hsize_t n = rows.size();
  const hid_t type = H5Tcopy(H5T_C_S1), space = H5Screate_simple(1, &n, nullptr);
  H5Tset_size(type, len);
  H5Tset_strpad(type, H5T_STR_NULLTERM);
  const hid_t d = H5Dcreate2(file, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data());
  write_fixed_attr(d, "unit", "1");
  H5Dclose(d), H5Sclose(space), H5Tclose(type);
}

// Whether the string attribute `name` of `object` (or, name empty, the dataset `object`) is stored
// as variable-length UTF-8: what h5py reads as str.
bool variable_utf8(const std::string& path, const std::string& object, const std::string& name) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t o = name.empty() ? H5Dopen2(f, object.c_str(), H5P_DEFAULT)
                               : H5Aopen_by_name(f, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  const hid_t t = name.empty() ? H5Dget_type(o) : H5Aget_type(o);
  const bool yes = H5Tget_class(t) == H5T_STRING && H5Tis_variable_str(t) > 0 && H5Tget_cset(t) == H5T_CSET_UTF8;
  H5Tclose(t);
  name.empty() ? H5Dclose(o) : H5Aclose(o);
  H5Fclose(f);
  return yes;
}

// Every string granwave writes, attribute or dataset, is variable-length UTF-8 (h5py gives str,
// not bytes), non-ASCII and empty strings included; the strings of files written before
// (fixed-length ASCII) and numbers read as before.
TEST(H5Strings, WrittenAsVariableLengthUtf8AndEarlierFixedLengthReadBack) {
  const fs::path d = test::fresh_dir("h5", "strings");
  const std::string path = (d / "s.h5").string(), old = (d / "old.h5").string();
  const std::vector<std::string> v{"A", "B'", "equilibrium", "", "σ_yy·l/f"};
  {
    auto f = h5::File::create(path);
    f.write_strings("/events/kind", v, "kinds");
    f.write("/numbers", std::vector<double>{1, 2}, "N/m", "not strings");
    f.attr("/", "scene", std::string("name = \"σ\"\n"));
    f.attr("/", "empty", std::string());
    f.commit();
  }
  for (const auto& [object, name] : std::vector<std::pair<std::string, std::string>>{
           {"/", "scene"}, {"/", "empty"}, {"/numbers", "unit"}, {"/numbers", "description"}, {"/events/kind", "unit"}})
    EXPECT_TRUE(variable_utf8(path, object, name)) << object << "@" << name;
  EXPECT_TRUE(variable_utf8(path, "/events/kind", ""));
  const auto f = h5::File::open(path);
  EXPECT_EQ(f.read_strings("/events/kind"), v);
  EXPECT_EQ(f.read_attr_string("/", "scene"), "name = \"σ\"\n");
  EXPECT_EQ(f.read_attr_string("/", "empty"), "");
  EXPECT_EQ(f.read_attr_string("/numbers", "unit"), "N/m");
  EXPECT_THROW(f.read_strings("/numbers"), InputError);
  EXPECT_THROW(f.read_strings("/missing"), InputError);
  EXPECT_THROW(f.read_attr_string("/", "missing"), InputError);
  {
    const hid_t raw = H5Fcreate(old.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    write_fixed_attr(raw, "status", "complete");
    write_fixed_strings(raw, "/kind", v);
    H5Fclose(raw);
  }
  const auto o = h5::File::open(old);
  EXPECT_FALSE(variable_utf8(old, "/", "status"));
  EXPECT_EQ(o.read_attr_string("/", "status"), "complete");
  EXPECT_EQ(o.read_attr_string("/kind", "unit"), "1");
  EXPECT_EQ(o.read_strings("/kind"), v);
  EXPECT_EQ(o.verify_all_datasets(), 1u);
}

// A dimension scale names the axis of every dataset attached to it, as xarray shows it; a dataset
// whose axis has another length is refused (a writer's mistake).
TEST(H5Scales, AttachedScalesNameTheAxes) {
  const fs::path d = test::fresh_dir("h5", "scales");
  const std::string path = (d / "d.h5").string();
  {
    auto f = h5::File::create(path);
    h5::Table time(f, "/probes/time", std::vector<std::size_t>{}, h5::Table::Type::f64, "s", "sample time");
    h5::Table sigma(f, "/probes/sigma_yy", 3, "N/m", "stress at each probe");
    f.write("/probes/x", std::vector<double>{1, 2, 3}, "l", "probes");
    f.write("/probes/other", std::vector<double>{1, 2, 3}, "l", "no scale");
    f.attach_scale("/probes/time", {"/probes/sigma_yy"});
    f.attach_scale("/probes/x", {"/probes/sigma_yy"}, 1);
    EXPECT_THROW(f.attach_scale("/probes/x", {"/probes/sigma_yy"}, 0), std::logic_error);
    for (int k = 0; k < 4; ++k) {  // appended after the attaching, as a run records
      const double t = 1e-6 * k, row[3] = {1.0 * k, 2.0, 3.0};
      time.append(&t);
      sigma.append(row);
    }
    f.commit();
  }
  const auto f = h5::File::open(path);
  EXPECT_EQ(f.dimension_scales("/probes/sigma_yy"), (std::vector<std::string>{"time", "x"}));
  EXPECT_EQ(f.dimension_scales("/probes/x"), (std::vector<std::string>{"x"}));  // a scale is its own
  EXPECT_EQ(f.dimension_scales("/probes/other"), (std::vector<std::string>{""}));
  EXPECT_EQ(f.shape("/probes/sigma_yy"), (std::vector<std::size_t>{4, 3}));
  EXPECT_EQ(f.read_doubles("/probes/time").at(3), 3e-6);
}

}  // namespace
}  // namespace granwave
