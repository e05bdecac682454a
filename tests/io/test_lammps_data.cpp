// LAMMPS data files (io/lammps.h): a packing read back is the same doubles, and a file granwave
// cannot take is refused with its line.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "../scratch_dir.h"
#include "io/lammps.h"
#include "core/errors.h"

namespace {

using namespace granwave;

const auto scratch_env = test::remove_scratch_at_exit("io_lammps");

/// A bidisperse square lattice with walls in the bottom and top rows, centres jittered by a random
/// fraction of a gap: positions whose doubles need all 17 digits.
io::ExportSource lattice(int nx, int ny, std::uint64_t seed) {
  io::ExportSource s;
  s.path = "lattice";
  const double r_small = 0.09e-3, r_large = 0.11e-3, a = 0.25e-3;  // [m]
  s.box.lx = nx * a;
  s.box.ly = ny * a;
  s.box.periodic_y = false;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.01 * a, 0.01 * a);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double r = (i + j) % 3 ? r_small : r_large;
      s.grains.add((i + 0.5) * a + jitter(rng), (j + 0.5) * a + jitter(rng), r, 2500.0, j == 0 || j == ny - 1);
    }
  s.material.density = 2500.0;
  return s;
}

std::string write_text(const std::string& name, const std::string& text) {
  const auto p = test::fresh_dir("io_lammps", name) / "in.data";
  std::ofstream(p) << text;
  return p.string();
}

const char* const header = "title\n\n3 atoms\n4 atom types\n0 1e-3 xlo xhi\n0 1e-3 ylo yhi\n-1 1 zlo zhi\n\n";

TEST(LammpsData, RoundTripKeepsEveryDouble) {
  const io::ExportSource s = lattice(12, 10, 7);
  const auto path = (test::fresh_dir("io_lammps", "roundtrip") / "p.data").string();
  io::write_lammps_data(path, s);
  const Packing pk = io::read_lammps_data(path, Material{});
  ASSERT_EQ(pk.grains.size(), s.grains.size());
  for (std::size_t a = 0; a < s.grains.size(); ++a) {
    // Bitwise: %.17g prints a double so that reading it back gives the same double.
    EXPECT_EQ(pk.grains.x[a], s.grains.x[a]) << a;
    EXPECT_EQ(pk.grains.y[a], s.grains.y[a]) << a;
    EXPECT_EQ(pk.grains.radius[a], s.grains.radius[a]) << a;
    EXPECT_EQ(pk.grains.is_wall[a], s.grains.is_wall[a]) << a;
    EXPECT_NEAR(pk.grains.mass[a], s.grains.mass[a], 4e-16 * s.grains.mass[a]) << a;
  }
  EXPECT_EQ(pk.box.lx, s.box.lx);
  EXPECT_EQ(pk.box.ly, s.box.ly);
  EXPECT_FALSE(pk.box.periodic_y);  // wall grains (types 3, 4) bound y
  ASSERT_TRUE(pk.material.has_value());
  EXPECT_EQ(pk.material->density, 2500.0);
}

TEST(LammpsData, VelocitiesRoundTripAndAreIgnoredUnlessAsked) {
  io::ExportSource s = lattice(8, 6, 3);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> v(0.0, 1e-3);
  for (std::size_t a = 0; a < s.grains.size(); ++a) s.grains.vx[a] = v(rng), s.grains.vy[a] = v(rng), s.grains.omega[a] = v(rng);
  const auto path = (test::fresh_dir("io_lammps", "velocities") / "v.data").string();
  io::write_lammps_data(path, s.grains, s.box, "moving lattice", true);
  EXPECT_EQ(io::read_lammps_title(path), "moving lattice");
  const Packing moving = io::read_lammps_data(path, Material{}, true);
  const Packing at_rest = io::read_lammps_data(path, Material{});
  ASSERT_EQ(moving.grains.size(), s.grains.size());
  for (std::size_t a = 0; a < s.grains.size(); ++a) {
    EXPECT_EQ(moving.grains.vx[a], s.grains.vx[a]) << a;
    EXPECT_EQ(moving.grains.vy[a], s.grains.vy[a]) << a;
    EXPECT_EQ(moving.grains.omega[a], s.grains.omega[a]) << a;
    EXPECT_EQ(at_rest.grains.vx[a], 0.0) << a;
    EXPECT_EQ(moving.grains.x[a], s.grains.x[a]) << a;
  }
  // Asked for velocities, a file without them (a packing export) is refused, naming the counts.
  const auto rest = (test::fresh_dir("io_lammps", "no_velocities") / "p.data").string();
  io::write_lammps_data(rest, s);
  EXPECT_THROW(io::read_lammps_data(rest, Material{}, true), InputError);
}

