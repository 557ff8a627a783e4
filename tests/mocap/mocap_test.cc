// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "core/skeleton/skeleton.h"
#include "tools/mocap/motion.h"
#include "tools/mocap/text.h"

namespace sketchmo::mocap {
namespace {

namespace fs = std::filesystem;

const std::string kData = std::string(SKETCHMO_SOURCE_DIR) + "/tests/data/mocap/";
const std::string kAssets = std::string(SKETCHMO_SOURCE_DIR) + "/assets/cmu/";
constexpr double kCmuUnit = 0.0254 / 0.45;

double Dist(const Point3& a, const Point3& b) {
  return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) +
                   (a.z - b.z) * (a.z - b.z));
}

std::string ReadAll(const std::string& path) {
  std::string text;
  ImportError error;
  EXPECT_TRUE(detail::ReadWholeFile(path, ImportLimits{}, &text, &error)) << error.ToString();
  return text;
}

// A fresh directory per test for generated variants (the fixtures themselves are read-only).
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() /
            ("sketchmo_mocap_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string Write(const std::string& name, const std::string& text) const {
    const std::string p = (path_ / name).string();
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  std::string path() const { return path_.string(); }

 private:
  fs::path path_;
};

std::string ReplaceAll(std::string s, const std::string& from, const std::string& to) {
  size_t pos = 0;
  while ((pos = s.find(from, pos)) != std::string::npos) {
    s.replace(pos, from.size(), to);
    pos += to.size();
  }
  return s;
}

std::string ToCrlf(const std::string& s) {
  return ReplaceAll(ReplaceAll(s, "\r\n", "\n"), "\n", "\r\n");
}

// The first `frames` frames of a BVH text, with the header's frame count fixed up.
std::string BvhPrefix(const std::string& text, int frames) {
  const size_t motion = text.find("MOTION");
  const size_t time = text.find("Frame Time:", motion);
  size_t pos = text.find('\n', time) + 1;
  for (int i = 0; i < frames; ++i) pos = text.find('\n', pos) + 1;
  const size_t frames_at = text.find("Frames:", motion);
  return text.substr(0, frames_at) + "Frames: " + std::to_string(frames) + "\n" +
         text.substr(time, pos - time);
}

// The lines up to (not including) frame `frames + 1` of an AMC text.
std::string AmcPrefix(const std::string& text, int frames) {
  const size_t end = text.find("\n" + std::to_string(frames + 1) + "\n");
  return text.substr(0, end + 1);
}

void ExpectSameMotion(const RawMotion& a, const RawMotion& b) {
  ASSERT_EQ(a.frames.size(), b.frames.size());
  EXPECT_EQ(a.format, b.format);
  EXPECT_EQ(a.fps, b.fps);
  EXPECT_EQ(a.source_frame_offset, b.source_frame_offset);
  EXPECT_EQ(a.bad_frame, b.bad_frame);
  for (size_t f = 0; f < a.frames.size(); ++f)
    for (int j = 0; j < kJointCount; ++j) {
      EXPECT_EQ(a.frames[f][j].x, b.frames[f][j].x) << "frame " << f << " joint " << j;
      EXPECT_EQ(a.frames[f][j].y, b.frames[f][j].y);
      EXPECT_EQ(a.frames[f][j].z, b.frames[f][j].z);
    }
}

RawMotion MustImport(const std::string& path, double fps = 120) {
  Result<RawMotion> r = ImportMotionFile(path, fps);
  EXPECT_TRUE(r.ok()) << r.error;
  return r.ok() ? *r.value : RawMotion{};
}

