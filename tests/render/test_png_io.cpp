// PNG files: a written image reads back with its size and every byte; the same image gives
// the same file (no time chunk); writing goes through a temporary name.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "render/png_io.h"
#include "render_test_util.h"
#include "../scratch_dir.h"

namespace granwave::render {
namespace {

Image test_pattern(int w, int h) {
  Image img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t k = img.offset(x, y);
      img.rgba[k] = static_cast<std::uint8_t>(x * 7);
      img.rgba[k + 1] = static_cast<std::uint8_t>(y * 11);
      img.rgba[k + 2] = static_cast<std::uint8_t>((x * y) % 256);
      img.rgba[k + 3] = 255;
    }
  return img;
}

TEST(PngIo, RoundTripKeepsSizeAndPixels) {
  const auto dir = test::temp_dir();
  const Image img = test_pattern(37, 23);  // odd sizes catch row-stride mistakes
  const std::string path = (dir / "pattern.png").string();
  write_png(path, img);
  EXPECT_FALSE(granwave::test::has_temporary_of(path));
  const Image back = read_png(path);
  EXPECT_EQ(back.width, 37);
  EXPECT_EQ(back.height, 23);
  EXPECT_TRUE(back == img);
  std::filesystem::remove_all(dir);
}

TEST(PngIo, SameImageSameBytesAndNoTimeChunk) {
  const auto dir = test::temp_dir();
  const Image img = test_pattern(64, 40);
  write_png((dir / "a.png").string(), img);
  write_png((dir / "b.png").string(), img);
  const auto a = test::read_bytes(dir / "a.png");
  const auto b = test::read_bytes(dir / "b.png");
  ASSERT_GT(a.size(), 8u);
  EXPECT_EQ(a, b);
  const std::string bytes(a.begin(), a.end());
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
  EXPECT_EQ(bytes.find("tIME"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(PngIo, ErrorsAreReported) {
  EXPECT_THROW(read_png("/nonexistent/granwave/none.png"), std::runtime_error);
  EXPECT_THROW(write_png("/nonexistent/granwave/none.png", test_pattern(4, 4)), std::runtime_error);
  EXPECT_THROW(write_png("/tmp/granwave-empty.png", Image()), std::runtime_error);
}

}  // namespace
}  // namespace granwave::render
