// SPDX-License-Identifier: MIT
#include "tests/retrieval/synthetic_bundle.h"

#include <string>

#include "core/projection/projection.h"

namespace sketchmo::testing {

Pose3D RandomPose(std::mt19937& rng) {
  const Pose3D base = {{{0, 1, 0},
                        {0, 1.3, 0},
                        {0, 1.55, 0},
                        {0, 1.75, 0},
                        {0.3, 1.3, 0},
                        {0.45, 1.0, 0},
                        {-0.3, 1.3, 0},
                        {-0.45, 1.0, 0},
                        {0.12, 0.55, 0},
                        {0.12, 0.08, 0},
                        {-0.12, 0.55, 0},
                        {-0.12, 0.08, 0}}};
  std::uniform_real_distribution<double> u(-0.35, 0.35);
  Pose3D p = base;
  for (int j = 1; j < kJointCount; ++j) p[j] = {p[j].x + u(rng), p[j].y + u(rng), p[j].z + u(rng)};
  return p;
}

Bundle MakeSyntheticBundle(int motions, int keyposes, unsigned seed) {
  Bundle b;
  b.dims = 81;
  for (int i = 0; i < b.dims; ++i) b.selected_dims.push_back(i * 9 + 4);
  b.playback_fps = 30;
  DescriptorQuantiser q;
  PrepareQuantiser(b.params, &q);  // the default parameters: always valid
  std::mt19937 rng(seed);
  for (int m = 0; m < motions; ++m) {
    BundleMotion motion;
    motion.name = std::to_string(m);  // (not "m" + ...: GCC 12 -O3 warns falsely, -Wrestrict)
    motion.first_keypose = m * keyposes;
    motion.keypose_count = keyposes;
    b.motions.push_back(motion);
    for (int k = 0; k < keyposes; ++k) {
      BundleKeypose kp;
      kp.motion = m;
      kp.source_frame = k * 10;
      kp.time_s = k * 0.5;
      const Pose3D pose = RandomPose(rng);
      for (int j = 0; j < kJointCount; ++j) {
        kp.pose[3 * j] = static_cast<float>(pose[j].x);
        kp.pose[3 * j + 1] = static_cast<float>(pose[j].y);
        kp.pose[3 * j + 2] = static_cast<float>(pose[j].z);
      }
      b.keyposes.push_back(kp);
      for (int v = 1; v <= kViewCount; ++v) {
        Descriptor d;
        ComputeDescriptor(ProjectPose(pose, ViewAzimuth(v)), q, &d);
        b.point_keypose.push_back(m * keyposes + k);
        b.point_view.push_back(static_cast<std::uint8_t>(v));
        for (int i = 0; i < b.dims; ++i) b.features.push_back(d[b.selected_dims[i]]);
      }
    }
  }
  return b;
}

}  // namespace sketchmo::testing
