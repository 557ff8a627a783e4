// SPDX-License-Identifier: MIT
#include "core/projection/projection.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "core/descriptor/descriptor.h"

namespace sketchmo {
namespace {

Pose3D RandomPose(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Pose3D p;
  for (Point3& q : p) q = {u(rng), u(rng) + 1.0, u(rng)};
  return p;
}

TEST(Projection, ViewAzimuthsAreEighthTurns) {
  EXPECT_DOUBLE_EQ(ViewAzimuth(1), 0.0);
  EXPECT_DOUBLE_EQ(ViewAzimuth(3), std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(ViewAzimuth(5), std::numbers::pi);
}

TEST(Projection, HandComputedPoint) {
  // Pelvis at (1, 1, 1); a hand at (2, 3, 1) is (1, 2, 0) from it.
  // View 1 (a = 0) sees x' = 1; view 3 (a = pi/2, looking from +x) sees x' = -z = 0.
  // View 2 (a = pi/4): x' = 1 * cos(pi/4) - 0 = 0.7071.
  Pose3D p{};
  p[kPelvis] = {1, 1, 1};
  p[kLHand] = {2, 3, 1};
  EXPECT_NEAR(ProjectPose(p, ViewAzimuth(1))[kLHand].x, 1.0, 1e-12);
  EXPECT_NEAR(ProjectPose(p, ViewAzimuth(1))[kLHand].y, 2.0, 1e-12);
  EXPECT_NEAR(ProjectPose(p, ViewAzimuth(3))[kLHand].x, 0.0, 1e-12);
  EXPECT_NEAR(ProjectPose(p, ViewAzimuth(2))[kLHand].x, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(ProjectPose(p, ViewAzimuth(1))[kPelvis].x, 0.0, 1e-12);
}

TEST(Projection, OppositeViewsAreMirrorImages) {
  std::mt19937 rng(9);
  for (int trial = 0; trial < 20; ++trial) {
    const Pose3D pose = RandomPose(rng);
    for (int k = 1; k <= 4; ++k) {
      const Posture2D a = ProjectPose(pose, ViewAzimuth(k));
      const Posture2D b = ProjectPose(pose, ViewAzimuth(k + 4));
      for (int j = 0; j < kJointCount; ++j) {
        EXPECT_NEAR(a[j].x, -b[j].x, 1e-12);
        EXPECT_NEAR(a[j].y, b[j].y, 1e-12);
      }
      // Their descriptors then differ exactly by the mirror: with left/right relabelled the
      // distances agree feature by feature.
      Posture2D relabelled;
      for (int j = 0; j < kJointCount; ++j) relabelled[j] = b[kMirrorJoint[j]];
      RawDescriptor ra, rb;
      ASSERT_EQ(ComputeRawDescriptor(a, &ra), DescriptorStatus::kOk);
      ASSERT_EQ(ComputeRawDescriptor(relabelled, &rb), DescriptorStatus::kOk);
      for (int i = 0; i < kJointPairCount; ++i) {
        const JointPair q = JointPairTable()[i];
        EXPECT_NEAR(ra.distance[i],
                    rb.distance[JointPairIndex(kMirrorJoint[q.from], kMirrorJoint[q.to])], 1e-9);
      }
    }
  }
}

TEST(Projection, ElevationKeepsLengthsOfTheRightAxis) {
  // A segment along the camera's right axis keeps its length at any elevation; a vertical one
  // shrinks by cos(elevation).
  Pose3D p{};
  p[kLHand] = {1, 0, 0};
  p[kHead] = {0, 1, 0};
  const Posture2D q = ProjectPose(p, 0.0, 0.3);
  EXPECT_NEAR(std::hypot(q[kLHand].x, q[kLHand].y), 1.0, 1e-12);
  EXPECT_NEAR(q[kHead].y, std::cos(0.3), 1e-12);
}

}  // namespace
}  // namespace sketchmo
