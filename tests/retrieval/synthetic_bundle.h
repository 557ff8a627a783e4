// SPDX-License-Identifier: MIT
// A bundle built in memory with the real descriptor and projection: motions of random poses,
// every key posture in the 8 views, in the point order FORMAT.md stores. Shared by the
// retrieval tests so that each computes its expectations on the same data.
#pragma once

#include <random>

#include "core/bundle/bundle.h"

namespace sketchmo::testing {

// A standing figure with every joint moved at random by up to 0.35 m.
Pose3D RandomPose(std::mt19937& rng);

// `motions` motions of `keyposes` random key postures each; 81 dims (every 9th of the 783).
Bundle MakeSyntheticBundle(int motions, int keyposes, unsigned seed = 17);

}  // namespace sketchmo::testing
