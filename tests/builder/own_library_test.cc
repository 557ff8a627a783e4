// SPDX-License-Identifier: MIT
// Own libraries (issue 15): files under any name build through sketchmo-build, their ids are
// their stems (tools/mocap/FORMATS.md "Files and names"), an own index gives descriptions and
// frame rates (tools/mocap/MOTION_INDEX.md), and the exit status says whether files were
// skipped. The tools are run as a user runs them; what they write is read back and compared
// with the source files imported here.
#include <sqlite3.h>
#include <sys/wait.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/bundle/bundle.h"
#include "tests/mocap/test_files.h"
#include "tools/mocap/motion.h"

namespace sketchmo {
namespace {

namespace fs = std::filesystem;
using mocap::test::TempDir;

const std::string kOwn = std::string(SKETCHMO_SOURCE_DIR) + "/tests/data/own_library";
const std::string kBuilderData = std::string(SKETCHMO_SOURCE_DIR) + "/tests/data/builder";

std::string Quoted(const std::string& arg) {
  std::string q = "'";
  for (char c : arg) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

struct ToolRun {
  int status = -1;
  std::string out;  // stdout and stderr
};

// Runs `tool` with `args`, stdout and stderr to one file.
ToolRun RunTool(const std::string& tool, const std::vector<std::string>& args, const TempDir& dir) {
  const std::string log = dir.path() + "/run.log";
  std::string cmd = Quoted(tool);
  for (const std::string& a : args) {
    cmd += ' ';
    cmd += Quoted(a);
  }
  cmd += " > ";
  cmd += Quoted(log);
  cmd += " 2>&1";
  const int raw = std::system(cmd.c_str());
  ToolRun r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = mocap::test::Slurp(log);
  return r;
}

ToolRun Build(const std::vector<std::string>& args, const TempDir& dir) {
  std::vector<std::string> all = args;
  all.push_back("-q");
  return RunTool(SKETCHMO_BUILD_TOOL, all, dir);
}

std::string FileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::map<std::string, BundleMotion> MotionsOf(const std::string& bundle_path) {
  Bundle b;
  const Status r = LoadBundle(bundle_path, &b);
  EXPECT_TRUE(r.ok()) << r.error;
  std::map<std::string, BundleMotion> out;
  for (const BundleMotion& m : b.motions) out[m.name] = m;
  return out;
}

TEST(OwnLibrary, BvhAndAmcUnderAnyNameBuildWithTheirStemsAsIds) {
  TempDir dir("sketchmo_own");
  const std::string out = dir.path() + "/own.sketchmo";
  const ToolRun run = Build({kOwn, "--out", out}, dir);
  EXPECT_EQ(run.status, 0) << run.out;
  EXPECT_NE(run.out.find("sketchmo-build: built 3 motions; skipped 0 files\n"), std::string::npos)
      << run.out;
  Bundle b;
  ASSERT_TRUE(LoadBundle(out, &b).ok());
  ASSERT_EQ(b.motions.size(), 3u);
  const auto motions = MotionsOf(out);
  ASSERT_EQ(motions.count("walk"), 1u);
  ASSERT_EQ(motions.count("jump_high"), 1u);
  ASSERT_EQ(motions.count("take-1"), 1u);
  EXPECT_EQ(motions.at("walk").source_file, "walk.bvh");
  EXPECT_EQ(motions.at("walk").source_format, "bvh-motionbuilder");
  EXPECT_EQ(motions.at("jump_high").source_file, "jump_high.amc");
  EXPECT_EQ(motions.at("take-1").source_file, "solo/take-1.amc");
  for (const auto& [id, m] : motions) {
    EXPECT_EQ(m.subject, -1) << id;
    EXPECT_EQ(m.trial, -1) << id;
  }
  // No index: no descriptions; the rates are the files' own (BVH Frame Time .0083333, AMC 120).
  EXPECT_EQ(motions.at("walk").description, "");
  EXPECT_NEAR(motions.at("walk").source_fps, 1 / 0.0083333, 1e-9);
  EXPECT_EQ(motions.at("take-1").source_fps, 120);

  // Each id holds its own file: every key posture equals that file's frame, imported here.
  // walk.bvh is 90_01.bvh; take-1 is frames 9 to 16 of 02_01.amc, beside skeleton.asf.
  const std::map<std::string, std::string> source = {
      {"walk", kBuilderData + "/90_01.bvh"},
      {"jump_high", kOwn + "/jump_high.amc"},
      {"take-1", kOwn + "/solo/take-1.amc"}};
  for (std::size_t mi = 0; mi < b.motions.size(); ++mi) {
    const BundleMotion& m = b.motions[mi];
    const Result<mocap::RawMotion> raw = mocap::ImportMotionFile(source.at(m.name), 0);
    ASSERT_TRUE(raw.ok()) << raw.error;
    ASSERT_EQ(m.source_frames, static_cast<int>(raw.value->frames.size())) << m.name;
    ASSERT_GT(m.keypose_count, 0);
    for (int k = m.first_keypose; k < m.first_keypose + m.keypose_count; ++k) {
      const BundleKeypose& kp = b.keyposes[static_cast<std::size_t>(k)];
      const Pose3D& want = raw.value->frames[static_cast<std::size_t>(
          kp.source_frame - m.source_frame_offset)];
      for (int j = 0; j < kJointCount; ++j)
        EXPECT_NEAR(kp.pose[3 * j + 1], want[j].y, 1e-6) << m.name << " keypose " << k;
    }
  }
  // take-1 starts 8 frames later in the same take than jump_high: different postures.
  const auto first = [&](const std::string& id) {
    return b.keyposes[static_cast<std::size_t>(motions.at(id).first_keypose)].pose;
  };
  EXPECT_NE(first("take-1"), first("jump_high"));
}

TEST(OwnLibrary, AnOwnIndexGivesDescriptionsAndFrameRates) {
  TempDir dir("sketchmo_own");
  const std::string out = dir.path() + "/own.sketchmo";
  const ToolRun run = Build({kOwn, "--index", kOwn + "/motions.csv", "--out", out}, dir);
  ASSERT_EQ(run.status, 0) << run.out;
  const auto motions = MotionsOf(out);
  ASSERT_EQ(motions.size(), 3u);
  EXPECT_EQ(motions.at("walk").description, "walk, then stop");
  EXPECT_EQ(motions.at("walk").source_fps, 60);  // the index wins over the file's 120
  EXPECT_EQ(motions.at("walk").categories, "walk");
  EXPECT_EQ(motions.at("take-1").description, "run in a circle");
  EXPECT_EQ(motions.at("take-1").source_fps, 30);
  EXPECT_EQ(motions.at("jump_high").description, "jump high");
  EXPECT_EQ(motions.at("jump_high").source_fps, 120);  // fps left empty: the AMC default
  // At 60 instead of 120 fps the same 5 frames last twice as long.
  EXPECT_NEAR((motions.at("walk").source_frames - 1) / motions.at("walk").source_fps, 4 / 60.0,
              1e-12);
}

TEST(OwnLibrary, TwoFilesGivingOneIdKeepTheFirstAndNameBoth) {
  TempDir dir("sketchmo_own");
  const std::string bvh = mocap::test::Slurp(kBuilderData + "/90_01.bvh");
  dir.Write("lib/alice/walk.bvh", bvh);
  dir.Write("lib/bob/walk.bvh", bvh);
  const std::string out = dir.path() + "/dup.sketchmo";
  const ToolRun run = Build({dir.path() + "/lib", "--out", out}, dir);
  EXPECT_EQ(run.status, 3) << run.out;
  const std::string lib = dir.path() + "/lib/";
  EXPECT_NE(run.out.find("skipped: " + lib + "bob/walk.bvh:0: motion id walk is already taken by " +
                         lib + "alice/walk.bvh (ids come from file names: rename one of them)\n"),
            std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find("sketchmo-build: built 1 motions; skipped 1 files: " + lib +
                         "bob/walk.bvh\n"),
            std::string::npos)
      << run.out;
  const auto motions = MotionsOf(out);
  ASSERT_EQ(motions.size(), 1u);
  EXPECT_EQ(motions.at("walk").source_file, "alice/walk.bvh");
  // The same files again give the same choice: the order is the sorted names, not the disk's.
  const ToolRun again = Build({dir.path() + "/lib", "--out", out}, dir);
  EXPECT_EQ(again.status, 3);
  EXPECT_EQ(MotionsOf(out).at("walk").source_file, "alice/walk.bvh");
}

TEST(OwnLibrary, ANameThatCannotBeAnIdIsSkippedWithTheReason) {
  TempDir dir("sketchmo_own");
  const std::string bvh = mocap::test::Slurp(kBuilderData + "/90_01.bvh");
  dir.Write("lib/good.bvh", bvh);
  dir.Write("lib/caf\xc3\xa9.bvh", bvh);
  dir.Write("lib/a,b.bvh", bvh);
  dir.Write("lib/" + std::string(65, 'x') + ".bvh", bvh);
  const std::string out = dir.path() + "/names.sketchmo";
  const ToolRun run = Build({dir.path() + "/lib", "--out", out}, dir);
  EXPECT_EQ(run.status, 3) << run.out;
  const std::string lib = dir.path() + "/lib/";
  for (const std::string& line :
       {lib + "caf\xc3\xa9.bvh:0: the file name gives the motion id 'caf\\xc3\\xa9', which has byte "
              "0xc3 at 3, not printable ASCII (0x20 to 0x7e)",
        lib + "a,b.bvh:0: the file name gives the motion id 'a,b', which has ',' at 1",
        lib + std::string(65, 'x') + ".bvh:0: the file name gives the motion id '" +
            std::string(65, 'x') + "', which is 65 bytes, over the limit of 64"})
    EXPECT_NE(run.out.find("skipped: " + line), std::string::npos) << line << "\n" << run.out;
  EXPECT_NE(run.out.find("built 1 motions; skipped 3 files"), std::string::npos) << run.out;
  EXPECT_EQ(MotionsOf(out).count("good"), 1u);
}

TEST(OwnLibrary, ExitStatusesAndStrictLeaveTheOldBundleAsItWas) {
  TempDir dir("sketchmo_own");
  const std::string out = dir.path() + "/kept.sketchmo";
  ASSERT_EQ(Build({kOwn, "--out", out}, dir).status, 0);
  const std::string before = FileBytes(out);
  ASSERT_FALSE(before.empty());

  // Skipped files: status 3, each named, then the summary line; the bundle is written.
  const std::string skipped_out = dir.path() + "/skipping.sketchmo";
  const ToolRun skipping = Build({kOwn, kBuilderData + "/bad", "--out", skipped_out}, dir);
  EXPECT_EQ(skipping.status, 3) << skipping.out;
  const std::string bad = kBuilderData + "/bad/";
  EXPECT_NE(skipping.out.find("sketchmo-build: built 3 motions; skipped 3 files: " + bad +
                              "90_02.bvh, " + bad + "90_03.bvh, " + bad + "90_04.bvh\n"),
            std::string::npos)
      << skipping.out;
  EXPECT_EQ(MotionsOf(skipped_out).size(), 3u);

  // --strict: the same inputs fail (1), and the bundle already at --out is byte for byte the
  // one before, with no temporary file left beside it.
  const ToolRun strict = Build({kOwn, kBuilderData + "/bad", "--strict", "--out", out}, dir);
  EXPECT_EQ(strict.status, 1) << strict.out;
  EXPECT_NE(strict.out.find("(--strict); 3 files skipped in all, no bundle written\n"),
            std::string::npos)
      << strict.out;
  EXPECT_EQ(FileBytes(out), before);
  for (const auto& e : fs::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << e.path();
  // --strict with nothing to skip builds as usual.
  EXPECT_EQ(Build({kOwn, "--strict", "--out", out}, dir).status, 0);
  // A bad command line is 2, distinct from a failed build.
  EXPECT_EQ(Build({kOwn, "--out", out, "--threads", "0"}, dir).status, 2);
  EXPECT_EQ(Build({kOwn}, dir).status, 2);  // --out missing
  // Nothing importable is a failure, as before.
  EXPECT_EQ(Build({kBuilderData + "/bad", "--out", dir.path() + "/none.sketchmo"}, dir).status, 1);
  EXPECT_FALSE(fs::exists(dir.path() + "/none.sketchmo"));
}

TEST(OwnLibrary, HelpShowsEveryDefaultAndTheExitStatuses) {
  TempDir dir("sketchmo_own");
  const ToolRun help = RunTool(SKETCHMO_BUILD_TOOL, {"--help"}, dir);
  EXPECT_EQ(help.status, 0);
  for (const char* want :
       {"--threads INT:INT in [1 - 256]=2", "--dims INT:INT in [1 - 783]=30",
        "--max-correlation FLOAT:FLOAT in [0 - 1]=0.9", "--keypose-error FLOAT:POSITIVE=0.05",
        "--playback-fps FLOAT:FLOAT in [1 - 240]=30", "--distance-bins INT=16", "--seed UINT=1",
        "--pair-azimuth FLOAT=5", "--pair-proportion FLOAT=0.15", "--ls-samples INT:INT in [2 - 20000]=2400",
        "--max-file-mb UINT:INT in [1 - 2047]=256", "--max-frames INT:INT in [1 - 100000000]=1000000",
        "Exit status:\n  0  bundle written, no input file skipped\n  1  failed: no bundle written",
        "  2  bad command line\n  3  bundle written, but some input files were skipped"})
    EXPECT_NE(help.out.find(want), std::string::npos) << want << "\n" << help.out;
  // Options without a value default, and flags, say theirs in words.
  std::istringstream lines(help.out);
  std::string line, option;
  std::map<std::string, std::string> text;  // option -> its help text, continuation lines joined
  while (std::getline(lines, line)) {
    if (line.rfind("  -", 0) == 0) {
      std::istringstream words(line);
      words >> option;
      option = option.substr(option.rfind(',') == std::string::npos ? 0 : option.rfind(',') + 1);
      option = option.substr(0, option.find_first_of("={"));  // "--x=2", "--no-x{false}"
    }
    if (!option.empty()) text[option] += line;
    if (line.empty()) option.clear();
  }
  for (const char* flag : {"--select-highest", "--every-frame", "--no-consecutive-pairs",
                           "--strict", "--quiet", "--index", "--labels", "--titles", "--no-titles"})
    EXPECT_NE(text[flag].find("default: "), std::string::npos) << flag << ": " << text[flag];
}

TEST(OwnLibrary, ExportAndQueryByExampleWorkOnOwnIds) {
  TempDir dir("sketchmo_own");
  const std::string bundle = dir.path() + "/own.sketchmo";
  ASSERT_EQ(Build({kOwn, "--out", bundle}, dir).status, 0);
  // The own AMC on its source skeleton: the exporter finds skeleton.asf, the only ASF in solo/,
  // as the importer did, and the BVH re-imports within 1 mm of the AMC.
  const std::string clip = dir.path() + "/take-1.bvh";
  const ToolRun exported = RunTool(SKETCHMO_EXPORT_TOOL,
                               {"--bundle", bundle, "--source-dir", kOwn, "--motion", "take-1",
                                "--out", clip},
                               dir);
  ASSERT_EQ(exported.status, 0) << exported.out;
  const Result<mocap::RawMotion> back = mocap::ImportMotionFile(clip, 120);
  const Result<mocap::RawMotion> amc = mocap::ImportMotionFile(kOwn + "/solo/take-1.amc", 120);
  ASSERT_TRUE(back.ok()) << back.error;
  ASSERT_TRUE(amc.ok()) << amc.error;
  EXPECT_EQ(back.value->id, "take-1");
  EXPECT_EQ(back.value->format, "bvh-asfnames");
  ASSERT_EQ(back.value->frames.size(), amc.value->frames.size());
  for (std::size_t f = 0; f < amc.value->frames.size(); ++f)
    for (int j = 0; j < kJointCount; ++j) {
      const Point3 a = back.value->frames[f][j], b = amc.value->frames[f][j];
      EXPECT_LT(std::hypot(a.x - b.x, a.y - b.y, a.z - b.z), 1e-3) << f << " " << j;
    }
  // A frame of walk.bvh as the query finds walk first, at distance about 0.
  const std::string query = dir.path() + "/q.jsonl";
  dir.Write("q.jsonl", "{\"pose\": {\"file\": \"walk.bvh\", \"frame\": 1}}\n");
  const ToolRun answer =
      RunTool(SKETCHMO_QUERY_TOOL, {"--bundle", bundle, "--root", kOwn, "--in", query}, dir);
  ASSERT_EQ(answer.status, 0) << answer.out;
  EXPECT_NE(answer.out.find("\"candidates\":[[{\"motion\":\"walk\""), std::string::npos)
      << answer.out;
}

TEST(MotionNames, TheBundleRuleAndTheReaderRefusingABadName) {
  const std::string ascii = ", not printable ASCII (0x20 to 0x7e)";
  const std::pair<std::string, std::string> cases[] = {
      {"49_02", ""},
      {"Take 2.final", ""},
      {std::string(64, 'x'), ""},
      {"", "is empty"},
      {std::string(65, 'x'), "is 65 bytes, over the limit of 64"},
      {"a\tb", "has byte 0x09 at 1" + ascii},
      {"a\x7f", "has byte 0x7f at 1" + ascii},
      {"a\"b", "has '\"' at 1 (a motion name has no , \" \\ or /)"},
      {"#walk", "begins with '#' or a space"},
      {" walk", "begins with '#' or a space"},
      {"walk ", "ends with a space"},
  };
  for (const auto& [name, problem] : cases) EXPECT_EQ(MotionNameProblem(name), problem) << name;

  TempDir dir("sketchmo_own");
  const std::string out = dir.path() + "/names.sketchmo";
  ASSERT_EQ(Build({kOwn, "--out", out}, dir).status, 0);
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(out.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "UPDATE motions SET name = 'ju' || char(27) || '[2J' WHERE id = 0",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  Bundle b;
  const Status r = LoadBundle(out, &b);
  ASSERT_FALSE(r.ok());
  // Named by row, not by the name: the escape sequence never reaches the terminal.
  EXPECT_EQ(r.error, out + ": motions id 0: name has byte 0x1b at 2, not printable ASCII (0x20 "
                           "to 0x7e)");
}

}  // namespace
}  // namespace sketchmo
