// The wave field binner (probes/wave_field.h) on grains placed by hand: each grain in the cell of
// its reference centre (the seam of the periodic x included), walls, excluded grains and grains
// outside the bands left out, each cell the mean of its grains, an empty cell 0.
#include "probes/wave_field.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace granwave::probes {
namespace {

// L_x = 1 m in 4 bins of 0.25 m centred on x0 = 0.1 m; bands of 0.2 m centred on y0 = 0.5 m,
// iy = −1 … 1 (y from 0.3 to 0.9 m).
WaveGrid grid() { return {0.1, 0.5, 1.0, 0.2, 4, -1, 3}; }

TEST(WaveField, EachGrainIsInTheCellOfItsCentre) {
  Grains g;
  g.add(0.1, 0.5, 0.01, 1.0);          // 0: bin 0, band 0 (iy 0)
  g.add(0.2, 0.55, 0.01, 1.0);         // 1: bin 0 (x − x0 = 0.1 < 0.125), band 0
  g.add(0.98, 0.5, 0.01, 1.0);         // 2: x − x0 = 0.88 ≡ −0.12: bin 0 across the seam
  g.add(0.5, 0.32, 0.01, 1.0);         // 3: x − x0 = 0.4: bin 2 (0.375 … 0.625), band −1
  g.add(0.8, 0.75, 0.01, 1.0);         // 4: x − x0 = 0.7 ≡ −0.3: bin 3, band 1
  g.add(0.1, 0.5, 0.01, 1.0, true);    // 5: a wall grain
  g.add(0.1, 0.5, 0.01, 1.0);          // 6: excluded (a rattler)
  g.add(0.1, 0.1, 0.01, 1.0);          // 7: below the lowest band
  std::vector<std::uint8_t> excluded(g.size(), 0);
  excluded[6] = 1;
  const WaveFieldBinner b(g, grid(), excluded);
  // cells (iy − iy_min)·nx + ix
  std::vector<int> want(12, 0);
  want[1 * 4 + 0] = 3;
  want[0 * 4 + 2] = 1;
  want[2 * 4 + 3] = 1;
  EXPECT_EQ(b.counts(), want);
  ASSERT_EQ(b.values(), 48u);

  std::vector<double> ux(g.size()), uy(g.size()), vx(g.size()), vy(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) {
    ux[i] = 1.0 + i;
    uy[i] = -2.0 * i;
    vx[i] = 10.0 * i;
    vy[i] = 0.5;
  }
  std::vector<double> out;
  b.bin(ux, uy, vx, vy, out);
  ASSERT_EQ(out.size(), 48u);
  const double* c = &out[4 * 4];  // band 0, bin 0: grains 0, 1, 2
  EXPECT_DOUBLE_EQ(c[wave_ux], (1.0 + 2.0 + 3.0) / 3);
  EXPECT_DOUBLE_EQ(c[wave_uy], (0.0 - 2.0 - 4.0) / 3);
  EXPECT_DOUBLE_EQ(c[wave_vx], (0.0 + 10.0 + 20.0) / 3);
  EXPECT_DOUBLE_EQ(c[wave_vy], 0.5);
  EXPECT_EQ(out[4 * 2 + wave_ux], 4.0);   // grain 3 alone
  EXPECT_EQ(out[4 * 11 + wave_vx], 40.0);  // grain 4 alone
  EXPECT_EQ(out[4 * 5 + wave_vy], 0.0);    // an empty cell
}

TEST(WaveField, AnEmptyGridIsRefusedAndTheDefaultBinsAreAboutOneGrainWide) {
  Grains g;
  for (int i = 0; i < 10; ++i) g.add(0.1 * i, 0.5, 0.05, 1.0);  // diameter 0.1 m
  g.add(0.0, 0.0, 1.0, 1.0, true);                                // a wall grain does not count
  WaveGrid empty = grid();
  empty.nx = 0;
  EXPECT_THROW(WaveFieldBinner(g, empty), std::invalid_argument);
  EXPECT_EQ(default_wave_bins(g, 1.0), 10);
  EXPECT_EQ(default_wave_bins(g, 0.1), 4);  // at least 4
}

}  // namespace
}  // namespace granwave::probes