TEST(MocapAmc, ParsesRealFileWithUnitsAndRootTranslation) {
  const RawMotion r = MustImport(kData + "02_01.amc.gz");
  const RawMotion& m = r;
  EXPECT_EQ(m.id, "02_01");
  EXPECT_EQ(m.subject, 2);
  EXPECT_EQ(m.trial, 1);
  EXPECT_EQ(m.format, "amc");
  EXPECT_EQ(m.fps, 120);
  EXPECT_EQ(m.file_fps, 0);
  EXPECT_EQ(m.source_frame_offset, 0);
  ASSERT_EQ(m.frames.size(), 343u);
  ASSERT_EQ(m.bad_frame.size(), 343u);
  EXPECT_EQ(m.BadFrameCount(), 0);
  // Frame 1's root line: "root 10.4194 16.7048 -30.1003 ..." in ASF units.
  EXPECT_NEAR(m.frames[0][kPelvis].x, 10.4194 * kCmuUnit, 1e-12);
  EXPECT_NEAR(m.frames[0][kPelvis].y, 16.7048 * kCmuUnit, 1e-12);
  EXPECT_NEAR(m.frames[0][kPelvis].z, -30.1003 * kCmuUnit, 1e-12);
  // Y up: the head is above the pelvis, the feet below, in every frame.
  for (const Pose3D& p : m.frames) {
    EXPECT_GT(p[kHead].y, p[kNeck].y);
    EXPECT_GT(p[kNeck].y, p[kPelvis].y);
    EXPECT_LT(p[kLFoot].y, p[kLKnee].y);
    EXPECT_LT(p[kRFoot].y, p[kRKnee].y);
  }
}

TEST(MocapAmc, ReadsCrlfAndCommentedRealFile) {
  // 11_01's AMC and ASF have CRLF endings and an extra '#' line (CMU README).
  const RawMotion r = MustImport(kData + "11_01.amc.gz");
  EXPECT_EQ(r.frames.size(), 597u);
  EXPECT_EQ(r.format, "amc");
}

TEST(MocapAmc, UsesIndexRateAndDefaultsTo120) {
  EXPECT_EQ(MustImport(kAssets + "amc/87_03.amc.gz", 60).fps, 60);
  EXPECT_EQ(MustImport(kData + "02_01.amc.gz", 0).fps, 120);
}

TEST(MocapAmc, RefusesAmcWithoutSkeleton) {
  const Result<RawMotion> r = ImportMotionFile(kData + "noskel/13_29.amc", 120);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error,
            kData + "noskel/13_29.amc:0: no skeleton for subject 13: looked for " + kData +
                "noskel/13.asf and " + kData + "noskel/../asf/13.asf (also .gz)");
}

struct BvhCase {
  std::string path;
  std::string format;
  size_t frames;
  int offset;
  double file_fps;
};

TEST(MocapBvh, ParsesEachNamingConvention) {
  const BvhCase cases[] = {
      {kData + "02_01.bvh.gz", "bvh-motionbuilder", 343, 1, 120},
      {kAssets + "bvh/131_01.bvh.gz", "bvh-3dsmax", 994, 0, 120},
      {kData + "11_01.bvh.gz", "bvh-daz", 597, 1, 120},
      {kAssets + "bvh/16_01.bvh.gz", "bvh-asfnames", 322, 0, 30},
  };
  for (const BvhCase& c : cases) {
    SCOPED_TRACE(c.path);
    const RawMotion r = MustImport(c.path, 120);
    EXPECT_EQ(r.format, c.format);
    EXPECT_EQ(r.frames.size(), c.frames);
    EXPECT_EQ(r.bad_frame.size(), c.frames);
    EXPECT_EQ(r.source_frame_offset, c.offset);
    EXPECT_NEAR(r.file_fps, c.file_fps, 0.01);
    EXPECT_EQ(r.fps, 120);  // the index wins over the header (16_01 says 30)
    for (const Pose3D& p : r.frames) {
      EXPECT_GT(p[kHead].y, p[kPelvis].y);
      EXPECT_LT(p[kLFoot].y, p[kPelvis].y);
    }
  }
  // Without an index rate, the header's.
  EXPECT_NEAR(MustImport(kAssets + "bvh/16_01.bvh.gz", 0).fps, 30, 0.01);
}

