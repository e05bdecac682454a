// `granwave export` and `granwave prepare --from NAME.data` through the real executable, and the
// files they write read back by the tools they are for: LAMMPS (`lmp`) and ParaView's XDMF
// readers (`pvpython`). Those tests are skipped, saying why, where the program is missing.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "../scratch_dir.h"
#include "tests/shared_folder.h"
#include "io/h5.h"
#include "io/lammps.h"

namespace {

namespace fs = std::filesystem;
using granwave::h5::File;

const auto scratch_env = granwave::test::remove_scratch_at_exit("io_export");

int run(const std::string& cmd) {
  const int st = std::system((cmd + " > /dev/null 2>&1").c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128;
}
bool have(const std::string& program) { return run("command -v " + program) == 0; }

std::string gw() { return GRANWAVE_BINARY; }

/// A 300-grain packing with walls, prepared once per ctest run (~1 s), and its scene.
struct Fixture {
  fs::path dir, scene, packing;
};
const Fixture& fixture() {
  static const Fixture f = [] {
    const std::string scene = "name = \"tiny\"\nseed = 3\n[packing]\nn_grains = 300\n[probes]\npositions = \"1,-2\"\n"
                              "cell = 0.25e-3\nsnapshot_every = 0\n";
    Fixture x;
    x.dir = granwave::test::shared_packing(scene);
    x.scene = x.dir / "scene.toml";
    x.packing = x.dir / "packing.h5";
    return x;
  }();
  return f;
}

/// A run of the fixture's packing with extra --set options, in its own folder.
fs::path run_of(const std::string& name, const std::string& sets) {
  const auto d = granwave::test::fresh_dir("io_export", name);
  fs::copy_file(fixture().packing, d / "packing.h5");
  EXPECT_EQ(run("OMP_NUM_THREADS=1 " + gw() + " run " + fixture().scene.string() + " --quiet --out " + d.string() + " " + sets),
            0);
  return d / "run.h5";
}

/// The last snapshot of a LAMMPS dump (custom or local, io::read_lammps_dump): column name → values.
std::map<std::string, std::vector<double>> read_dump(const fs::path& p) {
  const granwave::io::LammpsDump d = granwave::io::read_lammps_dump(p.string());
  std::map<std::string, std::vector<double>> out;
  for (const auto& row : d.rows)
    for (std::size_t c = 0; c < d.columns.size(); ++c) out[d.columns[c]].push_back(row[c]);
  return out;
}

TEST(ExportCli, PrepareFromLammpsDataKeepsThePositionsBitForBit) {
  const auto d = granwave::test::fresh_dir("io_export", "roundtrip");
  ASSERT_EQ(run(gw() + " export " + fixture().packing.string() + " --format lammps-data --out " + (d / "p.data").string()), 0);
  ASSERT_EQ(run("OMP_NUM_THREADS=1 " + gw() + " prepare " + fixture().scene.string() + " --quiet --from " +
                (d / "p.data").string() + " --out " + d.string()),
            0);
  const File a = File::open(fixture().packing.string()), b = File::open((d / "packing.h5").string());
  for (const char* k : {"/grains/x", "/grains/y", "/grains/radius", "/box"}) EXPECT_EQ(a.read_doubles(k), b.read_doubles(k)) << k;
  EXPECT_EQ(a.read_bytes("/grains/is_wall"), b.read_bytes("/grains/is_wall"));
  EXPECT_EQ(a.read_attr_double("/box", "periodic_y"), b.read_attr_double("/box", "periodic_y"));
  // The same grains make the same contacts and forces.
  EXPECT_EQ(a.read_ints("/contacts/i"), b.read_ints("/contacts/i"));
  EXPECT_EQ(a.read_doubles("/contacts/fn"), b.read_doubles("/contacts/fn"));
}

TEST(ExportCli, GrainAndContactTablesHoldThePackingsDoubles) {
  const auto d = granwave::test::fresh_dir("io_export", "tables");
  const std::string pk = fixture().packing.string();
  for (const char* f : {"lammps-dump", "lammps-local", "xyz"})
    ASSERT_EQ(run(gw() + " export " + pk + " --format " + f + " --out " + (d / f).string()), 0) << f;
  const File h = File::open(pk);
  const auto x = h.read_doubles("/grains/x"), y = h.read_doubles("/grains/y"), r = h.read_doubles("/grains/radius");
  const auto wall = h.read_bytes("/grains/is_wall");
  auto dump = read_dump(d / "lammps-dump");
  ASSERT_EQ(dump["x"].size(), x.size());
  for (std::size_t a = 0; a < x.size(); ++a) {
    EXPECT_EQ(dump["id"][a], a + 1.0);
    EXPECT_EQ(dump["x"][a], x[a]);  // 17 digits: the same double
    EXPECT_EQ(dump["y"][a], y[a]);
    EXPECT_EQ(dump["radius"][a], r[a]);
    EXPECT_EQ(dump["type"][a] >= 3, wall[a] != 0) << a;
  }
  EXPECT_EQ(granwave::io::read_lammps_dump((d / "lammps-dump").string()).frames, 1u);  // a packing: one frame
  auto local = read_dump(d / "lammps-local");
  EXPECT_EQ(local["fn"], h.read_doubles("/contacts/fn"));
  const auto ci = h.read_ints("/contacts/i");
  ASSERT_EQ(local["atom1"].size(), ci.size());
  for (std::size_t c = 0; c < ci.size(); ++c) EXPECT_EQ(local["atom1"][c], ci[c] + 1.0);
  // Extended XYZ: count, cell, then id type x y z radius mass per grain.
  std::ifstream xyz(d / "xyz");
  std::string line;
  std::getline(xyz, line);
  EXPECT_EQ(line, std::to_string(x.size()));
  std::getline(xyz, line);
  EXPECT_NE(line.find("pbc=\"T F F\""), std::string::npos) << line;  // walls: y bounded
  for (std::size_t a = 0; a < x.size() && std::getline(xyz, line); ++a) {
    std::istringstream ls(line);
    double id, type, px, py;
    ls >> id >> type >> px >> py;
    EXPECT_EQ(px, x[a]);
    EXPECT_EQ(py, y[a]);
  }
}

/// A run of the fixture's packing with 8 grain snapshots (every 2nd of the field snapshots every 20
/// steps), made once per ctest run (tests/shared_folder.h, read only): its run.h5.
fs::path frames_run() {
  const std::string sets = "--set run.max_time=4e-6 --set probes.snapshot_every=20 --set probes.grain_snapshot_every=2";
  return granwave::test::shared_folder("export_frames", fixture().dir.string() + "\n" + sets, [&](const fs::path& d) {
    fs::copy_file(fixture().packing, d / "packing.h5");
    EXPECT_EQ(run("OMP_NUM_THREADS=1 " + gw() + " run " + fixture().scene.string() + " --quiet --out " + d.string() + " " + sets),
              0);
  }) / "run.h5";
}

/// The frames of an extended XYZ file: per frame its comment line and its rows split in words.
struct XyzFrame {
  std::string comment;
  std::vector<std::vector<std::string>> rows;
};
std::vector<XyzFrame> read_xyz(const fs::path& p) {
  std::ifstream in(p);
  std::vector<XyzFrame> frames;
  for (std::string line; std::getline(in, line);) {
    const std::size_t n = std::stoul(line);
    XyzFrame f;
    std::getline(in, f.comment);
    for (std::size_t a = 0; a < n && std::getline(in, line); ++a) {
      std::istringstream ls(line);
      f.rows.emplace_back();
      for (std::string w; ls >> w;) f.rows.back().push_back(w);
    }
    frames.push_back(std::move(f));
  }
  return frames;
}

// Every grain snapshot of run.h5 is a frame of the dump, the dump local and the extended XYZ, at
// its step and time, holding the positions then and their displacement, velocity and force change,
// read back through granwave's own dump reader: the same doubles (17 significant digits).
TEST(ExportCli, DumpsAndXyzHoldOneFramePerGrainSnapshot) {
  const fs::path h5 = frames_run();
  const fs::path d = granwave::test::fresh_dir("io_export", "frames");
  for (const char* f : {"lammps-dump", "lammps-local", "xyz"})
    ASSERT_EQ(run(gw() + " export " + h5.string() + " --format " + f + " --out " + (d / f).string()), 0) << f;
  const File f = File::open(h5.string());
  const auto time = f.read_doubles("/grain_snapshots/time");
  const auto step = f.read_int64s("/grain_snapshots/step");
  const auto pos = f.read_doubles("/grain_snapshots/position"), u = f.read_doubles("/grain_snapshots/displacement");
  const auto v = f.read_doubles("/grain_snapshots/velocity"), df = f.read_doubles("/grain_snapshots/force_change");
  const auto ci = f.read_ints("/reference/contact_i");
  const auto fn = f.read_doubles("/reference/fn");
  const auto dfn = f.read_doubles("/static/dfn");
  const std::size_t frames = time.size(), n = f.read_doubles("/reference/x").size();
  ASSERT_EQ(frames, 8u);
  for (const std::size_t k : {std::size_t{0}, frames / 2, frames - 1}) {
    const granwave::io::LammpsDump dump = granwave::io::read_lammps_dump((d / "lammps-dump").string(), static_cast<long>(k));
    EXPECT_EQ(dump.frames, frames);
    EXPECT_EQ(dump.timestep, step[k]);
    EXPECT_EQ(dump.time, time[k]);
    ASSERT_EQ(dump.rows.size(), n);
    const std::size_t x = dump.column("x"), y = dump.column("y"), ux = dump.column("ux"), vy = dump.column("vy");
    const std::size_t dfx = dump.column("dfx");
    for (std::size_t a = 0; a < n; ++a) {
      const std::size_t at = 2 * (k * n + a);
      EXPECT_EQ(dump.rows[a][dump.column("id")], a + 1.0);
      EXPECT_EQ(dump.rows[a][x], pos[at]) << k << " " << a;
      EXPECT_EQ(dump.rows[a][y], pos[at + 1]) << k << " " << a;
      EXPECT_EQ(dump.rows[a][ux], u[at]) << k << " " << a;
      EXPECT_EQ(dump.rows[a][vy], v[at + 1]) << k << " " << a;
      EXPECT_EQ(dump.rows[a][dfx], df[at]) << k << " " << a;
    }
    const granwave::io::LammpsDump local = granwave::io::read_lammps_dump((d / "lammps-local").string(), static_cast<long>(k));
    EXPECT_EQ(local.frames, frames);
    EXPECT_EQ(local.timestep, step[k]);
    EXPECT_EQ(local.time, time[k]);
    ASSERT_EQ(local.rows.size(), ci.size());
    for (std::size_t c = 0; c < ci.size(); ++c) {
      EXPECT_EQ(local.rows[c][local.column("atom1")], ci[c] + 1.0);
      EXPECT_EQ(local.rows[c][local.column("fn")], fn[c]);
      EXPECT_EQ(local.rows[c][local.column("dfn_final")], dfn[c]);
    }
  }
  const auto xyz = read_xyz(d / "xyz");
  ASSERT_EQ(xyz.size(), frames);
  const std::size_t k = frames / 2;
  char stamp[96];
  std::snprintf(stamp, sizeof stamp, " Time=%.17g step=%lld ", time[k], static_cast<long long>(step[k]));
  EXPECT_NE(xyz[k].comment.find(stamp), std::string::npos) << xyz[k].comment;
  ASSERT_EQ(xyz[k].rows.size(), n);
  for (std::size_t a = 0; a < n; ++a) {
    EXPECT_EQ(std::stod(xyz[k].rows[a].at(2)), pos[2 * (k * n + a)]) << a;
    EXPECT_EQ(std::stod(xyz[k].rows[a].at(3)), pos[2 * (k * n + a) + 1]) << a;
  }
}

// ASE, which reads both formats as OVITO does, sees the same frames (tests/io/read_frames_ase.py).
TEST(ExportCli, AseReadsEveryGrainSnapshotAsAFrame) {
  if (run("/usr/bin/python3 -c 'import ase.io, h5py'") != 0)
    GTEST_SKIP() << "/usr/bin/python3 lacks ase or h5py (Debian packages python3-ase, python3-h5py)";
  const fs::path h5 = frames_run();
  const fs::path d = granwave::test::fresh_dir("io_export", "frames_ase"), dump = d / "run.dump", xyz = d / "run.xyz";
  ASSERT_EQ(run(gw() + " export " + h5.string() + " --format lammps-dump --out " + dump.string()), 0);
  ASSERT_EQ(run(gw() + " export " + h5.string() + " --format xyz --out " + xyz.string()), 0);
  const std::string script = std::string(GRANWAVE_SOURCE_DIR) + "/tests/io/read_frames_ase.py ";
  const std::string cmd = "/usr/bin/python3 " + script + h5.string() + " " + dump.string() + " " + xyz.string();
  EXPECT_EQ(run(cmd), 0) << "see: " << cmd;
}

// A run without grain snapshots exports one frame, as a packing does: the reference positions and
// the final displacement.
TEST(ExportCli, RunWithoutGrainSnapshotsExportsOneFrame) {
  const fs::path h5 = run_of("one_frame", "--set run.max_time=2e-6");
  const fs::path dump = h5.parent_path() / "run.dump";
  ASSERT_EQ(run(gw() + " export " + h5.string() + " --format lammps-dump"), 0);
  const granwave::io::LammpsDump d = granwave::io::read_lammps_dump(dump.string());
  EXPECT_EQ(d.frames, 1u);
  EXPECT_EQ(d.timestep, 0);
  EXPECT_TRUE(std::isnan(d.time)) << d.time;  // no ITEM: TIME
  const File f = File::open(h5.string());
  const auto x = f.read_doubles("/reference/x"), ux = f.read_doubles("/static/ux");
  ASSERT_EQ(d.rows.size(), x.size());
  for (std::size_t a = 0; a < x.size(); ++a) {
    EXPECT_EQ(d.rows[a][d.column("x")], x[a]);
    EXPECT_EQ(d.rows[a][d.column("ux")], ux[a]);
  }
}

TEST(ExportCli, RefusesBadRequestsAndKeepsExistingFiles) {
  const auto d = granwave::test::fresh_dir("io_export", "refuse");
  const std::string pk = fixture().packing.string(), out = (d / "p.xyz").string();
  EXPECT_EQ(run(gw() + " export " + pk + " --format pdb --out " + out), 2);
  EXPECT_EQ(run(gw() + " export " + (d / "missing.h5").string() + " --format xyz --out " + out), 2);
  EXPECT_EQ(run(gw() + " export " + pk + " --format xdmf --out " + (d / "p.xdmf").string()), 2);  // not a run
  EXPECT_FALSE(fs::exists(d / "p.xdmf"));
  std::ofstream(out) << "keep me\n";
  EXPECT_EQ(run(gw() + " export " + pk + " --format xyz --out " + out), 2);
  EXPECT_EQ(granwave::test::slurp(out), "keep me\n");
  EXPECT_EQ(run(gw() + " export " + pk + " --format xyz --force --out " + out), 0);
  EXPECT_EQ(granwave::test::slurp(out).rfind("300\nLattice=", 0), 0u);
  // An output folder that does not exist is made, and no temporary file is left anywhere.
  EXPECT_EQ(run(gw() + " export " + pk + " --format csv --out " + (d / "no" / "p.csv").string()), 0);
  EXPECT_TRUE(fs::exists(d / "no" / "p.csv"));
  for (const auto& e : fs::recursive_directory_iterator(d)) EXPECT_NE(e.path().extension(), ".tmp") << e.path();
}

TEST(ExportCli, LammpsInputBesideTheSameLammpsDataKeepsIt) {
  // --format lammps-data writes NAME.data, the very data file --format lammps-input reads: exporting
  // both into one folder is no error; a different NAME.data there is still refused.
  const auto d = granwave::test::fresh_dir("io_export", "data_then_input");
  const std::string pk = fixture().packing.string();
  ASSERT_EQ(run(gw() + " export " + pk + " --format lammps-data --out " + (d / "p.data").string()), 0);
  const std::string data = granwave::test::slurp(d / "p.data");
  EXPECT_EQ(run(gw() + " export " + pk + " --format lammps-input --out " + (d / "in.p.lmp").string()), 0);
  EXPECT_TRUE(fs::exists(d / "in.p.lmp"));
  EXPECT_EQ(granwave::test::slurp(d / "p.data"), data);
  std::ofstream(d / "q.data") << "keep me\n";
  EXPECT_EQ(run(gw() + " export " + pk + " --format lammps-input --out " + (d / "in.q.lmp").string()), 2);
  EXPECT_EQ(granwave::test::slurp(d / "q.data"), "keep me\n");
  EXPECT_FALSE(fs::exists(d / "in.q.lmp"));
  for (const auto& e : fs::directory_iterator(d)) EXPECT_NE(e.path().extension(), ".export") << e.path();
}

TEST(ExportCli, LammpsRunZeroGivesGranwavesContactForces) {
  if (!have("lmp")) GTEST_SKIP() << "LAMMPS (lmp, Debian package lammps) is not installed";
  const auto d = granwave::test::fresh_dir("io_export", "lmp_static");
  ASSERT_EQ(run(gw() + " export " + fixture().packing.string() + " --format lammps-input --out " + (d / "in.p.lmp").string()),
            0);
  ASSERT_EQ(run("cd " + d.string() + " && lmp -in in.p.lmp -log none -screen none"), 0);
  const File f = File::open(fixture().packing.string());
  const auto ci = f.read_ints("/contacts/i"), cj = f.read_ints("/contacts/j");
  const auto fn = f.read_doubles("/contacts/fn"), x = f.read_doubles("/grains/x"), y = f.read_doubles("/grains/y");
  const auto r = f.read_doubles("/grains/radius"), box = f.read_doubles("/box");
  auto pairs = read_dump(d / "p.pairs.dump");
  std::map<std::pair<int, int>, double> theirs;
  for (std::size_t k = 0; k < pairs["c_pi[1]"].size(); ++k) {
    if (!(pairs["c_pl[2]"][k] > 0.0)) continue;
    const int a = static_cast<int>(pairs["c_pi[1]"][k]) - 1, b = static_cast<int>(pairs["c_pi[2]"][k]) - 1;
    theirs[{std::min(a, b), std::max(a, b)}] = pairs["c_pl[2]"][k];
  }
  ASSERT_EQ(theirs.size(), fn.size()) << "LAMMPS and granwave see different contacts";
  // Both codes evaluate f_n = (C_n/3) sqrt(R_eff) delta^3/2 on the same doubles: a few roundings
  // (1e-13 f_n). Across the periodic seam LAMMPS moves an image by x + L, one rounding of ulp(L)
  // per coordinate, so delta differs by up to ~2 ulp(L) and f_n by 3/2 f_n ddelta/delta.
  const double ulp_l = std::nextafter(std::max(box[0], box[1]), 1.0) - std::max(box[0], box[1]);
  double worst = 0.0;
  for (std::size_t c = 0; c < fn.size(); ++c) {
    auto it = theirs.find({ci[c], cj[c]});
    ASSERT_NE(it, theirs.end()) << "contact " << ci[c] << "-" << cj[c] << " missing in LAMMPS";
    double dx = std::abs(x[cj[c]] - x[ci[c]]);
    dx = std::min(dx, box[0] - dx);
    const double delta = r[ci[c]] + r[cj[c]] - std::hypot(dx, y[cj[c]] - y[ci[c]]);  // [m]
    const double tol = 1e-13 * fn[c] + 1.5 * fn[c] / delta * 4.0 * ulp_l;
    EXPECT_LE(std::abs(it->second - fn[c]), tol) << "contact " << ci[c] << "-" << cj[c];
    worst = std::max(worst, std::abs(it->second - fn[c]) / fn[c]);
  }
  std::printf("LAMMPS run 0: %zu contacts, max |dfn|/fn = %.3g\n", fn.size(), worst);
}

TEST(ExportCli, LammpsRerunsAFrictionlessTransient) {
  if (!have("lmp")) GTEST_SKIP() << "LAMMPS (lmp, Debian package lammps) is not installed";
  // ~3000 steps of the damped transient (gamma t = 0.8), frictionless so the tangential history
  // conventions (bench/README.md) do not enter.
  const fs::path h5 = run_of("lmp_run", "--set run.friction=0 --set run.max_time=4e-5");
  const fs::path d = h5.parent_path();
  ASSERT_EQ(run(gw() + " export " + h5.string() + " --format lammps-input"), 0);
  ASSERT_EQ(run("cd " + d.string() + " && lmp -in in.run.lmp -log none -screen none"), 0);
  const File f = File::open(h5.string());
  const auto ux = f.read_doubles("/static/ux"), uy = f.read_doubles("/static/uy");
  const auto rattler = File::open((d / "packing.h5").string()).read_bytes("/grains/is_rattler");
  auto fin = read_dump(d / "run.final.dump");
  ASSERT_EQ(fin["c_du[1]"].size(), ux.size());
  double umax = 0.0, dmax = 0.0;
  for (std::size_t a = 0; a < ux.size(); ++a) umax = std::max(umax, std::hypot(ux[a], uy[a]));
  for (std::size_t a = 0; a < ux.size(); ++a)
    if (!rattler[a]) dmax = std::max(dmax, std::hypot(ux[a] - fin["c_du[1]"][a], uy[a] - fin["c_du[2]"][a]));
  // The codes damp at different points of the Verlet step (granwave exactly over each half step,
  // LAMMPS as a force on the half-step velocity): O(gamma dt) = 3e-4 of the damping force per
  // step, ~1e-3 of u after this transient. 3e-3 is below what a 10 % error in the damping gives
  // (1e-2, tried by hand) or k_t, k_n or the force mapped wrongly (O(1)). Rattlers hang on contacts
  // of the reference's residual size, which LAMMPS feels in full: they are left out.
  EXPECT_LE(dmax, 3e-3 * umax);
  EXPECT_GT(umax, 0.0);
  std::printf("LAMMPS transient: max |du| = %.3g max |u| over non-rattlers\n", dmax / umax);
}

/// ParaView's three readers of an .xdmf file, as its GUI offers them: the legacy one and Xdmf3's two.
const char* const paraview_readers[] = {"XDMFReader", "Xdmf3ReaderS", "Xdmf3ReaderT"};

/// tests/io/read_xdmf.py with each reader: every array what `h5` holds, bit for bit.
void expect_every_reader_reads(const fs::path& xdmf, const fs::path& h5) {
  const std::string script = std::string(GRANWAVE_SOURCE_DIR) + "/tests/io/read_xdmf.py ";
  for (const char* reader : paraview_readers)
    EXPECT_EQ(run("pvpython " + script + reader + " " + xdmf.string() + " " + h5.string()), 0)
        << reader << " on " << xdmf << "; see: pvpython " << script << reader << " " << xdmf.string() << " " << h5.string();
}

// One time series: each snapshot time a step holding the stress as cell data on the cells, the
// grains of the last grain snapshot and the final state, read alike by the three readers.
TEST(ExportCli, ParaViewReadsTheRunAsATimeSeries) {
  if (!have("pvpython")) GTEST_SKIP() << "ParaView's pvpython (Debian packages paraview, python3-paraview) is not installed";
  const fs::path h5 =
      run_of("xdmf", "--set run.max_time=4e-6 --set probes.snapshot_every=20 --set probes.grain_snapshot_every=2");
  const fs::path xdmf = h5.parent_path() / "run.xdmf";
  // The run writes it beside run.h5; export writes the same again.
  ASSERT_TRUE(fs::exists(xdmf));
  const fs::path again = h5.parent_path() / "exported.xdmf";
  ASSERT_EQ(run(gw() + " export " + h5.string() + " --format xdmf --out " + again.string()), 0);
  EXPECT_EQ(granwave::test::slurp(again), granwave::test::slurp(xdmf));
  // The XML refers to the run file beside it by its relative name.
  EXPECT_NE(granwave::test::slurp(xdmf).find(">run.h5:/snapshots/sigma_yy<"), std::string::npos);
  expect_every_reader_reads(xdmf, h5);
  // The analysis of the same run: its rows and the elastic references.
  const fs::path an = h5.parent_path() / "analysis.h5";
  ASSERT_EQ(run("OMP_NUM_THREADS=1 " + gw() + " analyze " + h5.string() + " --quiet"), 0);
  // analyze writes analysis.xdmf beside analysis.h5; export writes the same.
  ASSERT_EQ(run(gw() + " export " + an.string() + " --format xdmf --out " + (h5.parent_path() / "an.xdmf").string()), 0);
  EXPECT_EQ(granwave::test::slurp(h5.parent_path() / "an.xdmf"), granwave::test::slurp(h5.parent_path() / "analysis.xdmf"));
  expect_every_reader_reads(h5.parent_path() / "analysis.xdmf", an);
  EXPECT_EQ(run(gw() + " export " + an.string() + " --format xyz"), 2);  // fields, no grains
}

// A run without snapshots (the default): the final state alone, no time steps.
TEST(ExportCli, ParaViewReadsARunWithoutSnapshots) {
  if (!have("pvpython")) GTEST_SKIP() << "ParaView's pvpython (Debian packages paraview, python3-paraview) is not installed";
  const fs::path h5 = run_of("xdmf_static", "--set run.max_time=2e-6");
  expect_every_reader_reads(h5.parent_path() / "run.xdmf", h5);
}

// `granwave run` writes run.xdmf; exporting it again is no error while it is the same file, and
// a different file there (edited by hand) is kept unless --force.
TEST(ExportCli, ReexportingTheRunsOwnXdmfIsNoError) {
  const fs::path h5 = run_of("reexport", "--set run.max_time=2e-6");
  const fs::path xdmf = h5.parent_path() / "run.xdmf";
  ASSERT_TRUE(fs::exists(xdmf));
  const std::string written = granwave::test::slurp(xdmf);
  EXPECT_EQ(run(gw() + " export " + h5.string() + " --format xdmf --quiet"), 0);
  EXPECT_EQ(granwave::test::slurp(xdmf), written);
  std::ofstream(xdmf, std::ios::app) << "<!-- a note of the user -->\n";
  EXPECT_EQ(run(gw() + " export " + h5.string() + " --format xdmf --quiet"), 2);
  EXPECT_NE(granwave::test::slurp(xdmf), written);  // kept
  EXPECT_EQ(run(gw() + " export " + h5.string() + " --format xdmf --quiet --force"), 0);
  EXPECT_EQ(granwave::test::slurp(xdmf), written);
  for (const auto& e : fs::directory_iterator(h5.parent_path()))
    EXPECT_EQ(e.path().string().find(".export"), std::string::npos) << e.path();  // no scratch file left
}

// run.h5 as h5py sees it: H5MD-like series (time and step beside each), units, shapes, integers.
TEST(RunFile, LayoutReadBackWithH5py) {
  if (run("/usr/bin/python3 -c 'import h5py'") != 0) GTEST_SKIP() << "/usr/bin/python3 has no h5py (python3-h5py)";
  const fs::path h5 =
      run_of("layout", "--set run.max_time=3e-6 --set probes.snapshot_every=20 --set probes.grain_snapshot_every=3");
  const std::string script = std::string(GRANWAVE_SOURCE_DIR) + "/tests/io/check_run_layout.py ";
  EXPECT_EQ(run("/usr/bin/python3 " + script + h5.string()), 0)
      << "see: /usr/bin/python3 " << script << h5.string();
  const File f = File::open(h5.string());
  const auto s = f.shape("/snapshots/time");
  ASSERT_EQ(s.size(), 1u);
  // Grain snapshots with every 3rd field snapshot, the first included.
  EXPECT_EQ(f.shape("/grain_snapshots/time").at(0), (s[0] + 2) / 3);
}

// A run.h5 of the layout before version 2 is refused by every reader, naming its layout and
// what to do, with exit code 2.
TEST(RunFile, EarlierLayoutIsABadInputNamingItsVersion) {
  const auto d = granwave::test::fresh_dir("io_export", "old_layout");
  const std::string old = (d / "run.h5").string();
  {
    File f = File::create(old);
    f.attr("/", "granwave_version", std::string("0.9.0"));
    f.attr("/", "scene", std::string("name = \"old\"\n"));
    f.attr("/", "status", std::string("complete"));
    f.write("/reference/x", std::vector<double>{0.0, 1e-3}, "m", "x");
    f.write("/static/ux", std::vector<double>{0.0, 0.0}, "m", "ux");
    f.write_matrix("/probes/time", {0.0, 1e-6}, 2, 1, "s", "sample times");
    f.commit();
  }
  const std::string err = (d / "err.txt").string();
  for (const std::string& cmd : {gw() + " analyze " + old + " --quiet", gw() + " render " + old,
                                 gw() + " export " + old + " --format xdmf", gw() + " export " + old + " --format xyz"}) {
    EXPECT_EQ(std::system((cmd + " > /dev/null 2> " + err).c_str()) >> 8, 2) << cmd;
    const std::string text = granwave::test::slurp(err);
    EXPECT_NE(text.find("layout version 1"), std::string::npos) << cmd << ": " << text;
    EXPECT_NE(text.find("Rerun 'granwave run'"), std::string::npos) << cmd << ": " << text;
  }
}

}  // namespace
