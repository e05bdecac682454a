// The CSV packing form (io/packing_io.h): what `granwave prepare --csv` writes, `prepare --from`
// and `run` read back. Bad CSV files are refused in tests/cli/test_bad_input_cli.cpp; here the
// round trip and the optional wall column.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "../scratch_dir.h"
#include "io/packing_io.h"
#include "core/errors.h"

namespace granwave {
namespace {

namespace fs = std::filesystem;
const auto* kScratch = test::remove_scratch_at_exit("packing_csv");
constexpr double kPi = 3.14159265358979323846;

// Four grains (two of them frozen walls) in a 2 mm x 1 mm box, at coordinates that are not short
// decimals, so a format with fewer than 17 significant digits would not give them back.
Packing four_grains() {
  Packing pk;
  pk.box.lx = 2e-3;
  pk.box.ly = 1e-3;
  pk.box.periodic_y = false;
  const double rho = 2500;  // [kg/m³]
  pk.grains.add(0.1e-3 / 3.0, 0.1e-3, 0.1e-3, rho, true);
  pk.grains.add(1.0e-3 + 1e-3 / 7.0, 0.1e-3, 0.09e-3, rho, true);
  pk.grains.add(std::sqrt(2.0) * 1e-4, 0.5e-3, 0.11e-3, rho, false);
  pk.grains.add(1.5e-3, std::acos(-1.0) * 1e-4 + 0.4e-3, 0.1e-3 * (1 + 1e-15), rho, false);
  return pk;
}

// Positions and radii come back bit for bit (%.17g round-trips every double), walls as written,
// the box from the first line; masses from the density given to the reader, m = 4/3 π R³ ρ
// (grains.h), to round-off.
TEST(PackingCsv, RoundTripIsBitIdenticalAndKeepsTheWalls) {
  const fs::path d = test::fresh_dir("packing_csv", "roundtrip");
  const Packing pk = four_grains();
  write_packing_csv((d / "p.csv").string(), pk);
  EXPECT_FALSE(granwave::test::has_temporary_of((d / "p.csv").string()));
  const double rho = 1000;  // another density than the writer's: masses follow the reader's
  const Packing back = read_packing_csv((d / "p.csv").string(), rho);
  ASSERT_EQ(back.grains.size(), pk.grains.size());
  EXPECT_EQ(back.box.lx, pk.box.lx);
  EXPECT_EQ(back.box.ly, pk.box.ly);
  EXPECT_FALSE(back.box.periodic_y);  // walls present: bounded in y
  for (std::size_t a = 0; a < pk.grains.size(); ++a) {
    EXPECT_EQ(back.grains.x[a], pk.grains.x[a]) << a;
    EXPECT_EQ(back.grains.y[a], pk.grains.y[a]) << a;
    EXPECT_EQ(back.grains.radius[a], pk.grains.radius[a]) << a;
    EXPECT_EQ(back.grains.is_wall[a], pk.grains.is_wall[a]) << a;
    const double r = pk.grains.radius[a];
    EXPECT_NEAR(back.grains.mass[a], 4.0 / 3.0 * kPi * r * r * r * rho, 1e-12 * back.grains.mass[a]) << a;
  }
  EXPECT_FALSE(back.material.has_value());  // a CSV stores no material
}

// Without the is_wall column every grain is mobile and the box is periodic in y; comment and
// blank lines are skipped, and a CRLF header is accepted.
TEST(PackingCsv, WithoutTheWallColumnAllGrainsAreMobileAndTheBoxPeriodic) {
  const fs::path d = test::fresh_dir("packing_csv", "nowall");
  {
    std::ofstream out(d / "p.csv");
    out << "# box Lx=1e-3 Ly=1e-3 from another tool\nx,y,radius\r\n0.2e-3,0.2e-3,0.1e-3\n\n"
        << "# a comment\n0.7e-3,0.7e-3,0.1e-3\n";
  }
  const Packing back = read_packing_csv((d / "p.csv").string(), 2500);
  ASSERT_EQ(back.grains.size(), 2u);
  EXPECT_TRUE(back.box.periodic_y);
  EXPECT_EQ(back.grains.is_wall[0], 0);
  EXPECT_EQ(back.grains.is_wall[1], 0);
  EXPECT_EQ(back.grains.x[1], 0.7e-3);
}

// read_packing picks the reader by the extension; another one is refused naming the file.
TEST(PackingCsv, ReadPackingDispatchesOnTheExtension) {
  const fs::path d = test::fresh_dir("packing_csv", "dispatch");
  write_packing_csv((d / "p.csv").string(), four_grains());
  EXPECT_EQ(read_packing((d / "p.csv").string(), 2500).grains.size(), 4u);
  fs::copy_file(d / "p.csv", d / "p.txt");
  try {
    read_packing((d / "p.txt").string(), 2500);
    ADD_FAILURE() << "a .txt packing was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("p.txt"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace granwave
