// Field heat map: each cell's centre has the diverging colour of its value on the caller's
// fixed symmetric range, NaN cells are grey, the time stamp is printed, bad grids throw.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "render/field_map.h"
#include "core/errors.h"

namespace granwave::render {
namespace {

CellField small_field() {
  CellField f;
  f.nx = 4;
  f.ny = 2;
  f.dx = f.dy = 1e-3;
  f.x0 = -2e-3;
  f.y0 = -1e-3;
  // Bottom row then top row.
  f.values = {-2.0, -1.0, 0.0, 0.5, 1.0, 2.0, 5.0, std::numeric_limits<double>::quiet_NaN()};
  return f;
}

TEST(FieldMap, CellsHaveTheirColoursOnTheFixedScale) {
  const CellField f = small_field();
  FieldStyle style;
  style.range = 2.0;
  FrameLayout layout;
  const Image img = draw_field(f, style, 256, 200, &layout);
  const View& v = layout.view;
  for (int iy = 0; iy < f.ny; ++iy)
    for (int ix = 0; ix < f.nx; ++ix) {
      const double x = f.x0 + (ix + 0.5) * f.dx, y = f.y0 + (iy + 0.5) * f.dy;
      const Rgb got = img.at(static_cast<int>(v.px(x)), static_cast<int>(v.py(y)));
      const double value = f.values[static_cast<std::size_t>(iy * f.nx + ix)];
      EXPECT_EQ(got, style.colormap.map_symmetric(value, 2.0)) << "cell " << ix << "," << iy;
    }
  // 5 is beyond the range: clamped to the red end, same as 2.
  EXPECT_EQ(img.at(static_cast<int>(v.px(0.5e-3)), static_cast<int>(v.py(0.5e-3))),
            style.colormap.map_symmetric(2.0, 2.0));
  EXPECT_EQ(img.at(static_cast<int>(v.px(1.5e-3)), static_cast<int>(v.py(0.5e-3))),
            Colormap::bad_value);
  // Aspect kept: the 4 × 2 mm field is twice as wide as tall.
  EXPECT_NEAR(static_cast<double>(v.rect().w) / v.rect().h, 2.0, 0.05);
}

TEST(FieldMap, TimeStampIsPrinted) {
  const CellField f = small_field();
  FieldStyle style;
  style.range = 2.0;
  FrameLayout layout;
  const Image without = draw_field(f, style, 256, 200, &layout);
  style.time = 12.5e-6;
  FrameLayout stamped_layout;
  const Image with = draw_field(f, style, 256, 200, &stamped_layout);
  ASSERT_GE(stamped_layout.header_baseline, 0);
  int ink = 0;
  for (int y = 0; y < stamped_layout.header_baseline + 4; ++y)
    for (int x = 0; x < with.width; ++x) ink += with.at(x, y).r < 128;
  EXPECT_GT(ink, 20);
  EXPECT_TRUE(with != without);
}

TEST(FieldMap, BadGridIsAnInputError) {
  CellField f = small_field();
  f.values.pop_back();
  EXPECT_THROW(draw_field(f, FieldStyle{}, 128, 128), InputError);
  f = small_field();
  f.nx = 0;
  EXPECT_THROW(draw_field(f, FieldStyle{}, 128, 128), InputError);
}

}  // namespace
}  // namespace granwave::render
