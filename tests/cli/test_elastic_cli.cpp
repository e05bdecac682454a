// `granwave elastic` end to end: the files it writes hold the elastic field of a unit force, so
// the statics of the layer hold on them.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "../scratch_dir.h"
#include "io/elastic_file.h"

namespace granwave {
namespace {

namespace fs = std::filesystem;
const auto* kScratch = test::remove_scratch_at_exit("elastic_cli");

struct Row {
  std::vector<double> x, yy, xy;
};

// Force balance of the layer (force at depth 0, the one wall at depth H): every row between them
// carries the whole unit downward force, ∫σ_yy dx = 1 (σ·l/f [1] integrated over x in l), and no net
// shear, ∫σ_xy dx = 0. The grid spans one period (x = −W/2 … W/2, both ends), so the periodic
// trapezoid rule (the last column dropped) converges exponentially in samples per profile width;
// with the step 0.5 l a profile at depth d ≥ 2 has ≥ 4 samples across its width ~d: 1e-6 holds
// with room (the point load, the hardest case, is exact to 1e-9 there; at d = 1 to 1e-4).
// elastic.h5 holds the same numbers as elastic.csv (printed with 12 digits).
TEST(ElasticCli, EveryRowOfTheLayerCarriesTheUnitForce) {
  const fs::path d = test::fresh_dir("elastic_cli", "layer");
  for (const char* load : {"0", "0.5"}) {
    const fs::path out = d / (std::string("s") + load);
    const auto r = test::run_granwave(d, "elastic --problem layer --height 6 --width 12 --step 0.5 --load-width " +
                                            std::string(load) + " --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.err;
    std::ifstream in(out / "elastic.csv");
    std::string line;
    std::map<double, Row> rows;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#' || line[0] == 'x') continue;
      std::istringstream s(line);
      double v[5];
      char comma;
      s >> v[0] >> comma >> v[1] >> comma >> v[2] >> comma >> v[3] >> comma >> v[4];
      ASSERT_TRUE(s) << line;
      rows[v[1]].x.push_back(v[0]);
      rows[v[1]].yy.push_back(v[3]);
      rows[v[1]].xy.push_back(v[4]);
    }
    ASSERT_EQ(rows.size(), 6u);  // depths 1 … H
    const io::ElasticField f = io::read_elastic((out / "elastic.h5").string());
    const auto& h5_yy = f.sigma_yy;
    const auto& depth = f.depth;
    ASSERT_EQ(depth.size(), rows.size());
    std::size_t k = 0;
    for (const auto& [depth_l, row] : rows) {
      ASSERT_EQ(row.x.size(), 25u);  // 12 l / 0.5 l + 1
      double fy = 0, fxy = 0;
      for (std::size_t j = 0; j + 1 < row.x.size(); ++j) {
        fy += row.yy[j] * 0.5;
        fxy += row.xy[j] * 0.5;
      }
      const double tol = depth_l >= 2 ? 1e-6 : 1e-3;
      EXPECT_NEAR(fy, 1.0, tol) << "load width " << load << ", depth " << depth_l;
      EXPECT_NEAR(fxy, 0.0, tol) << "load width " << load << ", depth " << depth_l;
      for (std::size_t j = 0; j < row.x.size(); ++j, ++k)
        EXPECT_NEAR(h5_yy[k], row.yy[j], 1e-11 * std::abs(row.yy[j]) + 1e-300) << depth_l << " " << row.x[j];
    }
  }
}

}  // namespace
}  // namespace granwave
