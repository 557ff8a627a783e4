// SPDX-License-Identifier: MIT
// Strokes -> joints (docs/METHOD.md §5 and §7): turns a visitor's stick figure of 3 to 7
// strokes into a labelled 2D posture of the 12-joint skeleton. Fixed-size: nothing here
// allocates, reads a clock or a file. The accepted drawing habits, with pictures, and the
// refusals are specified in SKETCH.md beside this file (labelling version
// kSketchLabellingVersion); this comment is the summary.
//
// What a sketch may hold, in any drawing order and any stroke direction:
// - one body line from the head to the pelvis (required);
// - a head: a closed or nearly closed loop, a filled dot or a scribble at the body's head end
//   (optional; without it the head is the body line's end). The body may start at the loop's
//   edge: the head is the loop's centre, and the body is measured on to it (its length decides
//   which shapes are small enough to be its head, and the fractions "of the body" below);
// - two arms from the Neck point of the body, as two strokes or as one stroke through the
//   Neck; two legs from the Pelvis end, as two strokes or as one inverted V with its apex there;
// - tiny dots elsewhere, and scribbles inside the head, which are ignored.
//
// How the strokes are told apart (SKETCH.md "How strokes are read"):
// - every stroke is resampled to SketchParams::resample_points points at uniform arc-length
//   spacing and smoothed (a [1 2 1]/4 filter, smoothing_passes times, both ends kept), then
//   sorted by shape: empty, dot (tiny against the whole drawing), loop (closed and round),
//   scribble (dense), or line;
// - every line long enough may be the body, read with its head at either end, with any loop or
//   scribble small enough for that body as its head, or none. The other lines, loops and
//   scribbles take limb roles (arm, leg, both arms, both legs) so that there are two arms and
//   two legs, at the least summed distance of their roots from their anchors (the Neck for
//   arms, the Pelvis for legs; for a stroke holding two, its point nearest the anchor);
// - of the accepted hypotheses the one with the least score wins: that distance over the
//   drawing's size, plus priors for a straight body and an upright figure.
//
// How the joints are placed:
// - Pelvis is the body line's pelvis end; Head is the head shape's centre (the centre of its
//   bounding box) or, without one, the body line's head end. Spine and Neck sit at
//   kSpineFraction and kNeckFraction of the arc length from the Pelvis to the Head, measured
//   along the body line up to where it meets the head shape, then straight to its centre;
// - a stroke holding both arms (legs) is split at its apex near the Neck (Pelvis); each half
//   is one limb;
// - Elbow / knee: the limb's point farthest from the chord between its ends, unless that
//   distance is below straight_fraction of the limb's arc length ("nearly straight"): then
//   the arc-length middle. Hand / foot: the limb's far end. The limb's root point itself is
//   dropped: arms hang from the Neck, legs from the Pelvis.
//
// Which end of the body is the head, for a figure of separate limbs and no head shape (the
// paper's style), as before: of the two readings the one with the smaller summed distance wins;
// a reading is invalid when a limb sits on its farther anchor more than attach_far_fraction
// away (3 arms or 3 legs), or when a runner-up role split costs less than ambiguity_fraction
// more and relabels a limb equally near both anchors. When the costs differ by less than
// head_margin_fraction of the body length, the body end higher on the screen is the head; if
// the body is also nearly level, the sketch is refused (kHeadAmbiguous). A head shape counts
// its gap to the body in the reading's cost, so it decides the reading.
//
// Left / right: a drawing cannot tell them apart, so the labelling is a fixed convention and the
// retrieval layer queries all four labellings (LeftRightLabellings()). The convention is that of
// a figure facing the viewer: with the head up, the arm whose hand lies more to screen-right is
// the LEFT arm, and the leg whose foot lies more to screen-right is the LEFT leg. For a tilted
// body "screen-right" means "to the right of the pelvis -> neck direction". Ties go to the limb
// whose elbow/knee lies more to the right, then to the limb drawn first.
//
// Refusals (SketchStatus): see SKETCH.md for the order in which they are checked.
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

