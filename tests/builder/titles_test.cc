// SPDX-License-Identifier: MIT
// The curated titles table (tools/builder/TITLES.md) and the titles made from descriptions
// when a bundle has none (core/bundle/FORMAT.md, "Titles").
#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "core/bundle/bundle.h"
#include "tools/builder/titles.h"

namespace fs = std::filesystem;

namespace sketchmo::builder {
namespace {

const std::string kAssets = std::string(SKETCHMO_SOURCE_DIR) + "/assets/cmu";

TEST(TitlesTable, TheShippedTableNamesEveryShippedMotionOnce) {
  const Result<std::vector<CuratedTitle>> table = ReadTitlesTable(kAssets + "/titles.tsv");
  ASSERT_TRUE(table.ok()) << table.error;
  const std::vector<CuratedTitle>& rows = *table.value;
  std::set<std::string> shipped;  // from the file names, independently of the table
  for (const char* sub : {"/amc", "/bvh"})
    for (const auto& e : fs::directory_iterator(kAssets + sub)) {
      const std::string name = e.path().filename().string();
      shipped.insert(name.substr(0, name.find('.')));
    }
  std::set<std::string> titled;
  for (const CuratedTitle& t : rows) {
    titled.insert(t.motion);
    EXPECT_FALSE(t.title.empty()) << t.motion;
    EXPECT_LE(t.title.size(), 24u) << t.motion << ": TITLES.md asks for short titles";
    EXPECT_EQ(t.title.find('_'), std::string::npos) << t.motion << " looks like an id";
  }
  EXPECT_EQ(rows.size(), 82u);
  EXPECT_EQ(titled, shipped);
}

std::string ParseError(const std::string& text) {
  const Result<std::vector<CuratedTitle>> table = ParseTitlesTable(text, "t.tsv");
  EXPECT_FALSE(table.ok()) << text;
  return table.error;
}

TEST(TitlesTable, ParsesRowsCommentsAndBlankLines) {
  const Result<std::vector<CuratedTitle>> table =
      ParseTitlesTable("# sketchmo-titles 1\r\n# note\n\nmotion\ttitle\tsubtitle\n"
                       "49_07\tCartwheel\thands down, legs over\r\n# later\n"
                       "87_03\tBackflip\t\n",
                       "t.tsv");
  ASSERT_TRUE(table.ok()) << table.error;
  const std::vector<CuratedTitle>& rows = *table.value;
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].motion, "49_07");
  EXPECT_EQ(rows[0].title, "Cartwheel");
  EXPECT_EQ(rows[0].subtitle, "hands down, legs over");
  EXPECT_EQ(rows[0].line, 5);
  EXPECT_EQ(rows[1].subtitle, "");
}

TEST(TitlesTable, RefusalsNameTheLineAndTheField) {
  const std::string head = "# sketchmo-titles 1\nmotion\ttitle\tsubtitle\n";
  EXPECT_EQ(ParseError("# sketchmo-titles 2\n").rfind("t.tsv:1: first line must be '# sketchmo-titles 1'", 0), 0u);
  EXPECT_EQ(ParseError("").rfind("t.tsv:0: empty file", 0), 0u);
  EXPECT_EQ(ParseError("# sketchmo-titles 1\nid\tname\n").rfind("t.tsv:2: column header", 0), 0u);
  EXPECT_EQ(ParseError("# sketchmo-titles 1\n").rfind("t.tsv:1: no column header", 0), 0u);
  EXPECT_EQ(ParseError(head + "49_07\tCartwheel\n").rfind("t.tsv:3: expected 3 tab-separated", 0), 0u);
  EXPECT_EQ(ParseError(head + "49-07\tCartwheel\tx\n").rfind("t.tsv:3: motion '49-07' is not an id", 0), 0u);
  EXPECT_EQ(ParseError(head + "49_07\ta\tb\n49_07\tc\td\n").rfind("t.tsv:4: motion 49_07 is listed twice", 0), 0u);
  EXPECT_EQ(ParseError(head + "49_07\t\tb\n").rfind("t.tsv:3: title of 49_07 is empty", 0), 0u);
  EXPECT_EQ(ParseError(head + "49_07\t" + std::string(49, 'a') + "\tb\n")
                .rfind("t.tsv:3: title of 49_07: 49 bytes, more than 48", 0), 0u);
  EXPECT_EQ(ParseError(head + "49_07\ta\t" + std::string(97, 'b') + "\n")
                .rfind("t.tsv:3: subtitle of 49_07: 97 bytes, more than 96", 0), 0u);
  EXPECT_EQ(ParseError(head + "49_07\tCart\xff\tb\n").rfind("t.tsv:3: title of 49_07: not UTF-8 at byte 4", 0), 0u);
  EXPECT_EQ(ParseError(head + "49_07\ta\tb\x01\n").rfind("t.tsv:3: subtitle of 49_07: control character at byte 1", 0), 0u);
}