// The 12-joint bones that are one rigid segment in every source: forearm and shin. (The others
// span several segments that rotate against each other, e.g. Pelvis->Knee crosses the hip.)
TEST(MocapFormats, RigidBoneLengthsAreConstantOverFrames) {
  const std::string files[] = {kData + "02_01.amc.gz", kAssets + "amc/87_03.amc.gz",
                               kData + "02_01.bvh.gz", kAssets + "bvh/131_01.bvh.gz",
                               kData + "11_01.bvh.gz", kAssets + "bvh/16_01.bvh.gz"};
  const JointPair rigid[] = {
      {kLElbow, kLHand}, {kRElbow, kRHand}, {kLKnee, kLFoot}, {kRKnee, kRFoot}};
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    const RawMotion m = MustImport(f);
    for (const JointPair& b : rigid) {
      const double l0 = Dist(m.frames[0][b.from], m.frames[0][b.to]);
      EXPECT_GT(l0, 0.15);
      EXPECT_LT(l0, 0.6);
      double worst = 0;
      for (const Pose3D& p : m.frames)
        worst = std::max(worst, std::abs(Dist(p[b.from], p[b.to]) - l0));
      EXPECT_LT(worst, 1e-4) << kJointNames[b.from] << "->" << kJointNames[b.to];
    }
  }
  // And they are the ASF's segment lengths: 02.asf lradius 3.35554, ltibia 7.28717 (its
  // direction vectors are printed to 6 digits, so not exactly unit length: 1e-6).
  const RawMotion amc = MustImport(kData + "02_01.amc.gz");
  EXPECT_NEAR(Dist(amc.frames[7][kLElbow], amc.frames[7][kLHand]), 3.35554 * kCmuUnit, 1e-6);
  EXPECT_NEAR(Dist(amc.frames[7][kLKnee], amc.frames[7][kLFoot]), 7.28717 * kCmuUnit, 1e-6);
}

// Largest distance of joint j between two motions of equal length.
double MaxJointError(const RawMotion& a, const RawMotion& b, int j) {
  double worst = 0;
  for (size_t f = 0; f < a.frames.size(); ++f)
    worst = std::max(worst, Dist(a.frames[f][j], b.frames[f][j]));
  return worst;
}

TEST(MocapCrosscheck, MotionBuilderBvhMatchesAmcAfterTposeDrop) {
  const RawMotion amc = MustImport(kData + "02_01.amc.gz");
  const RawMotion bvh = MustImport(kData + "02_01.bvh.gz");
  ASSERT_EQ(amc.frames.size(), bvh.frames.size());
  // Joints below the thorax agree to the BVH's printed precision (5 decimals of ASF units).
  for (int j : {kPelvis, kSpine, kLKnee, kLFoot, kRKnee, kRFoot})
    EXPECT_LT(MaxJointError(amc, bvh, j), 1e-5) << kJointNames[j];  // measured 4.9e-6
  // Above it they sit lower by the thorax, 02.asf: 2.06807 units.
  for (int j : {kNeck, kHead, kLElbow, kLHand, kRElbow, kRHand}) {
    for (size_t f = 0; f < amc.frames.size(); f += 50)
      EXPECT_NEAR(Dist(amc.frames[f][j], bvh.frames[f][j]), 2.06807 * kCmuUnit, 1e-4);
  }
  // With the thorax at zero length in the AMC, all 12 agree.
  ImportOptions no_thorax;
  no_thorax.fps_hint = 120;
  no_thorax.zero_length_bones = {"thorax"};
  const Result<RawMotion> shortened = ImportMotionFile(kData + "02_01.amc.gz", no_thorax);
  ASSERT_TRUE(shortened.ok()) << shortened.error;
  for (int j = 0; j < kJointCount; ++j)
    EXPECT_LT(MaxJointError(*shortened.value, bvh, j), 1e-5) << kJointNames[j];  // measured 4.4e-6
  // Keeping the T-pose frame shifts everything by one: frame 0 is the added pose.
  ImportOptions keep;
  keep.fps_hint = 120;
  keep.keep_tpose_frame = true;
  const RawMotion all = ImportMotionFile(kData + "02_01.bvh.gz", keep).value.value();
  ASSERT_EQ(all.frames.size(), bvh.frames.size() + 1);
  EXPECT_EQ(all.source_frame_offset, 0);
  EXPECT_EQ(all.frames[1][kLHand].x, bvh.frames[0][kLHand].x);
  // The T-pose: arms out level with the shoulders, hands far apart.
  EXPECT_GT(Dist(all.frames[0][kLHand], all.frames[0][kRHand]), 1.2);
}

// Mean over frames of the distance of joint j between two motions, after offsetting b by s frames.
double MeanJointError(const RawMotion& a, const RawMotion& b, int j, int s = 0) {
  double sum = 0;
  int n = 0;
  for (size_t f = 5; f + 5 < a.frames.size(); ++f, ++n)
    sum += Dist(a.frames[f][j], b.frames[f + s][j]);
  return sum / n;
}

