// The run.h5 / packing.h5 readers against a synthetic file written through io/run_file.h's writer.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "render/run_reader.h"
#include "render_test_util.h"
#include "core/errors.h"
#include "synthetic_run.h"

namespace granwave::render {
namespace {

using test::SyntheticLattice;

TEST(RunReader, ReadsGridSnapshotsAndStaticField) {
  const test::TempFolder tmp;
  const auto& dir = tmp.path;
  const std::string path = (dir / "run.h5").string();
  test::write_synthetic_run(path);
  EXPECT_EQ(detect_file_kind(path), FileKind::run);
  const RunReader run(path);
  EXPECT_EQ(run.scene_name(), "synthetic");
  EXPECT_EQ(run.status(), "complete");
  ASSERT_TRUE(run.force_grain().has_value());
  EXPECT_EQ(*run.force_grain(), SyntheticLattice::forced);
  EXPECT_EQ(run.grid().nx, SyntheticLattice::nx);
  EXPECT_EQ(run.grid().ny, SyntheticLattice::ny);
  ASSERT_EQ(run.snapshot_count(), 3u);
  EXPECT_DOUBLE_EQ(run.snapshot_times()[2], 15e-6);

  // Snapshot 1 of σ_yy at cell (ix, iy) = (1, −1): row (iy − iy_min), column (ix − ix_min).
  const CellField s = run.snapshot(1, StressComponent::yy);
  ASSERT_EQ(s.values.size(), run.grid().size());
  const int ix = 1, iy = -1;
  const std::size_t at = static_cast<std::size_t>(iy - SyntheticLattice::iy_min) * SyntheticLattice::nx +
                         static_cast<std::size_t>(ix - SyntheticLattice::ix_min);
  EXPECT_DOUBLE_EQ(s.values[at], test::synthetic_sigma(ix, iy, 2e-4));
  // Cell (0, 0) is centred on the forced grain: its lower-left corner is half a cell off.
  const double l = 2.0 * SyntheticLattice::radius;
  const SyntheticLattice g;
  EXPECT_NEAR(s.x0 + (0 - SyntheticLattice::ix_min + 0.5) * l, g.x[SyntheticLattice::forced], 1e-15);
  EXPECT_NEAR(s.y0 + (0 - SyntheticLattice::iy_min + 0.5) * l, g.y[SyntheticLattice::forced], 1e-15);

  ASSERT_TRUE(run.has_static_field());
  EXPECT_DOUBLE_EQ(run.static_field(StressComponent::xx).values[at], 0.3 * test::synthetic_sigma(ix, iy, 2e-4));
  ASSERT_TRUE(run.has_force_changes());
  const auto changes = run.force_changes();
  EXPECT_EQ(changes.size(), g.ci.size());
  EXPECT_EQ(changes[0].i, static_cast<std::size_t>(g.ci[0]));
}

TEST(RunReader, TakesTheBoxOfTheRun) {
  const test::TempFolder tmp;
  const std::string path = (tmp.path / "run.h5").string();
  test::write_synthetic_run(path);
  std::string note;
  const Packing2D p = RunReader(path).reference(&note);
  EXPECT_TRUE(p.periodic_x);
  EXPECT_DOUBLE_EQ(p.lx, SyntheticLattice::lx());
  EXPECT_DOUBLE_EQ(p.ly, SyntheticLattice::ly());
  EXPECT_EQ(note, "box from /box");
}

TEST(RunReader, RefusesARunOfTheEarlierLayoutNamingItsVersion) {
  const test::TempFolder tmp;
  const std::string path = (tmp.path / "run.h5").string();
  {
    // What granwave wrote before layout 2: no layout_version, times as (T, 1).
    auto f = h5::File::create(path);
    f.attr("/", "granwave_version", std::string("0.9.0"));
    f.attr("/", "scene", std::string("name = \"old\"\n"));
    f.write("/reference/x", std::vector<double>{0.0}, "m", "x");
    f.write_matrix("/probes/time", {0.0, 1e-6}, 2, 1, "s", "sample times");
    f.commit();
  }
  try {
    RunReader r(path);
    FAIL() << "read a run.h5 of layout version 1";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("layout version 1"), std::string::npos) << what;
    EXPECT_NE(what.find("0.9.0"), std::string::npos) << what;
    EXPECT_NE(what.find("Rerun 'granwave run'"), std::string::npos) << what;
  }
}

TEST(RunReader, ReadsAPackingPicture) {
  const test::TempFolder tmp;
  const auto& dir = tmp.path;
  const std::string path = (dir / "packing.h5").string();
  test::write_synthetic_packing(path);
  EXPECT_EQ(detect_file_kind(path), FileKind::packing);
  const Packing2D p = read_packing_picture(path);
  EXPECT_EQ(p.x.size(), 30u);
  EXPECT_TRUE(p.periodic_x);
  EXPECT_DOUBLE_EQ(p.lx, SyntheticLattice::lx());
  EXPECT_EQ(p.contacts.size(), SyntheticLattice().ci.size());
}

TEST(RunReader, RejectsFilesThatAreNotGranwaveOnes) {
  const test::TempFolder tmp;
  const auto& dir = tmp.path;
  EXPECT_THROW(detect_file_kind((dir / "missing.h5").string()), InputError);
  { std::ofstream((dir / "text.h5").string()) << "not hdf5\n"; }
  EXPECT_THROW(detect_file_kind((dir / "text.h5").string()), InputError);
  {
    auto f = h5::File::create((dir / "other.h5").string());
    f.write("/something", std::vector<double>{1.0}, "1", "unrelated");
    f.commit();
  }
  try {
    detect_file_kind((dir / "other.h5").string());
    FAIL() << "an unrelated HDF5 file was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not a granwave"), std::string::npos) << e.what();
  }
}

TEST(RunReader, ParsesComponents) {
  EXPECT_EQ(parse_component("sigma_xy"), StressComponent::xy);
  EXPECT_EQ(parse_component("yy"), StressComponent::yy);
  EXPECT_THROW(parse_component("sigma_zz"), InputError);
  EXPECT_EQ(std::string(component_name(StressComponent::xx)), "sigma_xx");
}

}  // namespace
}  // namespace granwave::render
