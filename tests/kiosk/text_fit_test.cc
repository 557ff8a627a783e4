// SPDX-License-Identifier: MIT
// Text into boxes (firmware_app/render/text_fit.h) with a measure whose answers are known:
// every character is half the size wide, a line is 1.2 sizes high.
#include <gtest/gtest.h>

#include <string>

#include "firmware_app/render/text_fit.h"

namespace sketchmo::kiosk {
namespace {

class HalfEm final : public TextMeasure {
 public:
  float Width(const char* utf8, int size_px) override {
    int chars = 0;
    for (const char* p = utf8; *p; ++p) chars += (static_cast<unsigned char>(*p) & 0xC0u) != 0x80u;
    ++calls;
    return 0.5f * static_cast<float>(size_px * chars);
  }
  float Height(int size_px) override { return 1.2f * static_cast<float>(size_px); }
  int calls = 0;
};

TextBoxStyle Style(float size, float min_size, int lines, TextAlign align = TextAlign::kLeft) {
  TextBoxStyle s;
  s.size_px = size;
  s.min_size_px = min_size;
  s.max_lines = lines;
  s.align = align;
  return s;
}

// Every line inside the box by the same measure.
void ExpectInside(const TextList& list, HalfEm& m) {
  for (int i = 0; i < list.size(); ++i) {
    const TextItem& t = list[i];
    const float w = m.Width(t.text.data(), static_cast<int>(t.size_px));
    const float h = m.Height(static_cast<int>(t.size_px));
    const float x0 = t.align == TextAlign::kLeft ? t.x : t.align == TextAlign::kRight ? t.x - w : t.x - w / 2;
    EXPECT_GE(x0, t.box.x - 1e-3f) << t.text.data();
    EXPECT_LE(x0 + w, t.box.x + t.box.w + 1e-3f) << t.text.data();
    EXPECT_GE(t.y - h / 2, t.box.y - 1e-3f) << t.text.data();
    EXPECT_LE(t.y + h / 2, t.box.y + t.box.h + 1e-3f) << t.text.data();
  }
}

TEST(TextFit, ShortTextKeepsItsSizeOnOneCentredLine) {
  HalfEm m;
  TextList list;
  ASSERT_EQ(AddTextInBox(&list, &m, "Cartwheel", {100, 50, 200, 40}, Style(20, 10, 2, TextAlign::kCentre)), 1);
  EXPECT_STREQ(list[0].text.data(), "Cartwheel");
  EXPECT_EQ(list[0].size_px, 20);
  EXPECT_FLOAT_EQ(list[0].x, 200);
  EXPECT_FLOAT_EQ(list[0].y, 70);
  EXPECT_TRUE(list[0].fitted);
  ExpectInside(list, m);
}

TEST(TextFit, ShrinksBeforeItWraps) {
  HalfEm m;
  TextList list;
  // 20 characters: 200 px at 20, the box is 150 wide and one line high: 15 px fits.
  ASSERT_EQ(AddTextInBox(&list, &m, "aaaa bbbb cccc dddd.", {0, 0, 150, 25}, Style(20, 10, 2)), 1);
  EXPECT_EQ(list[0].size_px, 15);
  EXPECT_STREQ(list[0].text.data(), "aaaa bbbb cccc dddd.");
  ExpectInside(list, m);
}

TEST(TextFit, WrapsAtSpacesWhenShrinkingIsNotEnough) {
  HalfEm m;
  TextList list;
  // At 17 px, 8.5 px a character, 80 px hold 9 characters: "aaaa bbbb" (at 18 they do not).
  ASSERT_EQ(AddTextInBox(&list, &m, "aaaa bbbb cccc dddd", {0, 0, 80, 100}, Style(20, 16, 3)), 2);
  EXPECT_STREQ(list[0].text.data(), "aaaa bbbb");
  EXPECT_STREQ(list[1].text.data(), "cccc dddd");
  EXPECT_EQ(list[0].size_px, list[1].size_px);
  EXPECT_LT(list[0].y, list[1].y);
  ExpectInside(list, m);
}

TEST(TextFit, CutsTheLastLineWithAnEllipsisAtTheLineLimit) {
  HalfEm m;
  TextList list;
  ASSERT_EQ(AddTextInBox(&list, &m, "one two three four five six seven eight nine ten",
                         {0, 0, 80, 100}, Style(16, 16, 2)),
            2);
  EXPECT_STREQ(list[0].text.data(), "one two");
  const std::string last = list[1].text.data();
  EXPECT_EQ(last.substr(last.size() - 3), "\u2026") << last;
  ExpectInside(list, m);
}

TEST(TextFit, TheBoxHeightLimitsTheLines) {
  HalfEm m;
  TextList list;
  // 40 px high: one line of 16 px (19.2 high) or two of 16 (38.4): two; never three.
  EXPECT_EQ(AddTextInBox(&list, &m, "aaaa bbbb cccc dddd eeee", {0, 0, 80, 40}, Style(16, 16, 5)), 2);
  ExpectInside(list, m);
}

TEST(TextFit, AWordLongerThanTheBoxIsBrokenOnlyAtTheMinimum) {
  HalfEm m;
  TextList list;
  ASSERT_GE(AddTextInBox(&list, &m, "Supercalifragilistic", {0, 0, 50, 60}, Style(12, 10, 2)), 1);
  EXPECT_EQ(list[0].size_px, 10);
  ExpectInside(list, m);
}

TEST(TextFit, MultiByteCharactersAreNeverSplit) {
  HalfEm m;
  TextList list;
  AddTextInBox(&list, &m, "\u00e9\u00e9\u00e9\u00e9\u00e9\u00e9\u00e9\u00e9\u00e9\u00e9", {0, 0, 30, 12},
               Style(10, 10, 1));
  ASSERT_EQ(list.size(), 1);
  const std::string s = list[0].text.data();
  EXPECT_EQ(s, "\u00e9\u00e9\u00e9\u00e9\u00e9\u2026");  // 5 + the ellipsis = 6 x 5 px
  ExpectInside(list, m);
}

TEST(TextFit, WithoutAMeasureOneLineAtTheWantedSize) {
  TextList list;
  ASSERT_EQ(AddTextInBox(&list, nullptr, "a long line that would not fit", {0, 0, 10, 10},
                         Style(20, 10, 2, TextAlign::kRight)),
            1);
  EXPECT_FALSE(list[0].fitted);
  EXPECT_EQ(list[0].size_px, 20);
  EXPECT_FLOAT_EQ(list[0].x, 10);
  EXPECT_EQ(AddTextInBox(&list, nullptr, "", {0, 0, 10, 10}, Style(20, 10, 2)), 0);
}

}  // namespace
}  // namespace sketchmo::kiosk
