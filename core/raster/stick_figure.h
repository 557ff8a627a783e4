// SPDX-License-Identifier: MIT
// Stick figures: a 2D posture (y up, any unit) fitted into a rectangle of the canvas and drawn as
// the 11 bones plus a head disc, and the orbit-camera projection that turns a 3D pose into such
// a posture for playback. Nothing here allocates.
#pragma once

#include "core/raster/raster.h"
#include "core/skeleton/pose.h"

namespace sketchmo::raster {

struct StickFigureStyle {
  Rgba body{235, 235, 235, 255};  // spine, neck, head bone and head disc
  Rgba left{80, 170, 255, 255};   // bones ending at LElbow, LHand, LKnee, LFoot
  Rgba right{255, 140, 60, 255};  // bones ending at RElbow, RHand, RKnee, RFoot
  bool colour_sides = true;       // false: every bone in `body`, drawn as one union
  float line_width = 6.0f;        // pixels
  // Head disc radius as a fraction of the fitted figure's larger side (0.06: a head about an
  // eighth of the body height, as in the CMU subjects). In [0, 0.5].
  float head_fraction = 0.06f;
  // Kept clear on every side of the target, as a fraction of its smaller side. In [0, 0.5).
  float margin = 0.05f;
};

// Axis-aligned bounds in posture units.
struct Bounds2 {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

// The bounds of a posture's joints (not checked for NaN: validate first).
Bounds2 PostureBounds(const Posture2D& posture);
// The smallest bounds holding both.
Bounds2 Union(const Bounds2& a, const Bounds2& b);

// Posture units to canvas pixels: x_px = offset_x + scale * x, y_px = offset_y - scale * y.
struct FigureFit {
  double scale = 0, offset_x = 0, offset_y = 0;
  float head_radius = 0;  // pixels
};

// The largest uniform scale (aspect kept) that puts `content`, padded by half the line width or
// the head radius (whichever is larger) plus one pixel of anti-aliasing, inside `target` less
// its margin, centred. So every pixel the figure touches lies inside the target less its
// margin. For playback, fit the union of a motion's frame bounds once so the figure does not
// breathe. kTargetTooSmall when the padding alone does not fit; kBadSize for a bad style.
RasterResult FitFigure(const Bounds2& content, const RectI& target, const StickFigureStyle& style,
                       FigureFit* out);

// Draws `posture` mapped by `fit`, clipped to `clip` (and the canvas): the bones as thick
// round-capped lines, each colour group as one union (no double blending at its joints; groups
// are drawn right, left, body so the body lies on top), and a disc at the Head joint.
// kNonFiniteInput (index = joint) draws nothing.
RasterResult DrawStickFigure(const Canvas& canvas, const Posture2D& posture, const FigureFit& fit,
                             const RectI& clip, const StickFigureStyle& style);

// FitFigure for this posture alone into `target`, then draws it clipped to `target`.
RasterResult DrawStickFigure(const Canvas& canvas, const Posture2D& posture, const RectI& target,
                             const StickFigureStyle& style);

// Orbit camera around the pelvis, orthographic. The camera sits in direction
// d = (sin az cos el, sin el, cos az cos el) from the pelvis, looking back along -d, with
// right = (cos az, 0, -sin az) and up = d x right. Azimuth 0, elevation 0 looks along -Z
// (screen x = world X, screen y = world Y); elevation > 0 looks down from above. d at azimuth
// 2 pi (k - 1) / 8 is the builder's view direction D_k, though the builder keeps its own code.
struct OrbitCamera {
  double azimuth = 0;    // radians, about +Y
  double elevation = 0;  // radians, above the horizon
};

// Screen coordinates ((p - pelvis) . right, (p - pelvis) . up) of every joint, y up.
// kNonFiniteInput (index = joint, or -1 for the camera) leaves `out` untouched.
RasterResult ProjectOrbit(const Pose3D& pose, const OrbitCamera& camera, Posture2D* out);

// The same projection for one point: screen coordinates of `p` around `origin`, y up. Not
// checked for NaN (validate first).
Point2 ProjectOrbitPoint(const Point3& p, const Point3& origin, const OrbitCamera& camera);

}  // namespace sketchmo::raster
