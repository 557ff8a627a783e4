// SPDX-License-Identifier: MIT
// sketchmo-export on the test bundle (tests/builder): the clip written on the source's skeleton
// or on the stick skeleton re-imports through ImportMotionFile with the source's joint
// positions, within 1 mm, for every shipped convention the test bundle holds.
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/bundle/bundle.h"
#include "tools/export/clip_export.h"
#include "tools/mocap/motion.h"

namespace fs = std::filesystem;

namespace sketchmo {
namespace {

const std::string kAssets = std::string(SKETCHMO_SOURCE_DIR) + "/assets/cmu";
const std::string kTmp = SKETCHMO_TEST_TMP;

const Bundle& TestBundle() {
  static Bundle* bundle = [] {
    auto* b = new Bundle;
    const Status r = LoadBundle(SKETCHMO_TEST_BUNDLE, b);
    EXPECT_TRUE(r.ok()) << r.error;
    return b;
  }();
  return *bundle;
}

const BundleMotion& MotionNamed(const std::string& name) {
  for (const BundleMotion& m : TestBundle().motions)
    if (m.name == name) return m;
  ADD_FAILURE() << "no motion " << name;
  return TestBundle().motions.front();
}

struct ToolRun {
  int status = -1;
  std::string err;
};

// Runs sketchmo-export with `args`; stderr captured.
ToolRun Export(const std::string& args) {
  // ctest runs the cases as parallel processes: one stderr file per process and call.
  static int calls = 0;
  fs::create_directories(kTmp);
  const std::string err_file =
      kTmp + "/stderr." + std::to_string(::getpid()) + "." + std::to_string(++calls) + ".txt";
  const std::string source_dir =
      args.find("--source-dir") == std::string::npos ? " --source-dir " + kAssets : "";
  const std::string cmd = std::string(SKETCHMO_EXPORT_TOOL) + " --bundle " SKETCHMO_TEST_BUNDLE +
                          source_dir + " " + args + " 2>" + err_file;
  ToolRun r;
  const int raw = std::system(cmd.c_str());
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::ifstream in(err_file);
  std::stringstream ss;
  ss << in.rdbuf();
  r.err = ss.str();
  return r;
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

double MaxJointDistance(const Pose3D& a, const Pose3D& b) {
  double worst = 0;
  for (int j = 0; j < kJointCount; ++j)
    worst = std::max(worst, std::hypot(a[j].x - b[j].x, a[j].y - b[j].y, a[j].z - b[j].z));
  return worst;
}

struct SourceCase {
  std::string motion, file, format;
};
void PrintTo(const SourceCase& c, std::ostream* os) { *os << c.motion << " (" << c.format << ")"; }

class SourceSkeleton : public ::testing::TestWithParam<SourceCase> {};

// A cut with handles on the source's skeleton: same convention, same frames, same positions.
TEST_P(SourceSkeleton, ReimportsWithTheSourcePositions) {
  const SourceCase& c = GetParam();
  const BundleMotion& m = MotionNamed(c.motion);
  const std::string out = kTmp + "/source/" + c.motion + ".bvh";
  fs::create_directories(kTmp + "/source");
  const ToolRun run = Export("--motion " + c.motion + " --from 1.0 --to 2.0 --handles 0.25 --out " + out);
  ASSERT_EQ(run.status, 0) << run.err;
  Result<mocap::RawMotion> source = mocap::ImportMotionFile(kAssets + "/" + c.file, 0.0);
  Result<mocap::RawMotion> cut = mocap::ImportMotionFile(out, 0.0);
  ASSERT_TRUE(source.ok()) << source.error;
  ASSERT_TRUE(cut.ok()) << cut.error;
  EXPECT_EQ(cut.value->format, c.format);
  // A BVH source's Frame Time line is copied; an AMC has none, its rate (the index's) is written.
  EXPECT_NEAR(cut.value->file_fps,
              source.value->format == "amc" ? m.source_fps : source.value->file_fps, 1e-6);
  const int first = static_cast<int>(std::lround(0.75 * m.source_fps));
  const int last = static_cast<int>(std::lround(2.25 * m.source_fps));
  ASSERT_EQ(static_cast<int>(cut.value->frames.size()), last - first + 1);
  double worst = 0;
  for (int k = 0; k <= last - first; ++k)
    worst = std::max(worst, MaxJointDistance(cut.value->frames[k], source.value->frames[first + k]));
  std::printf("%s: worst joint distance %.3g m over %d frames\n", c.motion.c_str(), worst,
              last - first + 1);
  EXPECT_LT(worst, 1e-3);
}

INSTANTIATE_TEST_SUITE_P(
    EveryBvhConvention, SourceSkeleton,
    ::testing::Values(SourceCase{"49_02", "bvh/49_02.bvh.gz", "bvh-motionbuilder"},
                      SourceCase{"131_01", "bvh/131_01.bvh.gz", "bvh-3dsmax"},
                      SourceCase{"10_01", "bvh/10_01.bvh.gz", "bvh-daz"},
                      SourceCase{"16_01", "bvh/16_01.bvh.gz", "bvh-asfnames"},
                      // ASF/AMC: written on the ASF's bones, read back by the asfnames rules.
                      SourceCase{"02_01", "amc/02_01.amc.gz", "bvh-asfnames"},
                      SourceCase{"05_13", "amc/05_13.amc.gz", "bvh-asfnames"},
                      SourceCase{"11_01", "amc/11_01.amc.gz", "bvh-asfnames"}),
    [](const auto& info) { return info.param.format.substr(4) + "_" + info.param.motion; });

// The stick skeleton: the bundle's playback frames (30 fps). For a 120 fps source every 4th
// source frame is a playback frame exactly, so the re-import is compared with the source.
TEST(StickSkeleton, ReimportsWithTheSourcePositionsForAmcAndBvh) {
  for (const std::string& name : {std::string("02_01"), std::string("49_02")}) {
    const BundleMotion& m = MotionNamed(name);
    ASSERT_EQ(m.source_fps, 120.0) << name;
    ASSERT_EQ(m.playback_fps, 30.0) << name;
    const std::string out = kTmp + "/stick/" + name + ".bvh";
    fs::create_directories(kTmp + "/stick");
    const ToolRun run = Export("--motion " + name + " --skeleton stick --from 0.5 --to 1.5 --out " + out);
    ASSERT_EQ(run.status, 0) << run.err;
    const std::string source_path =
        kAssets + (m.source_format == "amc" ? "/amc/" : "/bvh/") + m.source_file;
    Result<mocap::RawMotion> source = mocap::ImportMotionFile(source_path, 0.0);
    Result<mocap::RawMotion> stick = mocap::ImportMotionFile(out, 0.0);
    ASSERT_TRUE(source.ok()) << source.error;
    ASSERT_TRUE(stick.ok()) << stick.error;
    EXPECT_EQ(stick.value->format, "bvh-motionbuilder");
    EXPECT_NEAR(stick.value->file_fps, 30.0, 1e-6);
    ASSERT_EQ(stick.value->frames.size(), 31u) << name;  // playback frames 15..45
    double worst = 0;
    for (int k = 0; k < 31; ++k)
      worst = std::max(worst,
                       MaxJointDistance(stick.value->frames[k], source.value->frames[(15 + k) * 4]));
    EXPECT_LT(worst, 1e-3) << name;
  }
}

// An answer of sketchmo-query names the clip: the first candidate's time with handles, or the
// span of a sequence match's times (null times skipped).
TEST(FromAnswer, CandidateAndSequenceMatchGiveTheSpan) {
  fs::create_directories(kTmp + "/answer");
  const std::string a = kTmp + "/answer/candidate.jsonl";
  std::ofstream(a) << "\n{\"id\":1,\"ok\":true,\"candidates\":[[{\"motion\":\"49_02\","
                      "\"time_s\":2.0,\"frame\":241,\"view\":1,\"distance\":0.1}]]}\n";
  ASSERT_EQ(Export("--answer " + a + " --handles 0.5 --out " + kTmp + "/answer/a.bvh").status, 0);
  ASSERT_EQ(Export("--motion 49_02 --from 1.5 --to 2.5 --out " + kTmp + "/answer/b.bvh").status, 0);
  EXPECT_EQ(Slurp(kTmp + "/answer/a.bvh"), Slurp(kTmp + "/answer/b.bvh"));

  const std::string s = kTmp + "/answer/sequence.jsonl";
  std::ofstream(s) << "{\"id\":2,\"ok\":true,\"candidates\":[[],[],[]],\"motions\":[{\"motion\":"
                      "\"16_01\",\"cost\":1,\"times_s\":[1.0,null,0.5]},{\"motion\":\"49_02\","
                      "\"cost\":2,\"times_s\":[1.5,2.5]}]}\n";
  ASSERT_EQ(Export("--answer " + s + " --rank 2 --out " + kTmp + "/answer/c.bvh").status, 0);
  EXPECT_EQ(Slurp(kTmp + "/answer/c.bvh"), Slurp(kTmp + "/answer/b.bvh"));
  // Rank 1's null time is skipped: 0.5 s to 1.0 s of 16_01.
  ASSERT_EQ(Export("--answer " + s + " --out " + kTmp + "/answer/d.bvh").status, 0);
  ASSERT_EQ(Export("--motion 16_01 --at 0.5,1.0 --out " + kTmp + "/answer/e.bvh").status, 0);
  EXPECT_EQ(Slurp(kTmp + "/answer/d.bvh"), Slurp(kTmp + "/answer/e.bvh"));
}

TEST(Errors, NameTheProblem) {
  const std::string out = kTmp + "/errors.bvh";
  ToolRun r = Export("--motion 99_99 --out " + out);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("test.sketchmo: no motion 99_99"), std::string::npos) << r.err;
  r = Export("--motion 02_01 --source-dir " + kTmp + " --out " + out);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("motion 02_01: source file 02_01.amc.gz not found (looked for " + kTmp +
                       "/02_01.amc.gz, " + kTmp + "/amc/02_01.amc.gz)"),
            std::string::npos)
      << r.err;
  r = Export("--motion 49_02 --from 500 --to 600 --out " + out);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("motion 49_02: the span 500.000000 s to 600.000000 s lies outside the motion"),
            std::string::npos)
      << r.err;
  const std::string refused = kTmp + "/refused.jsonl";
  std::ofstream(refused) << "{\"id\":3,\"ok\":false,\"error\":\"sketch 1: A leg is missing.\"}\n";
  r = Export("--answer " + refused + " --out " + out);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("the query was refused: sketch 1: A leg is missing."), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(CutBvhText, KeepsTheReferenceFrameAndRefusesAShortFile) {
  const std::string bvh =
      "HIERARCHY\nROOT Hips\n{\n}\nMOTION\nFrames: 4\nFrame Time: 0.1\n0 0\n1 1\n2 2\n3 3\n";
  Result<std::string> cut = exporter::CutBvhText(bvh, "x.bvh", 1, {1, 2});
  ASSERT_TRUE(cut.ok()) << cut.error;
  EXPECT_EQ(*cut.value,
            "HIERARCHY\nROOT Hips\n{\n}\nMOTION\nFrames: 3\nFrame Time: 0.1\n0 0\n2 2\n3 3\n");
  cut = exporter::CutBvhText(bvh, "x.bvh", 1, {1, 3});
  ASSERT_FALSE(cut.ok());
  EXPECT_EQ(cut.error, "x.bvh:0: the file has 4 frames, the cut needs 5");
}

}  // namespace
}  // namespace sketchmo
