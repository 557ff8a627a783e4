// SPDX-License-Identifier: MIT
// The message catalogues: every shipped one complete (exactly English's keys and
// placeholders), en.txt the built-in English, every core sentence a catalogue message, and the
// reader's errors naming file and line with English kept for what is missing or bad.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/retrieval/retrieval.h"
#include "core/sketch/sketch.h"
#include "firmware_app/messages/messages.h"
#include "firmware_app/render/text_fit.h"

namespace sketchmo::kiosk {
namespace {

const std::string kDir = std::string(SKETCHMO_SOURCE_DIR) + "/assets/kiosk/messages";
const std::vector<std::string> kShipped = {"en", "de", "fr", "es"};

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// key -> text, straight from the file's lines (not through the reader under test).
std::map<std::string, std::string> RawEntries(const std::string& path, int* duplicates) {
  std::map<std::string, std::string> out;
  std::istringstream in(ReadAll(path));
  std::string line;
  *duplicates = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("sketchmo-messages", 0) == 0) continue;
    const std::size_t eq = line.find(" = ");
    if (eq == std::string::npos) continue;
    *duplicates += out.count(line.substr(0, eq)) ? 1 : 0;
    out[line.substr(0, eq)] = line.substr(eq + 3);
  }
  return out;
}

std::multiset<std::string> PlaceholderSet(const std::string& text) {
  std::vector<std::string> names;
  EXPECT_TRUE(Placeholders(text, &names)) << text;
  return {names.begin(), names.end()};
}

TEST(KioskMessages, EveryShippedCatalogueHasExactlyTheEnglishKeysAndPlaceholders) {
  const std::vector<MessageDef>& defs = MessageDefs();
  ASSERT_GT(defs.size(), 70u);
  for (const std::string& code : kShipped) {
    SCOPED_TRACE(code);
    int duplicates = 0;
    const auto raw = RawEntries(kDir + "/" + code + ".txt", &duplicates);
    EXPECT_EQ(duplicates, 0);
    EXPECT_EQ(raw.size(), defs.size());
    for (const MessageDef& d : defs) {
      const auto it = raw.find(d.key);
      ASSERT_NE(it, raw.end()) << "missing " << d.key;
      EXPECT_EQ(PlaceholderSet(it->second), PlaceholderSet(d.english)) << d.key;
      EXPECT_LE(it->second.size(), kMaxMessageBytes) << d.key;
    }
    // And through the reader: no problem at all, every text from the file.
    Catalogue c;
    std::vector<std::string> problems;
    EXPECT_TRUE(c.Parse(ReadAll(kDir + "/" + code + ".txt"), code + ".txt", code, &problems));
    EXPECT_TRUE(problems.empty()) << problems.front();
    for (std::size_t i = 0; i < defs.size(); ++i) EXPECT_EQ(c.TextAt(i), raw.at(defs[i].key));
  }
}

// The flow's longest put-together sentence (a stroke-count refusal and its count) fits one
// screen text (TextItem::text), so no language loses its end.
TEST(KioskMessages, TheLongestRefusalWithItsCountFitsAScreenText) {
  for (const std::string& code : kShipped) {
    Catalogue c;
    std::vector<std::string> problems;
    ASSERT_TRUE(c.Parse(ReadAll(kDir + "/" + code + ".txt"), code + ".txt", code, &problems));
    char tail[64];
    FormatMessage(c.Text(Msg::kYouDrew), std::array{MsgArg{"count", "16"}}, tail, sizeof tail);
    std::size_t longest = 0;
    for (std::size_t i = kOwnMessageCount; i < MessageDefs().size(); ++i)
      longest = std::max(longest, std::strlen(c.TextAt(i)));
    EXPECT_LE(std::strlen(c.FromEnglish(SketchStatusMessage(SketchStatus::kWrongStrokeCount))) +
                  1 + std::strlen(tail),
              sizeof(TextItem::text) - 1)
        << code;
    EXPECT_LE(longest, sizeof(TextItem::text) - 1) << code;
  }
}

TEST(KioskMessages, EnglishFileIsTheBuiltInEnglish) {
  int duplicates = 0;
  const auto raw = RawEntries(kDir + "/en.txt", &duplicates);
  for (const MessageDef& d : MessageDefs()) EXPECT_EQ(raw.at(d.key), d.english) << d.key;
}

