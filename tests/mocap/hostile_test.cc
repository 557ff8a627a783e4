// SPDX-License-Identifier: MIT
// Hostile and damaged motion files under the default limits (issue 16): each is refused with
// "PATH:LINE: what", never a crash, a hang, an allocation the file cannot justify, or a joint
// that is not finite. Only ImportMotionFile(path, fps) is used, so this file also builds
// against the importers before the fix, to show each case failing there.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/skeleton/skeleton.h"
#include "tests/mocap/test_files.h"
#include "tools/mocap/motion.h"

namespace sketchmo::mocap {
namespace {

using test::Slurp;

const std::string& kMocap = test::kMocapData;
const std::string& kBuilder = test::kBuilderData;

class TempDir : public test::TempDir {
 public:
  TempDir() : test::TempDir("sketchmo_hostile") {}
};

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

// The error of importing `text` written as `name`, with the directory stripped: "NAME:LINE: what".
std::string ErrorOf(const TempDir& dir, const std::string& name, const std::string& text) {
  const std::string path = dir.Write(name, text);
  const Result<RawMotion> r = ImportMotionFile(path, 0);
  if (r.ok()) return "imported " + std::to_string(r.value->frames.size()) + " frames";
  return dir.Stripped(r.error);
}

// tests/data/builder/90_01.bvh: a 6-frame MotionBuilder BVH, 96 channels; MOTION on line 185,
// Frames: 186, Frame Time: 187, frames on lines 188 to 193.
const std::string& Bvh() {
  static const std::string text = Slurp(kBuilder + "90_01.bvh");
  return text;
}

TEST(MocapHostile, BvhFrameCountBeyondTheFileIsRefusedBeforeAllocating) {
  TempDir dir;
  // Before the fix: std::bad_alloc from reserve(), which aborted the whole build.
  EXPECT_EQ(ErrorOf(dir, "91_01.bvh", Replace(Bvh(), "Frames: 6", "Frames: 2147483647")),
            "91_01.bvh:186: the header claims 2147483647 frames of 96 values, which need at "
            "least 412316860223 bytes; the file has 3957 after the header");
  // A claim the file could hold is left to the frame loop ("truncated").
  EXPECT_EQ(ErrorOf(dir, "91_02.bvh", Replace(Bvh(), "Frames: 6", "Frames: 7")),
            "91_02.bvh:193: truncated: the header says 7 frames, the file has 6");
}

TEST(MocapHostile, BvhFrameTimeMustBeSane) {
  TempDir dir;
  const std::string why = " s is outside the accepted 0.0001 to 1 s";
  // Before the fix 1e300 imported (file_fps 1e-300) and then failed the build; 0 imported as
  // "rate unknown"; 1e-9 gave a billion frames per second.
  for (const char* t : {"1e300", "0", "1e-9", "2", "-0.0083333"})
    EXPECT_EQ(ErrorOf(dir, "91_03.bvh",
                      Replace(Bvh(), "Frame Time: .0083333", std::string("Frame Time: ") + t)),
              "91_03.bvh:187: frame time " + std::string(t) + why);
  EXPECT_EQ(ErrorOf(dir, "91_03.bvh", Replace(Bvh(), "Frame Time: .0083333", "Frame Time: nan")),
            "91_03.bvh:187: bad frame time 'nan'");
}

TEST(MocapHostile, HugeValuesNeverBecomeInfiniteJoints) {
  TempDir dir;
  // Before the fix each of these imported, with joints at inf or NaN.
  EXPECT_EQ(
      ErrorOf(dir, "91_04.bvh",
              Replace(Bvh(), "OFFSET 1.65674 -1.80282 0.62477", "OFFSET 1e308 -1.80282 0.62477")),
      "91_04.bvh:12: offset 1e308 is out of range (|v| <= 1e6)");
  const size_t frame0 = Bvh().find('\n', Bvh().find("Frame Time")) + 1;
  std::string big_value = Bvh();
  big_value.replace(frame0, big_value.find(' ', frame0) - frame0, "-1e308");  // Hips X, frame 0
  EXPECT_EQ(ErrorOf(dir, "91_05.bvh", big_value),
            "91_05.bvh:188: value -1e308 is out of range (|v| <= 1e6)");
  EXPECT_EQ(ErrorOf(dir, "91_06.bvh", Replace(Bvh(), "OFFSET 1.65674", "OFFSET 1e400")),
            "91_06.bvh:12: bad number '1e400'");

  dir.Write("02.asf", Slurp(kMocap + "02.asf"));
  std::string amc = Slurp(kMocap + "02_01.amc.gz");
  amc = amc.substr(0, amc.find("\n3\n") + 1);  // frames 1 and 2
  EXPECT_EQ(ErrorOf(dir, "02_01.amc", Replace(amc, "root 10.4194", "root 1e308")),
            "02_01.amc:5: value 1e308 is out of range (|v| <= 1e6)");
  TempDir asf_dir;
  const std::string asf = Slurp(kMocap + "02.asf");
  asf_dir.Write("02_01.amc", amc);
  auto asf_error = [&](const std::string& text) {
    asf_dir.Write("02.asf", text);
    const Result<RawMotion> r = ImportMotionFile(asf_dir.path() + "/02_01.amc", 0);
    return r.ok() ? std::string("imported") : r.error.substr(asf_dir.path().size() + 1);
  };
  EXPECT_EQ(asf_error(Replace(asf, "length 2.52691", "length 1e308")),
            "02.asf:22: value 1e308 is out of range (|v| <= 1e6)");
  EXPECT_EQ(asf_error(Replace(asf, "length 2.52691", "length -2.52691")),
            "02.asf:22: negative bone length in bone 'lhipjoint'");
  EXPECT_EQ(asf_error(Replace(asf, "length 0.45", "length 1e-300")),
            "02.asf:7: bad length unit '1e-300' (0.001 to 1000)");
}

// A file whose numbers are each in range but whose joints land absurdly far out: refused at
// the frame, after the kinematics.
TEST(MocapHostile, JointsFarOutAreRefusedAtTheirFrame) {
  TempDir dir;
  // Frame 1 (line 189): frame 0 is the T-pose this convention drops unseen.
  const size_t frame1 = Bvh().find('\n', Bvh().find('\n', Bvh().find("Frame Time")) + 1) + 1;
  std::string far = Bvh();
  far.replace(frame1, far.find(' ', frame1) - frame1, "900000");  // Hips X, in 0.056 m units
  EXPECT_EQ(ErrorOf(dir, "91_07.bvh", far),
            "91_07.bvh:189: frame 1: joint Pelvis lies 50800 m from the origin on an axis, over "
            "10000 m");
}

TEST(MocapHostile, AsfHierarchyCyclesAndSelfParents) {
  TempDir dir;
  std::string amc = Slurp(kMocap + "02_01.amc.gz");
  dir.Write("02_01.amc", amc.substr(0, amc.find("\n3\n") + 1));
  const std::string asf = Slurp(kMocap + "02.asf");
  auto error = [&](const std::string& text) {
    dir.Write("02.asf", text);
    const Result<RawMotion> r = ImportMotionFile(dir.path() + "/02_01.amc", 0);
    return r.ok() ? std::string("imported") : r.error.substr(dir.path().size() + 1);
  };
  // lowerback taken from the root and hung under upperneck, its own descendant.
  EXPECT_EQ(
      error(Replace(Replace(asf, "root lhipjoint rhipjoint lowerback", "root lhipjoint rhipjoint"),
                    "lowerback upperback", "lowerback upperback\n    upperneck lowerback")),
      "02.asf:0: ASF hierarchy has a cycle (through bone 'lowerback')");
  EXPECT_EQ(
      error(Replace(Replace(asf, "root lhipjoint rhipjoint lowerback", "root lhipjoint rhipjoint"),
                    "lowerback upperback", "lowerback lowerback upperback")),
      "02.asf:0: ASF hierarchy has a cycle (through bone 'lowerback')");
  EXPECT_EQ(error(Replace(asf, "lfemur ltibia", "lfemur ltibia\n    rfemur ltibia")),
            "02.asf:317: bone 'ltibia' has two parents");
}

// Many bones: refused at the joint limit (1000 by default). Before the fix a 5000-bone ASF
// was read with a quadratic name search and a quadratic parent-first ordering; 10^5 bones
// chained in reverse order ran for hours.
TEST(MocapHostile, TooManyBonesAreRefused) {
  TempDir dir;
  std::string amc = Slurp(kMocap + "02_01.amc.gz");
  dir.Write("02_01.amc", amc.substr(0, amc.find("\n3\n") + 1));
  std::string asf = Slurp(kMocap + "02.asf");
  std::string extra, chain = "\n    root x0";
  for (int i = 0; i < 5000; ++i) {
    extra += "  begin\n     name x" + std::to_string(i) +
             "\n     direction 0 1 0\n     length 1\n  end\n";
    if (i > 0) chain += "\n    x" + std::to_string(i - 1) + " x" + std::to_string(i);
  }
  asf = Replace(asf, ":hierarchy", extra + ":hierarchy");
  asf = Replace(asf, "root lhipjoint rhipjoint lowerback",
                "root lhipjoint rhipjoint lowerback" + chain);
  dir.Write("02.asf", asf);
  const Result<RawMotion> r = ImportMotionFile(dir.path() + "/02_01.amc", 0);
  ASSERT_FALSE(r.ok());
  // 30 CMU bones, so x970 is the 1001st; its block ends on line 311 + 5 * 971.
  EXPECT_EQ(r.error.substr(dir.path().size() + 1),
            "02.asf:5166: more bones than the limit of 1000 (--max-joints)");
}

// Deep BVH nesting: refused at the depth limit (128), read without recursion. Joint j_i opens
// on line 6 + 4i; j127 would be the 129th joint of the chain.
TEST(MocapHostile, DeepBvhNestingIsRefusedWithoutRecursion) {
  TempDir dir;
  std::string deep =
      "HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 3 Xposition Yposition Zposition\n";
  for (int i = 0; i < 100000; ++i)
    deep += "JOINT j" + std::to_string(i) + "\n{\nOFFSET 0 1 0\nCHANNELS 0\n";
  EXPECT_EQ(ErrorOf(dir, "91_08.bvh", deep),
            "91_08.bvh:514: hierarchy deeper than the limit of 128 joints (--max-depth)");
}

TEST(MocapHostile, BinaryBytesAndLongLines) {
  TempDir dir;
  std::string nul = Bvh();
  nul[nul.find("CHANNELS 3")] = '\0';
  // Before the fix: "expected 'CHANNELS', found ''" (the NUL cut the message short).
  EXPECT_EQ(ErrorOf(dir, "91_09.bvh", nul),
            "91_09.bvh:9: NUL byte in the text (a binary or damaged file)");
  std::string long_line = Bvh();
  long_line.insert(long_line.find("HIERARCHY") + 9, std::string(2u << 20, ' '));
  EXPECT_EQ(ErrorOf(dir, "91_10.bvh", long_line),
            "91_10.bvh:1: line of 2097161 bytes, over the limit of 1048576 (--max-line-bytes)");
  // Bytes outside printable ASCII are escaped and long tokens cut in messages.
  EXPECT_EQ(ErrorOf(dir, "91_11.bvh",
                    Replace(Bvh(), "OFFSET 1.65674", "OFFSET \xff\xfe" + std::string(60, '7'))),
            "91_11.bvh:12: bad number '\\xff\\xfe" + std::string(38, '7') + "...'");
}

TEST(MocapHostile, CrlfFilesReadLikeLf) {
  TempDir dir;
  std::string crlf;
  for (char c : Bvh()) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  const Result<RawMotion> lf = ImportMotionFile(dir.Write("90_01.bvh", Bvh()), 0);
  const Result<RawMotion> cr = ImportMotionFile(dir.Write("90_02.bvh", crlf), 0);
  ASSERT_TRUE(lf.ok() && cr.ok());
  ASSERT_EQ(lf.value->frames.size(), 5u);
  EXPECT_EQ(cr.value->frames.size(), 5u);
  EXPECT_EQ(cr.value->frames[4][kRHand].x, lf.value->frames[4][kRHand].x);
  // A CRLF file keeps its line numbers in errors.
  EXPECT_EQ(ErrorOf(dir, "90_03.bvh", Replace(crlf, "OFFSET 1.65674", "OFFSET 1e308")),
            "90_03.bvh:12: offset 1e308 is out of range (|v| <= 1e6)");
}

TEST(MocapHostile, ChannelCountsAndMissingSections) {
  TempDir dir;
  const std::string header = "HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\n";
  EXPECT_EQ(ErrorOf(dir, "92_01.bvh", header + "CHANNELS -1\n}\n"),
            "92_01.bvh:5: bad channel count '-1' (0 to 6)");
  EXPECT_EQ(ErrorOf(dir, "92_02.bvh", header + "CHANNELS 99999999999\n}\n"),
            "92_02.bvh:5: bad channel count '99999999999' (0 to 6)");
  EXPECT_EQ(ErrorOf(dir, "92_03.bvh", Replace(Bvh(), "MOTION", "")),
            "92_03.bvh:186: expected MOTION after the hierarchy");
  EXPECT_EQ(ErrorOf(dir, "92_04.bvh", Replace(Bvh(), "Frames: 6", "Frames: -5")),
            "92_04.bvh:186: bad frame count '-5'");
  EXPECT_EQ(ErrorOf(dir, "92_05.bvh", Bvh().substr(0, Bvh().find("MOTION"))),
            "92_05.bvh:184: expected MOTION after the hierarchy");
  EXPECT_EQ(ErrorOf(dir, "92_06.bvh", Replace(Bvh(), "JOINT LeftUpLeg", "JOINT LHipJoint")),
            "92_06.bvh:10: joint 'LHipJoint' defined twice");
  // A hierarchy without any channel has nothing to animate.
  std::string still = Bvh();
  for (size_t at;
       (at = still.find("CHANNELS 3 Zrotation Yrotation Xrotation")) != std::string::npos;)
    still.replace(at, 40, "CHANNELS 0");
  still = Replace(still, "CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation",
                  "CHANNELS 0");
  EXPECT_EQ(ErrorOf(dir, "92_07.bvh", still), "92_07.bvh:2: the hierarchy has no channels");
}

// A FIFO where a motion file or its skeleton is expected: refused at once. Before the fix the
// reader blocked in fopen() forever.
TEST(MocapHostile, FifosAreRefusedNotWaitedOn) {
  TempDir dir;
  const std::string fifo = dir.path() + "/93_01.bvh";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(ImportMotionFile(fifo, 0).error, fifo + ":0: is a FIFO, not a regular file");
  const std::string asf = dir.path() + "/02.asf";
  ASSERT_EQ(::mkfifo(asf.c_str(), 0600), 0);
  std::string amc = Slurp(kMocap + "02_01.amc.gz");
  EXPECT_EQ(ImportMotionFile(dir.Write("02_01.amc", amc.substr(0, amc.find("\n3\n") + 1)), 0).error,
            asf + ":0: is a FIFO, not a regular file");
}

}  // namespace
}  // namespace sketchmo::mocap