TEST(MocapCrosscheck, DazBvhIsCloseToAmcAfterReferenceFrameDrop) {
  const RawMotion amc = MustImport(kData + "11_01.amc.gz");
  const RawMotion daz = MustImport(kData + "11_01.bvh.gz");
  ASSERT_EQ(amc.frames.size(), daz.frames.size());
  // Retargeted onto another figure: centimetres apart everywhere, hands the most (measured means
  // 0.023 to 0.096 m, see FORMATS.md).
  for (int j : {kPelvis, kSpine, kNeck, kHead})
    EXPECT_LT(MeanJointError(amc, daz, j), 0.05) << kJointNames[j];
  for (int j = 0; j < kJointCount; ++j)
    EXPECT_LT(MeanJointError(amc, daz, j), 0.10) << kJointNames[j];
  // Frame 0 is a reference pose: with it kept, the file's frame k+1 is the AMC's frame k.
  ImportOptions keep;
  keep.fps_hint = 120;
  keep.keep_tpose_frame = true;
  const RawMotion all = ImportMotionFile(kData + "11_01.bvh.gz", keep).value.value();
  ASSERT_EQ(all.frames.size(), amc.frames.size() + 1);
  double aligned = 0, unaligned = 0;
  for (int j = 1; j < kJointCount; ++j) {
    aligned += MeanJointError(amc, all, j, 1);
    unaligned += MeanJointError(amc, all, j, 0);
  }
  EXPECT_LT(aligned, unaligned);
  EXPECT_GT(Dist(all.frames[0][kLHand], all.frames[0][kRHand]), 1.2);  // arms spread
}

TEST(MocapVariants, CrlfTabsAndCommentsReadTheSame) {
  TempDir dir;
  const std::string amc = AmcPrefix(ReadAll(kData + "02_01.amc.gz"), 20);
  const std::string asf = ReadAll(kData + "02.asf");
  dir.Write("02.asf", asf);
  const RawMotion plain = MustImport(dir.Write("02_01.amc", amc));
  ASSERT_EQ(plain.frames.size(), 20u);

  TempDir variant;
  std::string commented =
      ReplaceAll(amc, ":FULLY-SPECIFIED\n", "# a comment line\n:FULLY-SPECIFIED\n");
  commented = ReplaceAll(commented, "\n7\n", "\n# between frames\n7\n");
  variant.Write("02.asf", ToCrlf(ReplaceAll(asf, ":bonedata\n", "# comment\n:bonedata\n")));
  ExpectSameMotion(plain, MustImport(variant.Write("02_01.amc", ToCrlf(commented))));

  const std::string bvh = BvhPrefix(ReadAll(kData + "02_01.bvh.gz"), 30);
  const RawMotion bvh_plain = MustImport(dir.Write("02_01.bvh", bvh));
  ASSERT_EQ(bvh_plain.frames.size(), 29u);
  // Mixed endings (CRLF in the hierarchy only), tabs for spaces in the motion block.
  const size_t motion = bvh.find("MOTION");
  const std::string mixed =
      ToCrlf(bvh.substr(0, motion)) + ReplaceAll(bvh.substr(motion), " ", "\t");
  ExpectSameMotion(bvh_plain, MustImport(variant.Write("02_01.bvh", mixed)));
}

TEST(MocapVariants, GzipAndPlainGiveIdenticalResults) {
  TempDir dir;
  dir.Write("02.asf", ReadAll(kData + "02.asf"));
  ExpectSameMotion(MustImport(kData + "02_01.amc.gz"),
                   MustImport(dir.Write("02_01.amc", ReadAll(kData + "02_01.amc.gz"))));
  ExpectSameMotion(MustImport(kData + "11_01.bvh.gz"),
                   MustImport(dir.Write("11_01.bvh", ReadAll(kData + "11_01.bvh.gz"))));
}

TEST(MocapBadFrames, RootAtOriginIsFlagged) {
  const RawMotion m07 = MustImport(kAssets + "bvh/07_12.bvh.gz");
  EXPECT_EQ(m07.BadFrameCount(), 1);
  EXPECT_TRUE(m07.bad_frame[0]);
  const RawMotion m09 = MustImport(kAssets + "bvh/09_10.bvh.gz");
  EXPECT_EQ(m09.BadFrameCount(), 4);
  for (int f = 0; f < 4; ++f) EXPECT_TRUE(m09.bad_frame[f]) << f;
  EXPECT_FALSE(m09.bad_frame[4]);
}

