// The marks of a picture (render/marks.h) and the field map's mask and underlay: each mark is
// found where the world puts it — the arrow at the loaded grain, the outline on the probe cell's
// edge, axis ticks at the world positions of their values, a scale bar as long as it says — wall
// rows are the mask colour and do not set the colour scale, the front is the farthest cell over
// the level.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "render/field_map.h"
#include "render/force_chains.h"
#include "render/marks.h"
#include "render/ticks.h"
#include "core/errors.h"

namespace granwave::render {
namespace {

// 6 × 6 cells of 1 mm centred on the origin: cell (ix, iy) covers [ix−3, ix−2] × [iy−3, iy−2] mm.
CellField grid6(double value = 0.0) {
  CellField f;
  f.nx = f.ny = 6;
  f.dx = f.dy = 1e-3;
  f.x0 = f.y0 = -3e-3;
  f.values.assign(36, value);
  return f;
}

Rgb at_world(const Image& img, const View& v, double x, double y) {
  return img.at(static_cast<int>(std::floor(v.px(x))), static_cast<int>(std::floor(v.py(y))));
}

TEST(FieldMask, WallRowsAreTheMaskColourAndDoNotSetTheScale) {
  CellField f = grid6();
  f.masked.assign(36, 0);
  for (int ix = 0; ix < 6; ++ix) {
    f.values[static_cast<std::size_t>(ix)] = 1e3;        // bottom row: a wall, drawn as if huge
    f.values[static_cast<std::size_t>(30 + ix)] = -1e3;  // top row: the other wall
    f.masked[static_cast<std::size_t>(ix)] = f.masked[static_cast<std::size_t>(30 + ix)] = 1;
  }
  f.values[14] = 2.0;  // the largest measured |value|
  f.values[15] = -1.0;
  FieldStyle style;
  style.percentile = 100.0;  // the scale is the largest measured |value|: 2
  FrameLayout layout;
  const Image img = draw_field(f, style, 300, 300, &layout);
  for (int ix = 0; ix < 6; ++ix) {
    EXPECT_EQ(at_world(img, layout.view, (ix - 2.5) * 1e-3, -2.5e-3), mask_colour) << "bottom wall cell " << ix;
    EXPECT_EQ(at_world(img, layout.view, (ix - 2.5) * 1e-3, 2.5e-3), mask_colour) << "top wall cell " << ix;
  }
  // Cell 14 = (2, 2) is at the top of the scale, cell 15 at half of its blue side: had the walls
  // counted, the scale would be ±1000 and both would be nearly white.
  EXPECT_EQ(at_world(img, layout.view, -0.5e-3, -0.5e-3), style.colormap.map_symmetric(2.0, 2.0));
  EXPECT_EQ(at_world(img, layout.view, 0.5e-3, -0.5e-3), style.colormap.map_symmetric(-1.0, 2.0));
}

TEST(FieldMask, MaskOfTheWrongSizeIsAnInputError) {
  CellField f = grid6();
  f.masked.assign(5, 1);
  EXPECT_THROW(draw_field(f, FieldStyle{}, 200, 200), InputError);
}

TEST(Marks, ForceArrowPointsAtTheLoadedGrain) {
  const CellField f = grid6();
  FieldStyle style;
  style.range = 1.0;
  const Image bare = draw_field(f, style, 300, 300);
  // The loaded grain at (0.5, 1.2) mm, pushed straight down.
  style.marks.force = ForceArrow{0.5e-3, 1.2e-3, 0.0, -1e-7, ""};
  FrameLayout layout;
  const Image img = draw_field(f, style, 300, 300, &layout);
  const View& v = layout.view;
  const ArrowPixels p = arrow_pixels(v, *style.marks.force, layout.font_px);
  EXPECT_DOUBLE_EQ(p.tip_x, v.px(0.5e-3));
  EXPECT_DOUBLE_EQ(p.tip_y, v.py(1.2e-3));
  EXPECT_NEAR(p.tail_x, p.tip_x, 1e-9);
  EXPECT_LT(p.tail_y, p.tip_y);  // a downward force: the arrow comes from above
  // Ink just above the grain's centre (in the head) and along the shaft; white there without it.
  for (double along : {0.1, 0.5, 0.9}) {
    const int x = static_cast<int>(std::floor(p.tip_x));
    const int y = static_cast<int>(std::floor(p.tip_y + along * (p.tail_y - p.tip_y))) + (along < 0.5 ? -1 : 0);
    EXPECT_EQ(img.at(x, y), style.marks.ink) << "at " << along << " of the arrow";
    EXPECT_EQ(bare.at(x, y), style.colormap.map_symmetric(0.0, 1.0)) << "at " << along << " without the arrow";
  }
  // Nothing below the grain: the tip ends at the centre.
  EXPECT_EQ(img.at(static_cast<int>(std::floor(p.tip_x)), static_cast<int>(std::floor(p.tip_y)) + 4),
            bare.at(static_cast<int>(std::floor(p.tip_x)), static_cast<int>(std::floor(p.tip_y)) + 4));
}

TEST(Marks, ProbeCellIsOutlinedOnItsEdges) {
  const CellField f = grid6();
  FieldStyle style;
  style.range = 1.0;
  const WorldRect cell{1e-3, -2e-3, 2e-3, -1e-3};
  style.marks.cells.push_back(cell);
  FrameLayout layout;
  const Image img = draw_field(f, style, 300, 300, &layout);
  const View& v = layout.view;
  const double mx = 0.5 * (cell.x0 + cell.x1), my = 0.5 * (cell.y0 + cell.y1);
  EXPECT_EQ(img.at(static_cast<int>(std::lround(v.px(cell.x0))), static_cast<int>(v.py(my))), cell_outline);
  EXPECT_EQ(img.at(static_cast<int>(std::lround(v.px(cell.x1))) - 1, static_cast<int>(v.py(my))), cell_outline);
  EXPECT_EQ(img.at(static_cast<int>(v.px(mx)), static_cast<int>(std::lround(v.py(cell.y1)))), cell_outline);
  EXPECT_EQ(img.at(static_cast<int>(v.px(mx)), static_cast<int>(std::lround(v.py(cell.y0))) - 1), cell_outline);
  EXPECT_EQ(at_world(img, v, mx, my), style.colormap.map_symmetric(0.0, 1.0)) << "the inside stays the field";
}

TEST(Marks, AxisTicksSitAtTheWorldPositionsOfTheirValues) {
  const CellField f = grid6();
  FieldStyle style;
  style.range = 1.0;
  FrameLayout plain;
  draw_field(f, style, 400, 400, &plain);
  // Millimetres from (1, −1) mm: x runs from −4 to 2, y from −2 to 4.
  style.marks.axes = AxisScale{1e-3, -1e-3, 1e-3, "mm"};
  FrameLayout layout;
  const Image img = draw_field(f, style, 400, 400, &layout);
  const View& v = layout.view;
  EXPECT_GT(v.rect().x, plain.view.rect().x) << "no room made for the y labels";
  const auto tx = style.marks.axes->ticks_x(v.world());
  ASSERT_GE(tx.size(), 3u);
  EXPECT_DOUBLE_EQ(tx.front(), -4.0);
  EXPECT_DOUBLE_EQ(tx.back(), 2.0);
  const Rgb frame{90, 90, 90};
  const int below = v.rect().y + v.rect().h + 2;
  for (double t : tx) {
    const int x = std::clamp(static_cast<int>(std::floor(v.px(1e-3 + t * 1e-3))), v.rect().x, v.rect().x + v.rect().w - 1);
    EXPECT_EQ(img.at(x, below), frame) << "x tick " << t;
  }
  // Halfway between two ticks there is no tick mark.
  const int mid = static_cast<int>(std::floor(v.px(1e-3 + 0.5 * (tx[0] + tx[1]) * 1e-3)));
  EXPECT_EQ(img.at(mid, below), style.background);
  const auto ty = style.marks.axes->ticks_y(v.world());
  for (double t : ty) {
    const int y = std::clamp(static_cast<int>(std::floor(v.py(-1e-3 + t * 1e-3))), v.rect().y, v.rect().y + v.rect().h - 1);
    EXPECT_EQ(img.at(v.rect().x - 3, y), frame) << "y tick " << t;
  }
  EXPECT_EQ(with_minus_sign("-2.5"), "\xE2\x88\x92" "2.5");
  EXPECT_EQ(with_minus_sign("1e-3"), "1e\xE2\x88\x92" "3");
}

TEST(Marks, ScaleBarIsAsLongAsItsRoundLength) {
  const CellField f = grid6();
  FieldStyle style;
  style.range = 1.0;
  style.marks.axes = AxisScale{0.0, 0.0, 1e-3, "mm"};
  style.marks.scale_bar = true;
  FrameLayout layout;
  const Image img = draw_field(f, style, 400, 400, &layout);
  const View& v = layout.view;
  // A fifth of the 6 mm width is 1.2 mm: the bar is 1 mm. Find the longest black run in the plot's
  // lower quarter.
  int longest = 0;
  for (int y = v.rect().y + 3 * v.rect().h / 4; y < v.rect().y + v.rect().h; ++y) {
    int run = 0;
    for (int x = v.rect().x; x < v.rect().x + v.rect().w; ++x) {
      run = img.at(x, y) == Rgb{0, 0, 0} ? run + 1 : 0;
      longest = std::max(longest, run);
    }
  }
  EXPECT_NEAR(longest, 1e-3 * v.scale(), 1.0);
}

TEST(FieldMap, UnderlayShowsThroughTheFieldButNotThroughTheMarks) {
  const CellField f = grid6();
  FieldStyle style;
  style.range = 1.0;
  style.marks.force = ForceArrow{0.0, 0.0, 0.0, -1.0, ""};
  FrameLayout layout;
  const Image alone = draw_field(f, style, 300, 300, &layout);
  Packing2D p;
  p.x = {-1.5e-3};
  p.y = {-1.5e-3};
  p.radius = {1e-3};
  style.underlay = &p;
  const Image over = draw_field(f, style, 300, 300);
  const View& v = layout.view;
  // Inside the grain: the field (white at 0) laid over the light grain is darker than white.
  const Rgb inside = at_world(over, v, -1.5e-3, -1.5e-3), field = at_world(alone, v, -1.5e-3, -1.5e-3);
  EXPECT_EQ(field, style.colormap.map_symmetric(0.0, 1.0));
  EXPECT_LT(inside.r, field.r);
  EXPECT_LT(inside.g, field.g);
  // Away from the grain the field is laid over the white background: a·field + (1 − a)·255.
  const Rgb bg = at_world(over, v, 2.5e-3, 2.5e-3), f0 = at_world(alone, v, 2.5e-3, 2.5e-3);
  EXPECT_EQ(bg.r, static_cast<int>(std::lround(style.opacity * f0.r + (1 - style.opacity) * 255)));
  // The arrow is as opaque as without the underlay.
  const ArrowPixels a = arrow_pixels(v, *style.marks.force, layout.font_px);
  const int ax = static_cast<int>(std::floor(a.tip_x)), ay = static_cast<int>(std::floor(0.5 * (a.tip_y + a.tail_y)));
  EXPECT_EQ(over.at(ax, ay), style.marks.ink);
}

TEST(Front, IsTheFarthestMeasuredCellAtTheLevel) {
  CellField f = grid6();
  // Cells (3, 3) and (5, 3) reach the level; (0, 0) would be farther but is masked.
  f.values[3 * 6 + 3] = 0.5;
  f.values[3 * 6 + 5] = -0.2;
  f.values[0] = 9.0;
  f.masked.assign(36, 0);
  f.masked[0] = 1;
  const auto r = front_radius(f, 0.0, 0.0, 0.2);
  ASSERT_TRUE(r.has_value());
  EXPECT_NEAR(*r, std::hypot(2.5e-3, 0.5e-3), 1e-15);  // centre of cell (5, 3)
  EXPECT_FALSE(front_radius(f, 0.0, 0.0, 10.0).has_value());
}

}  // namespace
}  // namespace granwave::render