TEST(LammpsData, DumpReaderTakesTheLastSnapshot) {
  // Frames as LAMMPS writes them with `dump_modify time yes`: ITEM: TIME before ITEM: TIMESTEP.
  const auto p = write_text("dump", "ITEM: TIME\n0.5\nITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\n"
                                    "ITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\nITEM: ATOMS id fx\n1 5\n2 6\n"
                                    "ITEM: TIME\n2.25e-6\nITEM: TIMESTEP\n7\nITEM: NUMBER OF ATOMS\n2\n"
                                    "ITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\nITEM: ATOMS id fx\n2 0.125\n1 -3e-7\n");
  const io::LammpsDump d = io::read_lammps_dump(p);
  EXPECT_EQ(d.timestep, 7);
  EXPECT_EQ(d.time, 2.25e-6);
  EXPECT_EQ(d.frames, 2u);
  const io::LammpsDump first = io::read_lammps_dump(p, 0);
  EXPECT_EQ(first.timestep, 0);
  EXPECT_EQ(first.time, 0.5);
  EXPECT_EQ(first.frames, 2u);
  ASSERT_EQ(first.rows.size(), 2u);  // the rows of that frame only
  EXPECT_EQ(first.rows[1][first.column("fx")], 6.0);
  EXPECT_THROW(io::read_lammps_dump(p, 2), InputError);
  EXPECT_THROW(io::read_lammps_dump(write_text("dump_time", "ITEM: TIME\nsoon\nITEM: TIMESTEP\n1\n")), InputError);
  ASSERT_EQ(d.rows.size(), 2u);
  EXPECT_EQ(d.rows[0][d.column("id")], 2.0);
  EXPECT_EQ(d.rows[1][d.column("fx")], -3e-7);
  EXPECT_THROW(d.column("fy"), InputError);
  EXPECT_THROW(io::read_lammps_dump(write_text("dump_bad", "ITEM: TIMESTEP\n1\nITEM: ATOMS id fx\n1\n")), InputError);
}

TEST(LammpsData, TypesFollowTheSharedConvention) {
  const io::ExportSource s = lattice(6, 4, 1);
  const double split = io::lammps_radius_split(s.grains);
  for (std::size_t a = 0; a < s.grains.size(); ++a) {
    const int want = (s.grains.is_wall[a] ? 3 : 1) + (s.grains.radius[a] > 0.1e-3 ? 1 : 0);
    EXPECT_EQ(io::lammps_type(s.grains, a, split), want) << a;
  }
}

TEST(LammpsData, ShiftsTheBoxToTheOrigin) {
  const auto p = write_text("shift", std::string("title\n\n1 atoms\n-1e-3 1e-3 xlo xhi\n2e-3 4e-3 ylo yhi\n\n"
                                                 "Atoms # sphere\n\n1 1 2e-4 2500 -5e-4 3e-3 0\n"));
  const Packing pk = io::read_lammps_data(p, Material{});
  EXPECT_DOUBLE_EQ(pk.box.lx, 2e-3);
  EXPECT_DOUBLE_EQ(pk.grains.x[0], 5e-4);
  EXPECT_DOUBLE_EQ(pk.grains.y[0], 1e-3);
  EXPECT_TRUE(pk.box.periodic_y);
}

void expect_refused(const std::string& name, const std::string& text, const std::string& needle) {
  const auto p = write_text(name, text);
  try {
    io::read_lammps_data(p, Material{});
    ADD_FAILURE() << name << ": accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
}

TEST(LammpsData, RefusesWhatItCannotRead) {
  const std::string atoms = "Atoms # sphere\n\n";
  expect_refused("type", header + atoms + "1 1 2e-4 2500 1e-4 1e-4 0\n2 5 2e-4 2500 5e-4 5e-4 0\n3 1 2e-4 2500 8e-4 8e-4 0\n",
                 ":12: atom type 5");
  expect_refused("style", header + std::string("Atoms # atomic\n\n1 1 1e-4 1e-4 0\n"), "atom_style sphere");
  expect_refused("count", header + atoms + "1 1 2e-4 2500 1e-4 1e-4 0\n", "says 3 atoms");
  expect_refused("density", header + atoms + "1 1 2e-4 2500 1e-4 1e-4 0\n2 1 2e-4 2600 5e-4 5e-4 0\n3 1 2e-4 2500 8e-4 8e-4 0\n",
                 ":12: density 2600");
  expect_refused("outside", header + atoms + "1 1 2e-4 2500 1e-4 1e-4 0\n2 1 2e-4 2500 5e-4 2e-3 0\n3 1 2e-4 2500 8e-4 8e-4 0\n",
                 "outside the box");
  expect_refused("z", header + atoms + "1 1 2e-4 2500 1e-4 1e-4 0\n2 1 2e-4 2500 5e-4 5e-4 1e-5\n3 1 2e-4 2500 8e-4 8e-4 0\n",
                 "z = ");
  expect_refused("duplicate", header + atoms + "1 1 2e-4 2500 1e-4 1e-4 0\n1 1 2e-4 2500 5e-4 5e-4 0\n3 1 2e-4 2500 8e-4 8e-4 0\n",
                 "atom id 1 also on line");
  expect_refused("inside", header + atoms + "1 1 2e-4 2500 1e-4 1e-4 0\n2 1 2e-4 2500 1e-4 1.1e-4 0\n3 1 2e-4 2500 8e-4 8e-4 0\n",
                 "overlaps");
  expect_refused("noatoms", std::string("title\n\n3 atoms\n0 1e-3 xlo xhi\n0 1e-3 ylo yhi\n"), "no Atoms section");
}

}  // namespace