// The version of the rules above and in SKETCH.md: which drawings are accepted and how their
// joints are placed. Version 1 was the paper's (exactly 5 strokes, body first); version 2 adds
// the habits of issue 11. A change to what is accepted or where a joint lands is a new version.
inline constexpr int kSketchLabellingVersion = 2;
// A sketch has between kMinSketchStrokes and kMaxSketchStrokes strokes, dots included.
inline constexpr int kMinSketchStrokes = 3;
inline constexpr int kMaxSketchStrokes = 7;
// Deprecated: the stroke count of a paper-style sketch (body + four limbs), which is no longer
// the only one accepted. Use ReadSketchProgress() to learn when a figure is complete.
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

// Values keep their numbers across labelling versions (reports store them); new ones go last.
enum class SketchStatus : std::uint8_t {
  kOk = 0,
  kWrongStrokeCount,   // fewer than kMinSketchStrokes or more than kMaxSketchStrokes strokes
  kTooManyPoints,      // a stroke has more than kMaxStrokeInputPoints points
  kNonFinite,          // a point is NaN, infinite or beyond kMaxCoordinatePx
  kStrokeTooShort,     // a line is shorter than the minimum length for its role
  kStrokeFarFromBody,  // an arm or a leg (a line) is too far from every attachment point
  kLimbsAmbiguous,     // 3 arms or 3 legs, or two splits fit equally and a limb fits either
  kHeadAmbiguous,      // both ends of the body could be the head, and the body is nearly level
  kBadParams,          // SketchParams::Validate() failed
  kNoBody,             // no line that could be the body (only dots, loops or scribbles)
  kHeadFarFromBody,    // the head shape (loop, dot, scribble) is far from the body's ends
  kArmMissing,         // every line has a role, but there are fewer than two arms
  kLegMissing,         // ... two arms, but fewer than two legs
  kTooManyLines,       // more lines than a body and four limbs
  kExtraHead,          // a second loop or scribble, away from the head
};
inline constexpr int kSketchStatusCount = static_cast<int>(SketchStatus::kExtraHead) + 1;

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
  // A stroke holding both arms (legs) is split where it passes its anchor, and one half may be
  // shorter than a single limb may be (an arm pointing at the viewer, issue 11).
  double pair_min_limb_fraction = 0.05;
  double ambiguity_fraction = 0.05;   // anchor distances / split costs closer than this: a tie
  double head_margin_fraction = 0.1;  // cost gap (and level body test) deciding the head
  // Shapes (issue 11). A stroke whose bounding-box diagonal is below dot_fraction of the whole
  // drawing's is a dot. A loop is closed (its ends closer than loop_gap_fraction of its length)
  // and round: closed by its chord, it covers at least loop_fill of the ellipse inscribed in its
  // bounding box (a circle or an oval about 1, a triangle 0.64). A scribble is dense: its length
  // at least scribble_density times its bounding-box diagonal. A loop or scribble is a head
  // candidate when its diagonal is at most head_size_fraction of the body's length on to its
  // centre (the body line's length plus its radius), otherwise it is read as a limb (two arms
  // with the hands together make a loop too).
  double dot_fraction = 0.04;
  double loop_gap_fraction = 0.35;
  double loop_fill = 0.7;
  double scribble_density = 3.0;  // >= 1
  double head_size_fraction = 1.0;
  // A dot is the head only when it lies within this fraction of the body from the head end.
  double head_dot_reach_fraction = 0.15;
  // Added per stroke holding two limbs when comparing bodies, so that a limb with the body
  // through its end is not read as a body with its legs as one stroke.
  double pair_penalty_fraction = 0.05;
  // Priors when comparing bodies, whose costs are in units of the drawing's size (bounding-box
  // diagonal). Added times 1 - chord / length of the body line: a body is nearly straight, two
  // arms drawn as one stroke and hanging to the hips are not. Added times (1 - cos) / 2 of the
  // body's angle from screen-up: figures are more often upright. Each in [0, 10].
  double body_bend_penalty = 0.2;
  double upside_down_penalty = 0.08;
  // True when every field is in its range (fractions in (0, 1], lengths >= 0, all finite).
  bool Validate() const;
};

// The limbs in the order of LabelledSketch::stroke_for_limb.
enum Limb : std::uint8_t { kLArm = 0, kRArm, kLLeg, kRLeg };
inline constexpr int kLimbCount = 4;