struct BadCase {
  std::string name;      // file name to write
  std::string text;      // its content
  std::string expected;  // error text after "<path>:"
};

TEST(MocapErrors, MalformedInputsSayFileLineWhat) {
  TempDir dir;
  const std::string bvh = BvhPrefix(ReadAll(kData + "02_01.bvh.gz"), 4);
  const std::string amc = AmcPrefix(ReadAll(kData + "02_01.amc.gz"), 3);
  dir.Write("02.asf", ReadAll(kData + "02.asf"));
  // Line numbers: the 02_01 BVH hierarchy ends at line 184, MOTION 185, frames from 188.
  // Drop the last value of the last frame (line 191, the file's frame 3).
  std::string bad_count = bvh.substr(0, bvh.size() - 1);
  bad_count = bad_count.substr(0, bad_count.find_last_of(' ')) + "\n";
  const std::vector<BadCase> cases = {
      {"02_01.bvh", bvh.substr(0, bvh.size() - 300),  // cut inside the last frame
       "191: frame 3 has "},
      {"02_02.bvh", bad_count, "191: frame 3 has 95 values, the hierarchy has 96 channels"},
      {"02_03.bvh", ReplaceAll(bvh, "Frames: 4", "Frames: 6"),
       "191: truncated: the header says 6 frames, the file has 4"},
      {"02_04.bvh", ReplaceAll(bvh, "JOINT Spine1", "JOINT Spine9"),
       "2: joint names match no known BVH convention (nearest bvh-motionbuilder, lacks Spine1)"},
      {"02_05.bvh", ReplaceAll(bvh, "OFFSET 0.01021 2.06436", "OFFSET 0.01021 2.06x36"),
       "74: bad number '2.06x36'"},
      {"02_06.bvh",
       ReplaceAll(bvh, "CHANNELS 3 Zrotation Yrotation Xrotation\n\t\tJOINT LeftUpLeg",
                  "CHANNELS 3 Zrotation Yrotation Wrotation\n\t\tJOINT LeftUpLeg"),
       "9: unknown channel 'Wrotation'"},
      // Without the hierarchy's closing brace (line 184).
      {"02_07.bvh", bvh.substr(0, bvh.find("}\nMOTION")), "183: file ends inside joint 'Hips'"},
      {"02_08.bvh", "", "0: expected HIERARCHY"},
      {"02_11.amc", ReplaceAll(amc, "root 10.4194 16.7048", "root 10.4194 1b.7048"),
       "5: bad number '1b.7048'"},
      {"02_12.amc", ReplaceAll(amc, "\nrradius 46.2257\n", "\nrradius 46.2257 1.0\n"),
       "14: segment 'rradius' has 2 values, the ASF gives it 1 dofs"},
      {"02_13.amc", ReplaceAll(amc, "\nthorax ", "\nthorakz "),
       "8: unknown segment 'thorakz' (not in " + dir.path() + "/02.asf)"},
      {"02_14.amc", amc.substr(0, amc.rfind("\nrfemur")) + "\n",
       "64: frame lists 21 segments, the ASF needs 29"},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = dir.Write(c.name, c.text);
    const Result<RawMotion> r = ImportMotionFile(path, 120);
    ASSERT_FALSE(r.ok());
    const std::string got = r.error;
    EXPECT_EQ(got.substr(0, path.size() + 1 + c.expected.size()), path + ":" + c.expected);
  }
  // Files that cannot be read or named.
  EXPECT_EQ(ImportMotionFile(dir.path() + "/03_01.bvh", 0).error,
            dir.path() + "/03_01.bvh:0: cannot open: No such file or directory");
  // Any name is read (FORMATS.md "Files and names"): a missing walk.bvh is only missing.
  EXPECT_EQ(ImportMotionFile(dir.path() + "/walk.bvh", 0).error,
            dir.path() + "/walk.bvh:0: cannot open: No such file or directory");
  std::string raw;
  {
    std::ifstream in(kData + "02_01.bvh.gz", std::ios::binary);
    raw.assign(std::istreambuf_iterator<char>(in), {});
  }
  EXPECT_EQ(ImportMotionFile(dir.Write("04_01.bvh.gz", raw.substr(0, raw.size() / 2)), 0)
                .error,
            dir.path() + "/04_01.bvh.gz:0: gzip stream is truncated or corrupt");
  // An ASF that lacks a bone the 12 joints need.
  TempDir other;
  other.Write("02.asf", ReplaceAll(ReadAll(kData + "02.asf"), "name lradius", "name lradiuz"));
  const Result<RawMotion> no_bone = ImportMotionFile(other.Write("02_01.amc", amc), 120);
  ASSERT_FALSE(no_bone.ok());
  EXPECT_NE(no_bone.error.find("02.asf:"), std::string::npos);
  EXPECT_NE(no_bone.error.find("lradius"), std::string::npos) << no_bone.error;
}