TEST(KioskMessages, TranslationsDifferFromEnglish) {
  // A catalogue copied from English and never translated would pass the key check.
  const std::vector<MessageDef>& defs = MessageDefs();
  for (const std::string code : {"de", "fr", "es"}) {
    int duplicates = 0, same = 0;
    const auto raw = RawEntries(kDir + "/" + code + ".txt", &duplicates);
    for (const MessageDef& d : defs) same += raw.at(d.key) == d.english ? 1 : 0;
    EXPECT_LE(same, 4) << code << ": texts left as English (numbers, \"Pause\", placeholders)";
  }
}

TEST(KioskMessages, EveryCoreSentenceIsACatalogueMessage) {
  const Catalogue english;
  for (int s = 0; s < kSketchStatusCount; ++s) {
    const char* m = SketchStatusMessage(static_cast<SketchStatus>(s));
    EXPECT_STREQ(english.FromEnglish(m), m);
  }
  for (QueryStatus q : {QueryStatus::kNonFinite, QueryStatus::kBadOptions,
                        QueryStatus::kTooManySketches, QueryStatus::kTooManyPicks,
                        QueryStatus::kBadScratch})
    EXPECT_NE(english.FromEnglish(QueryStatusMessage(q)), nullptr);
  // Every prompt the sketch reader gives while a figure is still fine.
  for (int body = 0; body < 2; ++body)
    for (int head = 0; head < 2; ++head)
      for (int arms = 0; arms <= 2; ++arms)
        for (int legs = 0; legs <= 2; ++legs) {
          SketchProgress p;
          p.has_body = body;
          p.has_head = head;
          p.arms = body ? arms : 0;
          p.legs = body ? legs : 0;
          p.complete = body && arms == 2 && legs == 2;
          EXPECT_NE(english.FromEnglish(SketchProgressPrompt(p)), nullptr)
              << SketchProgressPrompt(p);
        }
  Catalogue german;
  std::vector<std::string> problems;
  ASSERT_TRUE(german.Parse(ReadAll(kDir + "/de.txt"), "de.txt", "de", &problems));
  EXPECT_STREQ(german.FromEnglish(EnglishText(Msg::kStripFull)),
               "Die Leiste ist voll: entferne zuerst eine Haltung.");
  EXPECT_EQ(german.FromEnglish("not a message of the catalogue"), nullptr);
}

TEST(KioskMessages, FormatFillsPlaceholdersAndKeepsUtf8Whole) {
  char out[64];
  const MsgArg args[] = {{"matched", "2"}, {"count", "3"}};
  FormatMessage("{matched} von {count} Haltungen", args, out, sizeof out);
  EXPECT_STREQ(out, "2 von 3 Haltungen");
  FormatMessage("{unknown} stays", args, out, sizeof out);
  EXPECT_STREQ(out, "{unknown} stays");
  char small[6];
  FormatMessage("Ä{count}ÄÄ", args, small, sizeof small);  // 2 + 1 + 2 bytes fit, not 2 more
  EXPECT_STREQ(small, "Ä3Ä");
  std::vector<std::string> names;
  EXPECT_FALSE(Placeholders("a {b", &names));
  EXPECT_FALSE(Placeholders("a b}", &names));
  EXPECT_FALSE(Placeholders("{Bad}", &names));
  EXPECT_TRUE(Placeholders("{n}: {title}", &names));
  EXPECT_EQ(names, (std::vector<std::string>{"n", "title"}));
}

bool AnyMentions(const std::vector<std::string>& problems, const std::string& what) {
  return std::any_of(problems.begin(), problems.end(),
                     [&](const std::string& p) { return p.find(what) != std::string::npos; });
}

