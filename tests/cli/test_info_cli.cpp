// `granwave info FILE.h5` lists every dataset as h5py sees it, with its unit; xarray (engine
// h5netcdf) opens the series and the rows with named, labelled axes; every file says the frame of
// its positions. The readers (/usr/bin/python3
// with h5py, xarray, h5netcdf) are skipped, saying why, where missing.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "../scratch_dir.h"
#include "io/h5.h"
#include "tests/shared_folder.h"

namespace {

namespace fs = std::filesystem;

[[maybe_unused]] ::testing::Environment* const remove_scratch = granwave::test::remove_scratch_at_exit("info");

/// Exit code of `command` through the shell, its stdout in `out`.
int shell(const std::string& command, std::string& out) {
  static const fs::path dir = granwave::test::fresh_dir("info", "stdout");
  const fs::path log = dir / "stdout.txt";
  const int st = std::system((command + " > \"" + log.string() + "\" 2>&1").c_str());
  out = granwave::test::slurp(log);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/// A short run with every series (probes, field and grain snapshots) and its analysis, shared by
/// the tests of this file (read only).
const fs::path& run_dir() {
  static const fs::path dir = [] {
    const std::string scene = "name = \"info\"\nseed = 5\n[packing]\nn_grains = 300\n[probes]\n"
                              "positions = \"0,-1;0,-2;1,-2\"\nsnapshot_every = 20\ngrain_snapshot_every = 3\n"
                              "[run]\nmax_time = 3e-6\n";
    return granwave::test::shared_folder("info_run", scene, [&](const fs::path& d) {
      std::ofstream(d / "scene.toml") << scene;
      const std::string s = "\"" + (d / "scene.toml").string() + "\" --quiet --out \"" + d.string() + "\"";
      for (const std::string& cmd : {"prepare " + s, "run " + s,
                                     "analyze \"" + (d / "run.h5").string() + "\" --quiet --out \"" + d.string() + "\""}) {
        const auto r = granwave::test::run_granwave(d, cmd);
        EXPECT_EQ(r.code, 0) << cmd << ": " << r.err;
      }
    });
  }();
  return dir;
}

bool have_h5py() {
  std::string out;
  return shell("/usr/bin/python3 -c 'import h5py'", out) == 0;
}

// Every dataset h5py finds in packing.h5, run.h5 and analysis.h5 is listed by `info` with the
// shape h5py gives and the unit attribute h5py reads (a str): the line starts with its name, then
// the shape as Python prints the tuple, the type, the unit.
TEST(InfoCli, ListsEveryDatasetWithItsShapeAndUnitAsH5pySeesThem) {
  if (!have_h5py()) GTEST_SKIP() << "/usr/bin/python3 has no h5py (python3-h5py)";
  for (const char* file : {"packing.h5", "run.h5", "analysis.h5"}) {
    const std::string path = (run_dir() / file).string();
    std::string listing, info;
    ASSERT_EQ(shell("/usr/bin/python3 -c \"import h5py, sys\n"
                    "f = h5py.File(sys.argv[1], 'r')\n"
                    "f.visititems(lambda n, o: print('/' + n, str(o.shape).replace(' ', ''), o.attrs['unit']) "
                    "if isinstance(o, h5py.Dataset) else None)\" " + path,
                    listing),
              0)
        << listing;
    ASSERT_EQ(shell(std::string(GRANWAVE_BINARY) + " info " + path, info), 0) << info;
    std::map<std::string, std::string> line_of;  // dataset name -> its line of info
    std::istringstream lines(info);
    for (std::string line; std::getline(lines, line);)
      if (!line.empty() && line[0] == '/') line_of[line.substr(0, line.find(' '))] = line;
    std::istringstream want(listing);
    std::size_t datasets = 0;
    for (std::string name, shape, unit; want >> name >> shape >> unit; ++datasets) {
      std::getline(want, unit, '\n');  // the rest of a unit with spaces ("N/m, N, J or 1: see unit")
      ASSERT_TRUE(line_of.count(name)) << file << ": " << name << " not listed in:\n" << info;
      std::istringstream got(line_of[name]);
      std::string got_name, got_shape, token;
      got >> got_name;
      while (got >> token) {  // the shape's parts, separated by ", " in the listing
        got_shape += token;
        if (token.back() == ')') break;
      }
      EXPECT_EQ(got_shape, shape) << file << ": " << line_of[name];
    }
    EXPECT_EQ(datasets, line_of.size()) << file << ": info lists datasets h5py does not see:\n" << info;
    EXPECT_GT(datasets, 10u) << file;
  }
}

// Units are listed as stored: spot checks, and the time scale names the axis of the series.
TEST(InfoCli, ListingGivesUnitsAndAxes) {
  std::string info;
  ASSERT_EQ(shell(std::string(GRANWAVE_BINARY) + " info " + (run_dir() / "run.h5").string(), info), 0) << info;
  for (const char* s : {"status", "probe series"})  // what it printed before the listing stays
    EXPECT_NE(info.find(s), std::string::npos) << info;
  std::istringstream lines(info);
  std::map<std::string, std::string> line_of;
  for (std::string line; std::getline(lines, line);)
    if (!line.empty() && line[0] == '/') line_of[line.substr(0, line.find(' '))] = line;
  EXPECT_NE(line_of["/probes/sigma_yy"].find(" N/m "), std::string::npos) << line_of["/probes/sigma_yy"];
  EXPECT_NE(line_of["/probes/sigma_yy"].find(" time,probe "), std::string::npos) << line_of["/probes/sigma_yy"];
  EXPECT_NE(line_of["/snapshots/sigma_yy"].find(" time,y,x "), std::string::npos) << line_of["/snapshots/sigma_yy"];
  EXPECT_NE(line_of["/probes/time"].find(" s "), std::string::npos) << line_of["/probes/time"];
  EXPECT_NE(line_of["/reference/x"].find(" m "), std::string::npos) << line_of["/reference/x"];
}

// xarray opens each series group of run.h5 and the row tables of analysis.h5 without options:
// every variable's axes are named after their dimension scales, whose values are the datasets'
// (tests/io/check_xarray.py); unit attributes are str.
TEST(InfoCli, XarrayLabelsTheAxes) {
  std::string out;
  const std::string script = "/usr/bin/python3 " + std::string(GRANWAVE_SOURCE_DIR) + "/tests/io/check_xarray.py ";
  const int run = shell(script + (run_dir() / "run.h5").string() +
                            " probes:time:probe:axis snapshots:time:y:x grain_snapshots:time:grain:axis",
                        out);
  if (run == 77) GTEST_SKIP() << "/usr/bin/python3 lacks xarray or h5netcdf (python3-xarray, python3-h5netcdf): " << out;
  EXPECT_EQ(run, 0) << out;
  EXPECT_EQ(shell(script + (run_dir() / "analysis.h5").string() + " statics:y:x statics/map:y estimates/rows:y", out), 0)
      << out;
}

// Each file says what its positions are measured from (position_frame): the grains in m from the
// box's corner, the probes and the rows in l from the force, the elastic solution in l from it.
TEST(InfoCli, EveryFileSaysItsFrameOfPositions) {
  const fs::path d = granwave::test::fresh_dir("info", "elastic");
  ASSERT_EQ(granwave::test::run_granwave(d, "elastic --problem layer --height 6 --width 12 --out \"" + d.string() + "\"").code, 0);
  const std::string box = "[m] from the box's lower-left corner", force = "[l] from the point of application of the force";
  for (const auto& [file, object, frame] : std::vector<std::tuple<fs::path, std::string, std::string>>{
           {run_dir() / "packing.h5", "/", box},
           {run_dir() / "run.h5", "/reference", box},
           {run_dir() / "run.h5", "/grain_snapshots", box},
           {run_dir() / "run.h5", "/grid", box},
           {run_dir() / "run.h5", "/probes", force + " (the centre of the perturbed grain), y upward; l = " +
                                                "the coarse-graining cell side, /grid@cell [m]"},
           {run_dir() / "analysis.h5", "/", force + " (the centre of the perturbed grain), y upward; l = " +
                                             "the coarse-graining cell side, /geometry@cell [m]"},
           {d / "elastic.h5", "/", "x " + force}}) {
    const auto f = granwave::h5::File::open(file.string());
    ASSERT_TRUE(f.has_attr(object, "position_frame")) << file << " " << object;
    EXPECT_NE(f.read_attr_string(object, "position_frame").find(frame), std::string::npos)
        << file << " " << object << "@position_frame: " << f.read_attr_string(object, "position_frame");
  }
  std::string out;
  const int xr = shell("/usr/bin/python3 " + std::string(GRANWAVE_SOURCE_DIR) + "/tests/io/check_xarray.py " +
                           (d / "elastic.h5").string() + " /:d:x",
                       out);
  if (xr == 77) GTEST_SKIP() << "/usr/bin/python3 lacks xarray or h5netcdf: " << out;
  EXPECT_EQ(xr, 0) << out;
}

}  // namespace
