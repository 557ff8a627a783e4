// SPDX-License-Identifier: MIT
// Own libraries at the importer (FORMATS.md "Files and names", MOTION_INDEX.md): the id a file
// name gives, which ASF an own-named AMC uses, and the sketchmo index beside CMU's index.csv.
#include <gtest/gtest.h>

#include <string>

#include "tests/mocap/test_files.h"
#include "tools/mocap/motion.h"

namespace sketchmo::mocap {
namespace {

using test::Slurp;
using test::TempDir;

const std::string kOwn = std::string(SKETCHMO_SOURCE_DIR) + "/tests/data/own_library/";

TEST(MotionIds, CmuTrialsKeepTheirIdsAndAnyOtherNameIsItsStem) {
  struct Case {
    std::string path, id;
    int subject, trial;
  };
  for (const Case& c : {Case{"assets/cmu/amc/02_01.amc.gz", "02_01", 2, 1},
                        Case{"131_4.bvh", "131_04", 131, 4},
                        Case{"dir/walk.bvh", "walk", -1, -1},
                        Case{"Take 2.final.bvh.gz", "Take 2.final", -1, -1},
                        Case{"02_01_fixed.bvh", "02_01_fixed", -1, -1},
                        Case{"walk_2.amc", "walk_2", -1, -1},
                        Case{"_5.bvh", "_5", -1, -1},
                        Case{"-1_2.bvh", "-1_2", -1, -1}}) {
    const MotionName n = MotionNameOf(c.path);
    EXPECT_EQ(n.id, c.id) << c.path;
    EXPECT_EQ(n.subject, c.subject) << c.path;
    EXPECT_EQ(n.trial, c.trial) << c.path;
    EXPECT_EQ(n.cmu(), c.subject >= 0) << c.path;
  }
}

TEST(MotionIds, AnOwnNamedBvhImportsAsTheSameFileUnderItsCmuName) {
  const Result<RawMotion> own = ImportMotionFile(kOwn + "walk.bvh", 0);
  const Result<RawMotion> cmu = ImportMotionFile(test::kBuilderData + "90_01.bvh", 0);
  ASSERT_TRUE(own.ok()) << own.error;
  ASSERT_TRUE(cmu.ok()) << cmu.error;
  EXPECT_EQ(own.value->id, "walk");
  EXPECT_EQ(own.value->subject, -1);
  EXPECT_EQ(cmu.value->id, "90_01");
  EXPECT_EQ(own.value->format, cmu.value->format);
  ASSERT_EQ(own.value->frames.size(), cmu.value->frames.size());
  for (std::size_t f = 0; f < own.value->frames.size(); ++f)
    for (int j = 0; j < kJointCount; ++j) {
      EXPECT_EQ(own.value->frames[f][j].x, cmu.value->frames[f][j].x);
      EXPECT_EQ(own.value->frames[f][j].y, cmu.value->frames[f][j].y);
    }
}

TEST(MotionIds, AnOwnAmcUsesTheSameStemsAsfElseTheOnlyOneInItsFolder) {
  TempDir dir("sketchmo_own_names");
  const std::string asf = Slurp(test::kMocapData + "02.asf");
  std::string amc = Slurp(test::kMocapData + "02_01.amc.gz");
  amc = amc.substr(0, amc.find("\n4\n") + 1);  // frames 1 to 3

  // The same stem wins over another ASF in the folder, which is not even valid here.
  dir.Write("a/jump.amc", amc);
  dir.Write("a/jump.asf", asf);
  dir.Write("a/other.asf", "not an ASF");
  Result<std::string> found = FindAsfForAmc(dir.path() + "/a/jump.amc");
  ASSERT_TRUE(found.ok()) << found.error;
  EXPECT_EQ(*found.value, dir.path() + "/a/jump.asf");
  const Result<RawMotion> jump = ImportMotionFile(dir.path() + "/a/jump.amc", 0);
  ASSERT_TRUE(jump.ok()) << jump.error;
  EXPECT_EQ(jump.value->id, "jump");
  EXPECT_EQ(jump.value->frames.size(), 3u);
  // The gzip form of the same stem also counts.
  dir.Write("g/jump.amc", amc);
  dir.Write("g/jump.asf.gz", test::GzipMember(asf));
  dir.Write("g/other.asf", asf);
  found = FindAsfForAmc(dir.path() + "/g/jump.amc");
  ASSERT_TRUE(found.ok()) << found.error;
  EXPECT_EQ(*found.value, dir.path() + "/g/jump.asf.gz");

  // No ASF of its stem: the only ASF in the folder (any case of the extension).
  dir.Write("b/take 3.amc", amc);
  dir.Write("b/Performer.ASF", asf);
  found = FindAsfForAmc(dir.path() + "/b/take 3.amc");
  ASSERT_TRUE(found.ok()) << found.error;
  EXPECT_EQ(*found.value, dir.path() + "/b/Performer.ASF");
  const Result<RawMotion> take = ImportMotionFile(dir.path() + "/b/take 3.amc", 0);
  ASSERT_TRUE(take.ok()) << take.error;
  EXPECT_EQ(take.value->id, "take 3");
  // Its frames are the CMU file's, whose skeleton it is.
  dir.Write("c/02.asf", asf);
  dir.Write("c/02_01.amc", amc);
  const Result<RawMotion> cmu = ImportMotionFile(dir.path() + "/c/02_01.amc", 0);
  ASSERT_TRUE(cmu.ok()) << cmu.error;
  ASSERT_EQ(cmu.value->frames.size(), take.value->frames.size());
  EXPECT_EQ(cmu.value->frames[2][kLHand].x, take.value->frames[2][kLHand].x);

  // Two ASFs, neither of its stem: none is guessed.
  dir.Write("d/take.amc", amc);
  dir.Write("d/b.asf", asf);
  dir.Write("d/a.asf", asf);
  EXPECT_EQ(dir.Stripped(ImportMotionFile(dir.path() + "/d/take.amc", 0).error),
            "d/take.amc:0: no skeleton: looked for " + dir.path() +
                "/d/take.asf (also .gz), and the folder holds 2 .asf files ('a.asf', 'b.asf'), "
                "so none is taken for it");
  dir.Write("e/take.amc", amc);
  EXPECT_EQ(dir.Stripped(ImportMotionFile(dir.path() + "/e/take.amc", 0).error),
            "e/take.amc:0: no skeleton: looked for " + dir.path() +
                "/e/take.asf (also .gz), and the folder holds no .asf file");
  // A CMU trial name keeps CMU's rule: the folder's only ASF is not its subject's.
  dir.Write("f/05_01.amc", amc);
  dir.Write("f/02.asf", asf);
  EXPECT_EQ(dir.Stripped(ImportMotionFile(dir.path() + "/f/05_01.amc", 0).error),
            "f/05_01.amc:0: no skeleton for subject 05: looked for " + dir.path() +
                "/f/05.asf and " + dir.path() + "/f/../asf/05.asf (also .gz)");
}

TEST(MotionIndexes, ASketchmoIndexIsKeyedByMotionId) {
  Result<MotionIndex> loaded = LoadMotionIndex(kOwn + "motions.csv");
  ASSERT_TRUE(loaded.ok()) << loaded.error;
  const MotionIndex& index = *loaded.value;
  ASSERT_EQ(index.entries.size(), 4u);
  ASSERT_NE(index.Find("walk"), nullptr);
  EXPECT_EQ(index.Find("walk")->description, "walk, then stop");
  EXPECT_EQ(index.Find("walk")->fps, 60);
  EXPECT_EQ(index.Find("walk")->subject, -1);
  EXPECT_EQ(index.Find("jump_high")->fps, 0);  // empty: the file's own rate
  EXPECT_EQ(index.Find("take-1")->fps, 30);
  EXPECT_EQ(index.Find("nope"), nullptr);
  EXPECT_EQ(index.Find(-1, -1), nullptr);  // an own file's numbers match no row
  // The same index, gzip-compressed.
  TempDir dir("sketchmo_own_names");
  const std::string gz = dir.Write("motions.csv.gz", test::GzipMember(Slurp(kOwn + "motions.csv")));
  loaded = LoadMotionIndex(gz);
  ASSERT_TRUE(loaded.ok()) << loaded.error;
  EXPECT_EQ(loaded.value->Find("take-1")->description, "run in a circle");
}

TEST(MotionIndexes, CmusIndexAnswersByIdAsByNumbers) {
  const Result<MotionIndex> loaded =
      LoadMotionIndex(std::string(SKETCHMO_SOURCE_DIR) + "/assets/cmu/index.csv");
  ASSERT_TRUE(loaded.ok()) << loaded.error;
  const MotionIndex& index = *loaded.value;
  ASSERT_NE(index.Find("87_03"), nullptr);
  EXPECT_EQ(index.Find("87_03"), index.Find(87, 3));
  EXPECT_EQ(index.Find("87_03")->fps, 60);
  EXPECT_EQ(index.Find("01_01")->description, "playground - forward jumps, turn around");
  EXPECT_EQ(index.Find("1_1"), nullptr);  // ids, not numbers
}

TEST(MotionIndexes, BadSketchmoIndexesNameFileLineAndWhat) {
  TempDir dir("sketchmo_own_names");
  const std::string head = "# sketchmo-index 1\nmotion,description,fps\n";
  struct Case {
    std::string text, error;
  };
  for (const Case& c : {
           Case{"# sketchmo-index 2\nmotion,description,fps\n",
                "1: sketchmo index version 2, this sketchmo reads version 1"},
           Case{"# sketchmo-index one\n", "1: expected '# sketchmo-index VERSION'"},
           Case{"# sketchmo-index 1\nid,text,rate\n",
                "2: expected the header motion,description,fps"},
           Case{"# sketchmo-index 1\n# nothing else\n", "0: no header motion,description,fps"},
           Case{head + "walk,a walk\n", "3: expected 3 fields motion,description,fps"},
           Case{head + "walk,\"a walk,60\n", "3: unterminated quote"},
           Case{head + "walk,a,60\n# a comment\nwalk,b,30\n",
                "5: motion walk is listed twice (first on line 3)"},
           Case{head + "caf\xc3\xa9,a,60\n",
                "3: motion id has byte 0xc3 at 3, not printable ASCII (0x20 to 0x7e) "
                "(core/bundle/FORMAT.md, \"Motion names\")"},
           Case{head + ",a,60\n", "3: motion id is empty (core/bundle/FORMAT.md, \"Motion names\")"},
           Case{head + "walk,a,0\n", "3: bad frame rate '0' (1 to 10000, or empty)"},
           Case{head + "walk,a,fast\n", "3: bad frame rate 'fast' (1 to 10000, or empty)"},
           Case{head + "walk,a\tb,60\n", "3: description holds a control character"},
           Case{head + "walk," + std::string(257, 'd') + ",60\n",
                "3: description is 257 bytes, over the limit of 256"},
           Case{"Motion,Description\n",
                "1: expected the header Subject,Trial #,... (CMU) or the line '# sketchmo-index "
                "1' (MOTION_INDEX.md)"},
       }) {
    const std::string path = dir.Write("index.csv", c.text);
    const Result<MotionIndex> refused = LoadMotionIndex(path);
    EXPECT_FALSE(refused.ok()) << c.text;
    EXPECT_EQ(dir.Stripped(refused.error), "index.csv:" + c.error) << c.text;
  }
  // Blank lines before the version line, spaces around ids and comments anywhere are fine.
  const Result<MotionIndex> loaded = LoadMotionIndex(
      dir.Write("ok.csv", "\n# sketchmo-index 1\n# c\nmotion , description , fps\n  walk  ,w,\n"));
  ASSERT_TRUE(loaded.ok()) << loaded.error;
  const MotionIndex& index = *loaded.value;
  ASSERT_NE(index.Find("walk"), nullptr);
  EXPECT_EQ(index.Find("walk")->fps, 0);
}

}  // namespace
}  // namespace sketchmo::mocap