// Cut anywhere, a file is refused or read, never a crash (run under the sanitizers too).
TEST(MocapErrors, TruncatedAnywhereNeverCrashes) {
  TempDir dir;
  const std::string asf = ReadAll(kData + "02.asf");
  const std::string amc = AmcPrefix(ReadAll(kData + "02_01.amc.gz"), 3);
  const std::string bvh = BvhPrefix(ReadAll(kData + "02_01.bvh.gz"), 3);
  int refused = 0, cases = 0;
  for (size_t cut = 0; cut < asf.size(); cut += 97, ++cases) {
    dir.Write("02.asf", asf.substr(0, cut));
    refused += ImportMotionFile(dir.Write("02_01.amc", amc), 120).ok() ? 0 : 1;
  }
  dir.Write("02.asf", asf);
  for (size_t cut = 0; cut < amc.size(); cut += 31, ++cases)
    refused += ImportMotionFile(dir.Write("02_01.amc", amc.substr(0, cut)), 120).ok() ? 0 : 1;
  for (size_t cut = 0; cut < bvh.size(); cut += 53, ++cases)
    refused += ImportMotionFile(dir.Write("02_01.bvh", bvh.substr(0, cut)), 120).ok() ? 0 : 1;
  // Nearly every cut is refused; a cut that happens to end a frame or bone list may read.
  EXPECT_GT(refused, cases * 9 / 10);
}

TEST(MocapIndex, LoadsCmuIndex) {
  const Result<MotionIndex> loaded = LoadMotionIndex(kAssets + "index.csv");
  ASSERT_TRUE(loaded.ok()) << loaded.error;
  const MotionIndex& index = *loaded.value;
  EXPECT_EQ(index.entries.size(), 2435u);
  const IndexEntry* e = index.Find(87, 3);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->fps, 60);
  EXPECT_EQ(e->description, "Backflip");
  ASSERT_NE(index.Find(1, 1), nullptr);
  EXPECT_EQ(index.Find(1, 1)->description, "playground - forward jumps, turn around");
  EXPECT_EQ(index.Find(16, 1)->fps, 120);
  EXPECT_EQ(index.Find(999, 1), nullptr);

  TempDir dir;
  const std::string bad =
      dir.Write("index.csv",
                "\"Subject\",\"Trial #\",\"Motion "
                "Description\",\"framerate\"\n1,1,\"walk\",120\n1,x,\"run\",120\n");
  EXPECT_EQ(LoadMotionIndex(bad).error, bad + ":3: bad subject or trial number");
}

// CMU's own frame counts (trials.csv of the BVH release, rows for the shipped trials) equal what
// we import for every format: evidence for the T-pose rule of each convention.
TEST(MocapCorpus, FrameCountsMatchCmuTrialList) {
  const std::string csv = ReadAll(kData + "trials_shipped.csv");
  detail::LineCursor lines(csv);
  std::string_view line;
  lines.Next(&line);  // header
  int checked = 0;
  while (lines.Next(&line)) {
    // "02/02_01.bvh,343,0.0083333,2.85"
    const std::string row(line);
    const std::string id = row.substr(row.find('/') + 1, row.find('.') - row.find('/') - 1);
    const int frames = std::stoi(row.substr(row.find(',') + 1));
    std::string path = kAssets + "amc/" + id + ".amc.gz";
    if (!fs::exists(path)) path = kAssets + "bvh/" + id + ".bvh.gz";
    SCOPED_TRACE(path);
    EXPECT_EQ(static_cast<int>(MustImport(path).frames.size()), frames);
    ++checked;
  }
  EXPECT_EQ(checked, 82);
}

