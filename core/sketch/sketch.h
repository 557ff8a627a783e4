// SPDX-License-Identifier: MIT
// Strokes -> joints (METHOD.md §5): turns a visitor's 5-stroke stick figure into a labelled 2D
// posture of the 12-joint skeleton. Fixed-size: nothing here allocates, reads a clock or a file.
//
// What a sketch must look like:
// - exactly 5 strokes; stroke 0 (the first drawn) is the body, from head to pelvis or from
//   pelvis to head;
// - strokes 1..4 are two arms and two legs, in any order and any direction. An arm starts (or
//   ends) near the Neck point of the body, a leg near the Pelvis end. The end of a limb nearer to
//   its attachment point is its root; the other end is the hand or foot.
//
// How the joints are placed:
// - every stroke is resampled to SketchParams::resample_points points at uniform arc-length
//   spacing and smoothed (a [1 2 1]/4 filter, smoothing_passes times, both ends kept);
// - Pelvis and Head are the body stroke's ends; Spine and Neck sit at kSpineFraction and
//   kNeckFraction of the body stroke's arc length, measured from the pelvis end;
// - Elbow / knee: the stroke point farthest from the chord between the stroke's ends, unless
//   that distance is below straight_fraction of the stroke's arc length ("nearly straight"):
//   then the arc-length middle of the stroke. Hand / foot: the limb's far end. The limb's root
//   point itself is dropped: arms hang from the Neck, legs from the Pelvis.
//
// Which end of the body is the head: both readings are tried. Reading "head at end e" puts the
// arm anchor at the Neck point and the leg anchor at the other end. Of the 6 ways to make 2 of
// the 4 limbs arms, the reading takes the one whose roots (each limb's end nearer to its anchor)
// lie closest to their anchors, summed. The reading is invalid when that puts a limb on its
// farther anchor more than attach_far_fraction away (the drawing has 3 arms or 3 legs), or when
// the runner-up split costs less than ambiguity_fraction more and relabels a limb that is equally
// near both anchors (within ambiguity_fraction). A limb equally near both is otherwise decided by
// the other three, e.g. an arm hanging along the body to the hip. Of two valid readings the one
// with the smaller cost wins; when the costs differ by less than head_margin_fraction of the body
// length, the body end higher on the screen is the head; if the body is also nearly level, the
// sketch is refused (kHeadAmbiguous).
//
// Left / right: a drawing cannot tell them apart, so the labelling is a fixed convention and the
// retrieval layer queries all four labellings (LeftRightLabellings()). The convention is that of
// a figure facing the viewer: with the head up, the arm whose hand lies more to screen-right is
// the LEFT arm, and the leg whose foot lies more to screen-right is the LEFT leg. For a tilted
// body "screen-right" means "to the right of the pelvis -> neck direction". Ties go to the limb
// whose elbow/knee lies more to the right, then to the limb drawn first.
//
// Refusals, checked in this order (the first that applies is returned): bad params, not 5
// strokes, too many points, a bad point, a stroke too short (body: min_body_length_px; limb:
// the larger of min_limb_length_px and min_limb_fraction of the body), a limb near no possible
// anchor (kStrokeFarFromBody), no valid reading (kLimbsAmbiguous), head undecidable, and last a
// limb farther than attach_far_fraction from the anchor the chosen reading gave it.
//
// Output coordinates: pixels with y UP, i.e. (x, -y) of the screen point (y down).
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "core/skeleton/pose.h"
#include "core/skeleton/skeleton.h"

