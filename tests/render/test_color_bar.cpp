// Colour bar: the bar runs from lo (bottom) to hi (top) in the map's colours, ticks are nice
// and labelled, and labels and title ink to the right of the bar, not over the plot.
#include <gtest/gtest.h>

#include "render/color_bar.h"

namespace granwave::render {
namespace {

const Rgb white{255, 255, 255};

void expect_close(Rgb a, Rgb b, int tol) {
  EXPECT_NEAR(a.r, b.r, tol);
  EXPECT_NEAR(a.g, b.g, tol);
  EXPECT_NEAR(a.b, b.b, tol);
}

TEST(ColorBar, BarColoursTicksAndLabels) {
  const Colormap map = Colormap::diverging();
  const ColorBar bar(map, -2.5e-3, 2.5e-3, "\xCF\x83_{yy} response [N/m]",
                     "scale: symmetric, 99th percentile of |value|");
  EXPECT_EQ(bar.labels(), (std::vector<std::string>{"\xE2\x88\x92" "2e\xE2\x88\x92" "3", "\xE2\x88\x92" "1e\xE2\x88\x92" "3", "0",
                                                "1e\xE2\x88\x92" "3", "2e\xE2\x88\x92" "3"}));

  Image img(240, 320, white);
  Font& font = Font::shared();
  const PixelRect rect{40, 30, 16, 256};
  bar.draw(img, rect, font, 14);
  // Top row is hi (red end), bottom row lo (blue end), middle white-ish.
  expect_close(img.at(48, 30), map.map(2.5e-3, -2.5e-3, 2.5e-3), 3);
  expect_close(img.at(48, 30 + 255), map.map(-2.5e-3, -2.5e-3, 2.5e-3), 3);
  const Rgb mid = img.at(48, 30 + 128);
  EXPECT_GE(mid.r, 235);
  EXPECT_GE(mid.b, 235);
  // Nothing is drawn left of the bar's frame; labels and title ink to its right.
  int left = 0, right = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      if (img.at(x, y) == white) continue;
      if (x < rect.x - 1) ++left;
      if (x > rect.x + rect.w + 10) ++right;
    }
  EXPECT_EQ(left, 0);
  EXPECT_GT(right, 300);
  EXPECT_LE(bar.annotation_width(font, 14), img.width - rect.x - rect.w);
}

TEST(ColorBar, RejectsEmptyRange) {
  EXPECT_THROW(ColorBar(Colormap::viridis(), 1.0, 1.0, "x"), std::invalid_argument);
}

}  // namespace
}  // namespace granwave::render
