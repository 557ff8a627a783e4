// SPDX-License-Identifier: MIT
// Each ImportLimits field (FORMATS.md "Limits"), lowered below a real file's needs: the file
// is refused with PATH:LINE, the limit and its sketchmo-build flag; at the default it reads.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "tests/mocap/test_files.h"
#include "tools/mocap/motion.h"

namespace sketchmo::mocap {
namespace {

namespace fs = std::filesystem;

using test::GzipMember;
using test::Slurp;

const std::string& kMocap = test::kMocapData;
const std::string kBvh = test::kBuilderData + "90_01.bvh";

class Limits : public ::testing::Test {
 protected:
  std::string Write(const std::string& name, const std::string& bytes) {
    return dir_.Write(name, bytes);
  }
  // "NAME:LINE: what" with the folder stripped, or "ok N" with the frame count.
  std::string Import(const std::string& path) {
    const Result<RawMotion> r = ImportMotionFile(path, options_);
    if (r.ok()) return "ok " + std::to_string(r.value->frames.size());
    return dir_.Stripped(r.error);
  }
  // 02_01.amc with its first `frames` frames, beside 02.asf.
  std::string Amc(int frames) {
    Write("02.asf", Slurp(kMocap + "02.asf"));
    const std::string amc = Slurp(kMocap + "02_01.amc.gz");
    std::string next_frame = "\n";
    next_frame += std::to_string(frames + 1);
    next_frame += '\n';
    return Write("02_01.amc", amc.substr(0, amc.find(next_frame) + 1));
  }

  test::TempDir dir_{"sketchmo_limits"};
  ImportOptions options_;
};

TEST_F(Limits, FileSize) {
  const std::string bvh = Write("90_01.bvh", Slurp(kBvh));
  EXPECT_EQ(Import(bvh), "ok 5");
  options_.limits.max_file_bytes = 8074;
  EXPECT_EQ(Import(bvh), "90_01.bvh:0: 8075 bytes, over the limit of 8074 (--max-file-mb)");
}

// Concatenated members inflate as one text; a bomb stops at the bound without inflating on.
TEST_F(Limits, GzipMembersAndBombs) {
  const std::string text = Slurp(kBvh);
  const std::string two =
      Write("90_02.bvh.gz", GzipMember(text.substr(0, 3000)) + GzipMember(text.substr(3000)));
  EXPECT_EQ(Import(two), "ok 5");
  // 100 members of 1 MiB of spaces after the header: 100 MiB from 100 kB.
  const std::string member = GzipMember(std::string(1 << 20, ' '));
  std::string bomb = GzipMember(text.substr(0, text.find("MOTION")));
  for (int i = 0; i < 100; ++i) bomb += member;
  const std::string path = Write("90_03.bvh.gz", bomb);
  EXPECT_LT(fs::file_size(path), 200000u);
  options_.limits.max_inflated_bytes = 8u << 20;
  EXPECT_EQ(Import(path),
            "90_03.bvh.gz:0: gzip stream inflates past the limit of 8388608 bytes "
            "(--max-inflated-mb)");
  EXPECT_EQ(Import(Write("90_04.bvh.gz", "not gzip at all")),
            "90_04.bvh.gz:0: gzip stream is truncated or corrupt");
}

TEST_F(Limits, LineLength) {
  const std::string bvh = Write("90_01.bvh", Slurp(kBvh));
  options_.limits.max_line_bytes = 600;  // the hierarchy's lines are short, frame lines not
  // Frame 0 (line 188) is the T-pose, all zeros and short; frame 1 is 748 bytes.
  EXPECT_EQ(Import(bvh),
            "90_01.bvh:189: line of 748 bytes, over the limit of 600 (--max-line-bytes)");
}

TEST_F(Limits, Joints) {
  options_.limits.max_joints = 20;
  EXPECT_EQ(Import(Write("90_01.bvh", Slurp(kBvh))),
            "90_01.bvh:107: more joints than the limit of 20 (--max-joints)");
  // The 21st ASF bone (lhand) ends on line 224.
  EXPECT_EQ(Import(Amc(2)), "02.asf:224: more bones than the limit of 20 (--max-joints)");
}

TEST_F(Limits, Depth) {
  options_.limits.max_depth = 5;
  EXPECT_EQ(Import(Write("90_01.bvh", Slurp(kBvh))),
            "90_01.bvh:22: hierarchy deeper than the limit of 5 joints (--max-depth)");
  // Hips, LHipJoint, LeftUpLeg, LeftLeg, LeftFoot: LeftToeBase (line 22) is the sixth. In the
  // ASF: root, lhipjoint, lfemur, ltibia, lfoot; ltoes (its block begins on line 55) is sixth.
  EXPECT_EQ(Import(Amc(2)),
            "02.asf:55: bone 'ltoes' is 6 joints deep, over the limit of 5 "
            "(--max-depth)");
  options_.limits.max_depth = 9;  // root ... lhand, lfingers: CMU's deepest chain is 10
  EXPECT_EQ(Import(Amc(2)),
            "02.asf:225: bone 'lfingers' is 10 joints deep, over the limit of 9 (--max-depth)");
  options_.limits.max_depth = 10;
  EXPECT_EQ(Import(Amc(2)), "ok 2");
}

TEST_F(Limits, Channels) {
  // Hips 6, two legs 15 each, LowerBack, Spine, Spine1, Neck 3 each (48): Neck1 (line 83)
  // passes 50.
  options_.limits.max_channels = 50;
  EXPECT_EQ(Import(Write("90_01.bvh", Slurp(kBvh))),
            "90_01.bvh:83: more channels than the limit of 50 (--max-channels)");
  // Legs 14 dofs, lowerback and upperback 3 each (20): thorax (ends on line 142) passes 20.
  options_.limits.max_channels = 20;
  EXPECT_EQ(Import(Amc(2)), "02.asf:142: more dofs than the limit of 20 (--max-channels)");
}

TEST_F(Limits, Frames) {
  options_.limits.max_frames = 5;
  EXPECT_EQ(Import(Write("90_01.bvh", Slurp(kBvh))),
            "90_01.bvh:186: the header claims 6 frames, over the limit of 5 (--max-frames)");
  options_.limits.max_frames = 3;
  EXPECT_EQ(Import(Amc(3)), "ok 3");
  EXPECT_EQ(Import(Amc(4)), "02_01.amc:94: more frames than the limit of 3 (--max-frames)");
}

}  // namespace
}  // namespace sketchmo::mocap