namespace sketchmo {

// One pen stroke: `count` points in screen pixels, y pointing DOWN, in drawing order. The
// caller owns the points; they are only read during LabelSketch().
struct StrokeView {
  const Point2* points = nullptr;
  int count = 0;
};

inline constexpr int kSketchStrokeCount = 5;
// Largest input stroke LabelSketch() accepts (bounds its running time); a longer stroke is
// refused with kTooManyPoints. A pen sampled at 200 Hz needs over 5 minutes to reach it.
inline constexpr int kMaxStrokeInputPoints = 65536;
// Capacity of the resampling scratch buffer: SketchParams::resample_points is at most this.
inline constexpr int kMaxResampledPoints = 256;
// Coordinates beyond +-kMaxCoordinatePx are refused like NaN (no screen is that large, and the
// bound keeps every product of coordinates finite).
inline constexpr double kMaxCoordinatePx = 1e6;

// Spine and Neck as fractions of the body stroke's arc length from the pelvis end, measured on
// the 12 CMU skeletons (tests/data/sketch/*.asf; checked by sketch_test to 1e-3). Along the
// chain root -> lowerback -> upperback -> thorax -> lowerneck -> upperneck -> head, with bone
// lengths l1..l6 from the ASF files: Spine = (l1 + l2) / sum, Neck = (l1 + .. + l4) / sum.
// Spine: mean 0.3643, population s.d. 0.0150, range 0.3439 (87) .. 0.3983 (07).
// Neck:  mean 0.6979, population s.d. 0.0141, range 0.6744 (87) .. 0.7280 (07).
inline constexpr double kSpineFraction = 0.3643;
inline constexpr double kNeckFraction = 0.6979;

enum class SketchStatus : std::uint8_t {
  kOk = 0,
  kWrongStrokeCount,   // not exactly 5 strokes
  kTooManyPoints,      // a stroke has more than kMaxStrokeInputPoints points
  kNonFinite,          // a point is NaN, infinite or beyond kMaxCoordinatePx
  kStrokeTooShort,     // a stroke is empty or shorter than the minimum length
  kStrokeFarFromBody,  // a limb's root is too far from its attachment point
  kLimbsAmbiguous,     // 3 arms or 3 legs, or two splits fit equally and a limb fits either
  kHeadAmbiguous,      // both ends of the body could be the head, and the body is nearly level
  kBadParams,          // SketchParams::Validate() failed
};

// A sentence a museum visitor can be shown (never null).
const char* SketchStatusMessage(SketchStatus status);

// Tuning of LabelSketch(). Lengths in pixels; fractions are of the body stroke's arc length
// unless said otherwise.
struct SketchParams {
  int resample_points = 64;          // in [8, kMaxResampledPoints]
  int smoothing_passes = 2;          // in [0, 16]; 2 passes = the [1 4 6 4 1]/16 kernel
  double min_body_length_px = 40.0;  // the body stroke must be at least this long
  double min_limb_length_px = 8.0;   // every limb at least this long ...
  double min_limb_fraction = 0.1;    // ... and at least this fraction of the body
  double straight_fraction = 0.05;   // elbow/knee deviation below this x limb length: straight
  // A root farther than this from its anchor is too far. 0.35 > 1 - kNeckFraction, so arms drawn
  // from the very top of the body (the head end) are still accepted.
  double attach_far_fraction = 0.35;
  double ambiguity_fraction = 0.05;   // anchor distances / split costs closer than this: a tie
  double head_margin_fraction = 0.1;  // cost gap (and level body test) deciding the head
  // True when every field is in its range (fractions in (0, 1], lengths >= 0, all finite).
  bool Validate() const;
};

// The limbs in the order of LabelledSketch::stroke_for_limb.
enum Limb : std::uint8_t { kLArm = 0, kRArm, kLLeg, kRLeg };
inline constexpr int kLimbCount = 4;

// The result of LabelSketch(). On a refusal every field except `bad_stroke` keeps its default
// (all joints at (0, 0), indices -1): finite, but not a posture.
struct LabelledSketch {
  Posture2D joints{};         // pixels, y UP: (x, -y) of the screen points
  int body_stroke = -1;       // index of the body stroke in the input (always 0 when kOk)
  bool head_first = false;    // the body stroke was drawn from the head to the pelvis
  double body_length_px = 0;  // arc length of the (smoothed) body stroke
  std::array<int, kLimbCount> stroke_for_limb{-1, -1, -1, -1};  // LArm, RArm, LLeg, RLeg
  std::array<bool, kLimbCount> root_first{};  // that limb was drawn from its root outwards
  std::array<bool, kLimbCount> straight{};    // its elbow/knee is the arc-length middle
  // Where a refusal comes from: the stroke at fault, or -1 when no single stroke is.
  int bad_stroke = -1;
};

// Labels a 5-stroke sketch (see the top of this file). Returns kOk and fills `out`, or a
// refusal whose message can be shown as it stands; `out->bad_stroke` says which stroke, if one.
// Never allocates; never leaves a NaN in `out`. A null `out` returns kBadParams.
SketchStatus LabelSketch(std::span<const StrokeView> strokes, const SketchParams& params,
                         LabelledSketch* out);

// The four left/right labellings of a posture, in this order: as given, arms swapped, legs
// swapped, both swapped. Labelling k takes joint j from joint kLabellingJoint[k][j] of the input
// (kLabellingJoint[3] is kMirrorJoint).
inline constexpr std::array<std::array<std::uint8_t, kJointCount>, 4> kLabellingJoint = {{
    {kPelvis, kSpine, kNeck, kHead, kLElbow, kLHand, kRElbow, kRHand, kLKnee, kLFoot, kRKnee,
     kRFoot},
    {kPelvis, kSpine, kNeck, kHead, kRElbow, kRHand, kLElbow, kLHand, kLKnee, kLFoot, kRKnee,
     kRFoot},
    {kPelvis, kSpine, kNeck, kHead, kLElbow, kLHand, kRElbow, kRHand, kRKnee, kRFoot, kLKnee,
     kLFoot},
    kMirrorJoint,
}};
std::array<Posture2D, 4> LeftRightLabellings(const Posture2D& posture);

}  // namespace sketchmo
