// packing.h5 keeps a frictional preparation's spring state (/contacts/ft) and gives it back to
// run: the same pairs and forces, bit for bit, after the round trip; a frictionless packing has
// none.
#include <gtest/gtest.h>

#include <filesystem>

#include "../scratch_dir.h"
#include "io/packing_io.h"
#include "sim/prepare.h"

namespace granwave {
namespace {

const auto* kScratch = test::remove_scratch_at_exit("packing_springs");

TEST(PackingSprings, RoundTripThroughPackingH5) {
  PackingSpec spec;
  spec.n_grains = 300;
  spec.seed = 5;
  spec.friction = 0.5;
  const Material glass;
  const Packing pk = prepare_packing(spec, glass);
  ASSERT_FALSE(pk.springs.empty());
  const auto dir = test::scratch_root("packing_springs");
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "packing.h5").string();
  write_packing_h5(path, pk, glass, Provenance{"t", "", 5, "test"});
  const Packing back = read_packing_h5(path);
  ASSERT_EQ(back.springs.size(), pk.springs.size());
  for (std::size_t k = 0; k < pk.springs.size(); ++k) {
    EXPECT_EQ(back.springs[k].i, pk.springs[k].i);
    EXPECT_EQ(back.springs[k].j, pk.springs[k].j);
    EXPECT_EQ(back.springs[k].ft, pk.springs[k].ft);
  }
  EXPECT_EQ(back.stats.friction, 0.5);
  EXPECT_EQ(back.stats.max_torque_residual_rel, pk.stats.max_torque_residual_rel);

  spec.friction = 0.0;
  const Packing frictionless = prepare_packing(spec, glass);
  write_packing_h5(path, frictionless, glass, Provenance{"t", "", 5, "test"});
  EXPECT_TRUE(read_packing_h5(path).springs.empty());
}

}  // namespace
}  // namespace granwave
