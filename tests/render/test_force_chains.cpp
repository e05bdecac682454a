// Force-chain and force-change pictures of tiny packings at 256 × 256: grain pixels have the
// disc colour, a contact's midpoint the colour the map gives its force (±2 per channel),
// stronger contacts are wider, empty space is background, periodic contacts wrap, and the
// same input gives the same PNG bytes.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "render/force_chains.h"
#include "render/png_io.h"
#include "render_test_util.h"
#include "core/errors.h"

namespace granwave::render {
namespace {

const Rgb white{255, 255, 255};

void expect_close(Rgb got, Rgb want, int tol = 2) {
  EXPECT_NEAR(got.r, want.r, tol);
  EXPECT_NEAR(got.g, want.g, tol);
  EXPECT_NEAR(got.b, want.b, tol);
}

Rgb pixel(const Image& img, const View& v, double x, double y) {
  return img.at(static_cast<int>(std::floor(v.px(x))), static_cast<int>(std::floor(v.py(y))));
}

// A 4 mm box with two grains of radius 0.5 mm side by side at mid-height.
Packing2D two_grains() {
  Packing2D p;
  p.lx = p.ly = 4e-3;
  p.x = {1.5e-3, 2.5e-3};
  p.y = {2e-3, 2e-3};
  p.radius = {0.5e-3, 0.5e-3};
  return p;
}

TEST(ForceChains, TwoGrains) {
  ChainStyle style;
  style.force_max = 4.0;
  FrameLayout layout;
  Packing2D p = two_grains();

  // Without contacts: grain centres show the disc colour, the box corner the background.
  const Image bare = draw_force_chains(p, style, 256, 256, &layout);
  const View& v = layout.view;
  ASSERT_EQ(bare.width, 256);
  ASSERT_EQ(bare.height, 256);
  EXPECT_EQ(pixel(bare, v, 1.5e-3, 2e-3), style.grain);
  EXPECT_EQ(pixel(bare, v, 2.5e-3, 2e-3), style.grain);
  EXPECT_EQ(pixel(bare, v, 0.3e-3, 0.3e-3), style.background);
  EXPECT_EQ(bare.at(2, bare.height / 2), white) << "margin";

  // One contact at 2 N: its midpoint gets viridis(2 / 4), the grains away from it stay grey.
  p.contacts = {{0, 1, 2.0}};
  const Image img = draw_force_chains(p, style, 256, 256, &layout);
  expect_close(pixel(img, layout.view, 2e-3, 2e-3), style.colormap.at(0.5));
  expect_close(pixel(img, layout.view, 1.5e-3, 2.3e-3), style.grain);
  EXPECT_EQ(pixel(img, layout.view, 0.3e-3, 3.7e-3), style.background);
}

// Rows at column x [m] whose colour is within 2 of `c`.
int run_length(const Image& img, const View& v, double x, Rgb c) {
  const int col = static_cast<int>(std::floor(v.px(x)));
  int n = 0;
  for (int y = v.rect().y; y < v.rect().y + v.rect().h; ++y) {
    const Rgb p = img.at(col, y);
    n += std::abs(p.r - c.r) <= 2 && std::abs(p.g - c.g) <= 2 && std::abs(p.b - c.b) <= 2;
  }
  return n;
}

TEST(ForceChains, ThreeGrainsWidthAndColourFollowForce) {
  // Wall grain A, then B and C in a row; A–B carries 1 N, B–C 3 N (mean 2 N).
  Packing2D p;
  p.lx = 6e-3;
  p.ly = 3e-3;
  p.x = {1e-3, 3e-3, 5e-3};
  p.y = {1.5e-3, 1.5e-3, 1.5e-3};
  p.radius = {1e-3, 1e-3, 1e-3};
  p.is_wall = {1, 0, 0};
  p.contacts = {{0, 1, 1.0}, {1, 2, 3.0}};
  ChainStyle style;
  style.force_max = 4.0;
  FrameLayout layout;
  const Image img = draw_force_chains(p, style, 256, 256, &layout);
  const View& v = layout.view;
  const Rgb weak = style.colormap.at(0.25), strong = style.colormap.at(0.75);
  expect_close(pixel(img, v, 2e-3, 1.5e-3), weak);
  expect_close(pixel(img, v, 4e-3, 1.5e-3), strong);
  expect_close(pixel(img, v, 1e-3, 2.2e-3), style.wall);
  expect_close(pixel(img, v, 5e-3, 2.2e-3), style.grain);
  // Widths ∝ fn/⟨fn⟩ = 0.5 and 1.5 (a ratio of 3), in units of width_at_mean · radius.
  const double w_mean = style.width_at_mean * 1e-3 * v.scale();
  const int w_weak = run_length(img, v, 2e-3, weak), w_strong = run_length(img, v, 4e-3, strong);
  EXPECT_NEAR(w_weak, 0.5 * w_mean, 1.5);
  EXPECT_NEAR(w_strong, 1.5 * w_mean, 1.5);
  EXPECT_GT(w_strong, 2 * w_weak);
  // The colour bar sits right of the plot and shows the map's top colour at its top.
  expect_close(img.at(layout.bar.x + layout.bar.w / 2, layout.bar.y), style.colormap.at(1.0), 3);
  EXPECT_GT(layout.bar.x, v.rect().x + v.rect().w);
}

TEST(ForceChains, PeriodicContactWrapsAcrossTheEdge) {
  Packing2D p;
  p.lx = 4e-3;
  p.ly = 2e-3;
  p.periodic_x = true;
  // 0.6 mm apart through the edge, 3.4 mm directly; grain 0 straddles the left edge.
  p.x = {0.1e-3, 3.5e-3};
  p.y = {1e-3, 1e-3};
  p.radius = {0.25e-3, 0.25e-3};
  p.contacts = {{0, 1, 1.0}};
  ChainStyle style;
  style.force_max = 1.0;
  FrameLayout layout;
  const Image img = draw_force_chains(p, style, 256, 256, &layout);
  const View& v = layout.view;
  const Rgb c = style.colormap.at(1.0);
  EXPECT_EQ(pixel(img, v, 2e-3, 1e-3), style.background) << "no segment the long way round";
  expect_close(pixel(img, v, 0.05e-3, 1e-3), c);
  expect_close(pixel(img, v, 3.8e-3, 1e-3), c);
  // Grain 0's periodic image shows at the right edge (its centre would be at 4.1 mm).
  expect_close(pixel(img, v, 3.95e-3, 1.1e-3), style.grain);
}

TEST(ForceChains, SameInputSamePngBytes) {
  const auto dir = test::temp_dir();
  Packing2D p = two_grains();
  p.contacts = {{0, 1, 2.0}};
  ChainStyle style;
  style.header = "two grains";
  write_png((dir / "a.png").string(), draw_force_chains(p, style, 200, 160));
  write_png((dir / "b.png").string(), draw_force_chains(p, style, 200, 160));
  EXPECT_EQ(test::read_bytes(dir / "a.png"), test::read_bytes(dir / "b.png"));
  std::filesystem::remove_all(dir);
}

TEST(ForceChanges, CompressionRedReliefBlue) {
  Packing2D p;
  p.lx = 6e-3;
  p.ly = 2e-3;
  p.x = {1e-3, 3e-3, 5e-3};
  p.y = {1e-3, 1e-3, 1e-3};
  p.radius = {1e-3, 1e-3, 1e-3};
  const std::vector<ContactChange> changes = {{0, 1, 2e-3}, {1, 2, -1e-3}};
  ChangeStyle style;
  style.range = 2e-3;
  style.forced_grain = 1;
  FrameLayout layout;
  const Image img = draw_force_changes(p, changes, style, 256, 256, &layout);
  const View& v = layout.view;
  expect_close(pixel(img, v, 2e-3, 1e-3), style.colormap.map_symmetric(2e-3, 2e-3));
  expect_close(pixel(img, v, 4e-3, 1e-3), style.colormap.map_symmetric(-1e-3, 2e-3));
  const Rgb compression = pixel(img, v, 2e-3, 1e-3), relief = pixel(img, v, 4e-3, 1e-3);
  EXPECT_GT(compression.r, compression.b + 50);
  EXPECT_GT(relief.b, relief.r + 50);
  // The forced grain is ringed in black just inside its rim.
  expect_close(pixel(img, v, 3e-3, 1.97e-3), Rgb{0, 0, 0}, 40);
}

TEST(ForceChains, BadInputIsAnInputError) {
  Packing2D p = two_grains();
  p.contacts = {{0, 7, 1.0}};
  EXPECT_THROW(draw_force_chains(p, ChainStyle{}, 128, 128), InputError);
  p = two_grains();
  p.radius.pop_back();
  EXPECT_THROW(draw_force_chains(p, ChainStyle{}, 128, 128), InputError);
  EXPECT_THROW(draw_force_changes(two_grains(), {{2, 0, 1.0}}, ChangeStyle{}, 128, 128),
               InputError);
}

}  // namespace
}  // namespace granwave::render