// How the head was drawn.
enum class HeadShape : std::uint8_t {
  kBodyEnd = 0,  // no head stroke: the head is the body line's end
  kLoop,         // a closed or nearly closed loop
  kDot,          // a tiny stroke (a tap or a filled dot)
  kScribble,     // a short, dense stroke
};

// The result of LabelSketch(). On a refusal every field except `bad_stroke` keeps its default
// (all joints at (0, 0), indices -1): finite, but not a posture.
struct LabelledSketch {
  Posture2D joints{};         // pixels, y UP: (x, -y) of the screen points
  int body_stroke = -1;       // index of the body line in the input
  bool head_first = false;    // the body line was drawn from the head to the pelvis
  double body_length_px = 0;  // arc length of the (smoothed) body line
  int head_stroke = -1;       // index of the head stroke, or -1 (head_shape kBodyEnd)
  HeadShape head_shape = HeadShape::kBodyEnd;
  // Input index of the stroke of each limb (LArm, RArm, LLeg, RLeg). Both arms (legs) name the
  // same stroke when they were drawn as one; then arms_stroke (legs_stroke) is that index.
  std::array<int, kLimbCount> stroke_for_limb{-1, -1, -1, -1};
  int arms_stroke = -1;
  int legs_stroke = -1;
  std::array<bool, kLimbCount> root_first{};  // that limb was drawn from its root outwards
  std::array<bool, kLimbCount> straight{};    // its elbow/knee is the arc-length middle
  std::uint32_t ignored_strokes = 0;          // bit s: stroke s was ignored (a dot, a fill)
  // Where a refusal comes from: the stroke at fault, or -1 when no single stroke is.
  int bad_stroke = -1;
};

// Labels a sketch of kMinSketchStrokes..kMaxSketchStrokes strokes (see the top of this file
// and SKETCH.md). Returns kOk and fills `out`, or a refusal whose message can be shown as it
// stands; `out->bad_stroke` says which stroke, if one. Never allocates; never leaves a NaN in
// `out`. A null `out` returns kBadParams. For a paper-style sketch (body first, four separate
// limbs) the joints are those of labelling version 1.
SketchStatus LabelSketch(std::span<const StrokeView> strokes, const SketchParams& params,
                         LabelledSketch* out);

// What a partial drawing holds so far, for prompts and provisional results while the visitor
// draws. Computed from scratch from the strokes so far (no state), at the cost of about one
// LabelSketch() call, so it can run after every stroke.
struct SketchProgress {
  // kOk while the strokes so far can still become a figure (complete or not); otherwise what is
  // already wrong (e.g. kStrokeFarFromBody, kNonFinite, kWrongStrokeCount past 7 strokes).
  // Missing parts are not a problem here: they are in the counts below.
  SketchStatus status = SketchStatus::kOk;
  bool has_body = false;
  bool has_head = false;  // a head stroke (a loop, dot or scribble) at the body's head end
  int arms = 0;           // 0..2
  int legs = 0;           // 0..2
  // LabelSketch() accepts exactly these strokes (then `labelling` is its result).
  bool complete = false;
  // Bit j set: labelling.joints[j] is placed. The body gives Pelvis, Spine, Neck and Head;
  // each limb its elbow/knee and hand/foot. A single arm (leg) is the left one when its hand
  // (foot) lies right of the body axis (the convention of LabelSketch()), else the right one.
  std::uint16_t known_joints = 0;
  // The provisional labelling: joints not in known_joints are (0, 0), limbs not found -1.
  LabelledSketch labelling{};
};

// Fills `out` for the strokes drawn so far (0 to kMaxSketchStrokes of them; more gives
// kWrongStrokeCount). Returns out->status. Never allocates. A null `out` returns kBadParams.
SketchStatus ReadSketchProgress(std::span<const StrokeView> strokes, const SketchParams& params,
                                SketchProgress* out);

// A short prompt for the next thing to draw, from a progress (never null), e.g. "Now draw the
// legs." or the refusal's sentence when status is not kOk.
const char* SketchProgressPrompt(const SketchProgress& progress);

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