// FNV-1a 64 over the exact bits of every imported joint, frame flag, rate and format of the
// given files, in order.
std::string ImportHash(const std::vector<std::string>& files) {
  std::uint64_t h = 1469598103934665603ull;
  auto add = [&h](const void* data, size_t n) {
    const unsigned char* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  };
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    const Result<RawMotion> r = ImportMotionFile(f, 0);
    EXPECT_TRUE(r.ok()) << r.error;
    if (!r.ok()) return "import failed";
    const RawMotion& m = *r.value;
    add(m.format.data(), m.format.size());
    add(&m.fps, sizeof m.fps);
    add(&m.file_fps, sizeof m.file_fps);
    add(&m.source_frame_offset, sizeof m.source_frame_offset);
    for (size_t i = 0; i < m.frames.size(); ++i) {
      const bool bad = m.bad_frame[i];
      add(&bad, 1);
      for (const Point3& p : m.frames[i]) {
        add(&p.x, sizeof p.x);
        add(&p.y, sizeof p.y);
        add(&p.z, sizeof p.z);
      }
    }
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

// The ids of trials_shipped.csv's rows, in file order ("02/02_01.bvh,..." -> "02_01").
std::vector<std::string> ShippedTrialIds() {
  const std::string csv = ReadAll(kData + "trials_shipped.csv");
  detail::LineCursor lines(csv);
  std::string_view line;
  lines.Next(&line);  // header
  std::vector<std::string> ids;
  while (lines.Next(&line)) {
    const std::string row(line);
    ids.push_back(row.substr(row.find('/') + 1, row.find('.') - row.find('/') - 1));
  }
  return ids;
}

// The first constant was taken from the importers over the first 40 shipped trials (the
// corpus before issue 14 grew it; they are the first 40 rows of trials_shipped.csv) before
// the hostile-input limits and value checks (issue 16) were added: real data must import bit
// for bit as before. The second covers the whole shipped corpus, taken when it grew to 82
// trials, so a change in how any shipped file imports shows.
TEST(MocapCorpus, ShippedCorpusImportsBitIdentically) {
  std::vector<std::string> files;
  for (const char* sub : {"amc", "bvh"})
    for (const auto& e : fs::directory_iterator(kAssets + sub)) files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  const std::vector<std::string> ids = ShippedTrialIds();
  ASSERT_GE(ids.size(), 40u);
  const std::set<std::string> first40(ids.begin(), ids.begin() + 40);
  std::vector<std::string> original;
  for (const std::string& f : files) {
    const std::string name = fs::path(f).filename().string();
    if (first40.count(name.substr(0, name.find('.')))) original.push_back(f);
  }
  EXPECT_EQ(original.size(), 40u);
  EXPECT_EQ(ImportHash(original), "eb62ff0a3b1053c6");
  EXPECT_EQ(ImportHash(files), "9b654914b55b6707") << files.size() << " files";
}

// Every shipped motion imports, has an index entry, and the whole corpus parses quickly.
TEST(MocapCorpus, ShippedCorpusImportsFast) {
  const Result<MotionIndex> loaded = LoadMotionIndex(kAssets + "index.csv");
  ASSERT_TRUE(loaded.ok()) << loaded.error;
  const MotionIndex& index = *loaded.value;
  std::vector<std::string> files;
  for (const char* sub : {"amc", "bvh"})
    for (const auto& e : fs::directory_iterator(kAssets + sub)) files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 30u);
  std::set<std::string> formats;
  double bytes = 0;
  size_t frames = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    const Result<RawMotion> first = ImportMotionFile(f, 0);
    ASSERT_TRUE(first.ok()) << first.error;
    const IndexEntry* e = index.Find(first.value->subject, first.value->trial);
    ASSERT_NE(e, nullptr);
    formats.insert(first.value->format);
    frames += first.value->frames.size();
    bytes += static_cast<double>(ReadAll(f).size());
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(formats, (std::set<std::string>{"amc", "bvh-3dsmax", "bvh-asfnames", "bvh-daz",
                                            "bvh-motionbuilder"}));
  std::printf(
      "corpus: %zu files, %.1f MB uncompressed, %zu frames in %.2f s (includes a second "
      "inflate per file for the byte count)\n",
      files.size(), bytes / 1e6, frames, seconds);
  EXPECT_LT(seconds, 20.0);
}

}  // namespace
}  // namespace sketchmo::mocap