TEST(TitlesTable, MissingFileIsNamed) {
  const Result<std::vector<CuratedTitle>> table = ReadTitlesTable("no/such/titles.tsv");
  EXPECT_FALSE(table.ok());
  EXPECT_NE(table.error.find("no/such/titles.tsv"), std::string::npos) << table.error;
}

TEST(FallbackTitle, FirstClauseCapitalisedTheRestAsSubtitle) {
  MotionTitle t = FallbackTitle("dance - cartwheel-like start, pirouettes, jete", "05_06");
  EXPECT_EQ(t.title, "Dance");
  EXPECT_EQ(t.subtitle, "cartwheel-like start, pirouettes, jete");
  t = FallbackTitle("jump up and down, hop on one foot", "49_02");
  EXPECT_EQ(t.title, "Jump up and down");
  EXPECT_EQ(t.subtitle, "hop on one foot");
  t = FallbackTitle("run/jog", "02_03");
  EXPECT_EQ(t.title, "Run/jog");
  EXPECT_EQ(t.subtitle, "");
  t = FallbackTitle("ZombieWalk", "104_41");
  EXPECT_EQ(t.title, "Zombie Walk");
  t = FallbackTitle("charleston_side_by_side_female", "93_04");
  EXPECT_EQ(t.title, "Charleston side by side female");
  t = FallbackTitle("walk (slow)", "07_05");
  EXPECT_EQ(t.title, "Walk");
  EXPECT_EQ(t.subtitle, "slow");
  t = FallbackTitle("", "49_02");
  EXPECT_EQ(t.title, "Motion 49_02");
  EXPECT_EQ(t.subtitle, "");
}

TEST(FallbackTitle, LongDescriptionsAreCutAtAWordWithinTheBounds) {
  const std::string words = "a very long first clause that goes on and on about the motion";
  const MotionTitle t = FallbackTitle(words + " - " + words + " " + words, "1_1");
  EXPECT_LE(t.title.size(), kMaxTitleBytes);
  EXPECT_LE(t.subtitle.size(), kMaxSubtitleBytes);
  EXPECT_EQ(t.title.substr(t.title.size() - 3), "\u2026");
  EXPECT_EQ(t.title.rfind("A very long first clause that goes on and", 0), 0u) << t.title;
  EXPECT_EQ(t.title[t.title.size() - 4], 'n') << "cut at the end of a word: " << t.title;
  EXPECT_EQ(CheckTitleText(t.title, kMaxTitleBytes), "");
  EXPECT_EQ(CheckTitleText(t.subtitle, kMaxSubtitleBytes), "");
  // Multi-byte characters are never split.
  const MotionTitle u = FallbackTitle(std::string(60, 'x') + "\u00e9\u00e9\u00e9", "1_1");
  EXPECT_EQ(CheckTitleText(u.title, kMaxTitleBytes), "") << u.title;
}

}  // namespace
}  // namespace sketchmo::builder
