// SPDX-License-Identifier: MIT
// The fine measure of the re-ranking stage (RETRIEVAL.md beside this file): how well a key
// posture's 3D joints, seen from the best view near a database view, fit a sketch's labelled
// 2D joints after a 2D similarity alignment. Fixed-size and allocation-free.
#pragma once

#include <array>

#include "core/skeleton/pose.h"

namespace sketchmo {

inline constexpr int kFitLabellings = 4;  // the four left/right labellings (sketch.h)

// Where the view may move: azimuth within +-22.5 deg of the database view (half the spacing of
// the 8 views), elevation from -15 to +25 deg (camera below to above the figure).
inline constexpr double kFitAzimuthHalfRange = 0.39269908169872414;  // pi / 8
inline constexpr double kFitElevationMin = -0.2617993877991494;      // -15 deg
inline constexpr double kFitElevationMax = 0.4363323129985824;       // +25 deg

// A sketch's joints prepared for fitting: in each labelling, centred on their mean.
struct SketchJoints {
  std::array<std::array<double, 2 * kJointCount>, kFitLabellings> centred{};  // x0, y0, x1, ...
  double norm_sq = 0;  // sum of squared centred coordinates (the same in every labelling)
  double height = 0;   // unfolded 2D body height: Head-Neck-Spine-Pelvis + mean leg
};

// A key posture's 3D joints centred on their mean, with their second moments.
struct PoseShape {
  std::array<double, 3 * kJointCount> p{};
  double xx = 0, yy = 0, zz = 0, xy = 0, xz = 0, yz = 0;  // sums of products of coordinates
  std::array<double, 9> inverse{};  // (moments + tiny ridge)^-1, row-major, for the bound
  double height = 0;  // unfolded 3D body height: Head-Neck-Spine-Pelvis + mean leg (consensus.h)
};

struct ViewFit {
  float error = 0;      // RMS joint distance / the sketch's height, after alignment
  float azimuth = 0;    // radians, the fitted view
  float elevation = 0;  // radians
  int labelling = 0;    // which labelling of the sketch fitted
};

// False when the sketch is degenerate (all joints on one point) or not finite.
bool PrepareSketchJoints(const std::array<Posture2D, kFitLabellings>& labellings,
                         SketchJoints* out);
void PreparePoseShape(const Pose3D& pose, PoseShape* out);

// The best fit of `pose` to `sketch` over the labellings, the azimuth within
// kFitAzimuthHalfRange of `centre_azimuth` and the elevation range: a 5 x 5 grid, then four
// rounds of a pattern search halving the step, per labelling (closed-form Procrustes at each
// view). Skips the search, returning false, as soon as a lower bound shows that the error
// cannot be below `beat` (the current k-th best; infinity to always fit). Otherwise writes
// *fit and returns whether fit->error < beat. The result does not depend on `beat` whenever
// true is returned.
bool FitView(const SketchJoints& sketch, const PoseShape& pose, double centre_azimuth, float beat,
             ViewFit* fit);

// How much the across-bone error counts in the fine measure (FitPosture). A drawn bone's
// length is loose (people draw limbs too long or too short), its direction much less so; the
// joint error alone lets a wrong length pull every joint below it. Chosen on rerank_experiment
// seeds 7 and 11 (RETRIEVAL.md, "Stage 2: across-bone error").
inline constexpr double kBoneWeight = 0.5;

// The sketch's bones against the pose's, projected at `fit`'s view and labelling and mapped by
// that view's best similarity: per bone, the part of the difference across the pose's bone
// (its length left out), RMS over the bones, over the sketch's height.
float AcrossBoneError(const SketchJoints& sketch, const PoseShape& pose, const ViewFit& fit);

// The fine measure: FitView's fit, its error then raised by kBoneWeight x AcrossBoneError at
// the fitted view. It is never below FitView's error, so FitView's skip and FitLowerBound stay
// sound for it. Returns false when FitView does, or when the sum is not below `beat`.
bool FitPosture(const SketchJoints& sketch, const PoseShape& pose, double centre_azimuth,
                float beat, ViewFit* fit);

// A lower bound on FitView's error for `pose`, whatever the centre azimuth (the best linear
// map of its 3D joints onto the sketch, best labelling): its moments alone, none of its view
// search.
float FitLowerBound(const SketchJoints& sketch, const PoseShape& pose);

}  // namespace sketchmo
