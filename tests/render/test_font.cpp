// Text with FreeType: ink falls inside the measured box and nowhere else (horizontal and
// turned), widths grow with the string, UTF-8 decodes, and missing glyphs fall back.
#include <gtest/gtest.h>

#include "render/font.h"

namespace granwave::render {
namespace {

const Rgb white{255, 255, 255};

struct InkCount {
  int inside = 0, outside = 0, dark_inside = 0;
};

InkCount count_ink(const Image& img, int x0, int y0, int x1, int y1) {
  InkCount n;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const Rgb c = img.at(x, y);
      if (c == white) continue;
      const bool in = x >= x0 && x < x1 && y >= y0 && y < y1;
      (in ? n.inside : n.outside)++;
      if (in && c.r < 100) n.dark_inside++;
    }
  return n;
}

TEST(Font, InkStaysInsideTheMeasuredBox) {
  Font& font = Font::shared();
  const std::string text =
      "Hgjy, \xCF\x83_{yy} [N/m] \xC3\x97 10^{\xE2\x88\x92"
      "3} \xCE\xBC\xC2\xB7";
  const int px = 24, x = 30, baseline = 60;
  const TextBox box = font.measure(text, px);
  EXPECT_GT(box.advance, 10 * px / 2);
  Image img(box.width() + 80, 120, white);
  const TextBox drawn = font.draw(img, text, x, baseline, px, Rgb{0, 0, 0});
  EXPECT_EQ(drawn.left, x + box.left);
  EXPECT_EQ(drawn.top, baseline + box.top);
  const InkCount n = count_ink(img, drawn.left, drawn.top, drawn.right, drawn.bottom);
  EXPECT_GT(n.dark_inside, 200);
  EXPECT_EQ(n.outside, 0);
  EXPECT_LE(box.top, -font.ascent(px) + 0);
  EXPECT_GE(box.bottom, font.descent(px));
}

TEST(Font, AlignmentAndVerticalText) {
  Font& font = Font::shared();
  const std::string text = "Ticks 123";
  const int px = 16;
  const TextBox box = font.measure(text, px);
  Image img(200, 200, white);
  const TextBox centred = font.draw(img, text, 100, 40, px, Rgb{0, 0, 0}, Align::center);
  EXPECT_EQ(centred.left, 100 - box.advance / 2 + box.left);
  const TextBox right = font.draw(img, text, 190, 80, px, Rgb{0, 0, 0}, Align::right);
  EXPECT_EQ(right.left, 190 - box.advance + box.left);

  // Turned text reading upwards from (x = 50, y = 180): the box rotates with it.
  Image turned(200, 200, white);
  font.draw_vertical(turned, text, 50, 180, px, Rgb{0, 0, 0});
  const InkCount n =
      count_ink(turned, 50 + box.top, 180 - box.right, 50 + box.bottom, 180 - box.left);
  EXPECT_GT(n.dark_inside, 50);
  EXPECT_EQ(n.outside, 0);
}

TEST(Font, WidthGrowsWithTextAndSize) {
  Font& font = Font::shared();
  EXPECT_LT(font.measure("12", 14).advance, font.measure("12345", 14).advance);
  EXPECT_LT(font.measure("12345", 14).advance, font.measure("12345", 28).advance);
  EXPECT_EQ(font.measure("", 14).advance, 0);
  // A subscript is set smaller than the same letters inline.
  EXPECT_LT(font.measure("a_{yy}", 20).advance, font.measure("ayy", 20).advance);
  // Without braces "_" is an ordinary character.
  EXPECT_GT(font.measure("a_b", 20).advance, font.measure("ab", 20).advance);
}

TEST(Font, Utf8DecodingAndFallback) {
  const std::u32string d =
      decode_utf8("\xCF\x83\xCE\xBC\xC2\xB7\xE2\x81\xBB\xC2\xB2\xC2\xB3\xC3\x97\xE2\x88\x92");
  EXPECT_EQ(d, U"\u03C3\u03BC\u00B7\u207B\u00B2\u00B3\u00D7\u2212");
  EXPECT_EQ(decode_utf8("a\xFF"
                        "b"),
            U"a\uFFFD"
            "b");
  EXPECT_EQ(decode_utf8("\xE2\x88"), U"\uFFFD\uFFFD");  // truncated sequence
  // A character the face lacks (a CJK ideograph) is drawn as "?".
  Font& font = Font::shared();
  EXPECT_EQ(font.measure("\xE4\xB8\xAD", 18).advance, font.measure("?", 18).advance);
  EXPECT_THROW(Font("/nonexistent/font.ttf"), std::runtime_error);
}

// Every symbol the pictures' labels use has a glyph of its own in the default face (a missing one
// would be drawn as "?"): µs, σ, δ, ⟨f⟩, −, ·, ±, ∝, ≥.
TEST(Font, TheLabelsSymbolsHaveGlyphs) {
  Font& font = Font::shared();
  const int px = 24;
  Image question(40, 40);
  font.draw(question, "?", 8, 30, px, Rgb{0, 0, 0});
  for (const char* symbol : {"\xC2\xB5", "\xCF\x83", "\xCE\xB4", "\xE2\x9F\xA8", "\xE2\x9F\xA9", "\xE2\x88\x92",
                             "\xC2\xB7", "\xC2\xB1", "\xE2\x88\x9D", "\xE2\x89\xA5"}) {
    Image drawn(40, 40);
    font.draw(drawn, symbol, 8, 30, px, Rgb{0, 0, 0});
    EXPECT_NE(drawn, question) << "no glyph for " << symbol;
    EXPECT_NE(drawn, Image(40, 40)) << "nothing drawn for " << symbol;
  }
}

}  // namespace
}  // namespace granwave::render