TEST(KioskMessages, BadLinesNameFileAndLineAndFallBackToEnglish) {
  const std::string text =
      "# test\n"
      "sketchmo-messages 1\n"
      "language.name = Testisch\n"
      "attract.title = Zeichne\n"
      "no equals sign here\n"                      // line 5
      "no.such.key = x\n"                          // line 6
      "attract.title = twice\n"                    // line 7
      "results.partial_match = {matched} von\n"    // line 8: {count} missing
      "motion.id = \n";                            // line 9: empty
  Catalogue c;
  std::vector<std::string> problems;
  ASSERT_TRUE(c.Parse(text, "xx.txt", "xx", &problems));
  EXPECT_TRUE(AnyMentions(problems, "xx.txt:5: not \"key = text\""));
  EXPECT_TRUE(AnyMentions(problems, "xx.txt:6: unknown key \"no.such.key\""));
  EXPECT_TRUE(AnyMentions(problems, "xx.txt:7: \"attract.title\" given twice"));
  EXPECT_TRUE(AnyMentions(problems, "xx.txt:8: \"results.partial_match\": placeholders"));
  EXPECT_TRUE(AnyMentions(problems, "xx.txt:9: \"motion.id\""));
  EXPECT_TRUE(AnyMentions(problems, "message(s) missing"));
  EXPECT_STREQ(c.Text(Msg::kLanguageName), "Testisch");
  EXPECT_STREQ(c.Text(Msg::kAttractTitle), "Zeichne");
  EXPECT_STREQ(c.Text(Msg::kPartialMatch), EnglishText(Msg::kPartialMatch));
  EXPECT_STREQ(c.Text(Msg::kMotionId), EnglishText(Msg::kMotionId));
  EXPECT_STREQ(c.Text(Msg::kSearch), "Search");  // not given: English
  EXPECT_EQ(c.code(), "xx");
}

TEST(KioskMessages, UnusableFilesAreRefusedWithTheirLine) {
  Catalogue c;
  std::vector<std::string> problems;
  EXPECT_FALSE(c.Parse("# only\n\nsketchmo-messages 2\nlanguage.name = X\n", "v.txt", "xx",
                       &problems));
  EXPECT_TRUE(AnyMentions(problems, "v.txt:3: the first line must be \"sketchmo-messages 1\""));
  problems.clear();
  EXPECT_FALSE(c.Parse("sketchmo-messages 1\nlanguage.name = \xff\xfe\n", "u.txt", "xx",
                       &problems));
  EXPECT_TRUE(AnyMentions(problems, "u.txt:2: not UTF-8"));
  problems.clear();
  EXPECT_FALSE(c.Parse("", "e.txt", "xx", &problems));
  EXPECT_TRUE(AnyMentions(problems, "e.txt: empty"));
  EXPECT_STREQ(c.Text(Msg::kAttractTitle), EnglishText(Msg::kAttractTitle));
}

TEST(KioskMessages, LoadingKeepsWhatCanBeUsedAndAlwaysHasALanguage) {
  std::vector<std::string> problems;
  const std::vector<std::string> all = {"en", "de", "fr", "es"};
  const std::vector<Catalogue> shipped = LoadCatalogues(kDir, all, &problems);
  EXPECT_TRUE(problems.empty());
  ASSERT_EQ(shipped.size(), 4u);
  EXPECT_EQ(shipped[1].code(), "de");
  EXPECT_STREQ(shipped[2].Text(Msg::kLanguageName), "Français");
  // A folder without catalogues: the built-in English only, and each file named.
  problems.clear();
  const std::vector<Catalogue> none =
      LoadCatalogues(kDir + "/no/such/folder", all, &problems);
  ASSERT_EQ(none.size(), 1u);
  EXPECT_EQ(none[0].code(), "en");
  EXPECT_STREQ(none[0].Text(Msg::kAttractTitle), EnglishText(Msg::kAttractTitle));
  EXPECT_EQ(problems.size(), 4u);
  EXPECT_TRUE(AnyMentions(problems, "no/such/folder/de.txt: cannot read it"));
  // Bad codes, duplicates and a fifth language are left out.
  problems.clear();
  const std::vector<std::string> odd = {"de", "de", "../x", "en", "fr", "es", "it"};
  const std::vector<Catalogue> some = LoadCatalogues(kDir, odd, &problems);
  ASSERT_EQ(some.size(), 4u);
  EXPECT_EQ(some[0].code(), "de");
  EXPECT_TRUE(AnyMentions(problems, "not a two-letter code"));
  EXPECT_TRUE(AnyMentions(problems, "at most 4"));
}

}  // namespace
}  // namespace sketchmo::kiosk
