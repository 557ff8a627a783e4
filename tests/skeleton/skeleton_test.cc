// SPDX-License-Identifier: MIT
#include "core/skeleton/skeleton.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace sketchmo {
namespace {

TEST(Skeleton, TablesHaveMethodSizes) {
  EXPECT_EQ(kJointNames.size(), 12u);
  EXPECT_EQ(kBones.size(), 11u);
  EXPECT_EQ(kLines.size(), 26u);
  std::set<std::string_view> names(kJointNames.begin(), kJointNames.end());
  EXPECT_EQ(names.size(), 12u);
}

TEST(Skeleton, FirstElevenLinesAreTheBonesParentToChild) {
  for (int i = 0; i < kBoneCount; ++i) {
    EXPECT_EQ(kLines[i].from, kBones[i].from);
    EXPECT_EQ(kLines[i].to, kBones[i].to);
    EXPECT_EQ(kParent[kBones[i].to], kBones[i].from);
  }
}

TEST(Skeleton, EndSiteLinesGoToTheGrandparent) {
  for (int e = 0; e < 5; ++e) {
    const JointPair l = kLines[kBoneCount + e];
    EXPECT_EQ(l.from, kEndSites[e]);
    EXPECT_EQ(l.to, kParent[kParent[kEndSites[e]]]) << kJointNames[l.from];
  }
}

TEST(Skeleton, EndSitePairLinesRunEarlierToLater) {
  int n = kBoneCount + 5;
  for (int a = 0; a < 5; ++a)
    for (int b = a + 1; b < 5; ++b, ++n) {
      EXPECT_EQ(kLines[n].from, kEndSites[a]);
      EXPECT_EQ(kLines[n].to, kEndSites[b]);
    }
  EXPECT_EQ(n, kLineCount);
}

TEST(Skeleton, MirrorSwapsLeftAndRightOnly) {
  for (int j = 0; j < kJointCount; ++j) {
    const std::string name(kJointNames[j]);
    const std::string mirrored(kJointNames[kMirrorJoint[j]]);
    if (name[0] == 'L' || name[0] == 'R') {
      EXPECT_EQ(name.substr(1), mirrored.substr(1));
      EXPECT_NE(name[0], mirrored[0]);
    } else {
      EXPECT_EQ(name, mirrored);
    }
  }
}

TEST(Skeleton, FindLineReportsDirection) {
  bool reversed = true;
  EXPECT_EQ(FindLine(kPelvis, kSpine, &reversed), 0);
  EXPECT_FALSE(reversed);
  EXPECT_EQ(FindLine(kRFoot, kLFoot, &reversed), 25);
  EXPECT_TRUE(reversed);
  EXPECT_EQ(FindLine(kLElbow, kRElbow), -1);
}

}  // namespace
}  // namespace sketchmo
