// SPDX-License-Identifier: MIT
// What playback draws around a stick figure so that it stands somewhere: the floor (a faint
// grid on the ground plane, seen by the same orbit camera as the figure, so it turns with the
// orbit), a soft shadow under the figure, and motion trails of the hands and feet. Geometry in
// metres (Y up, as Pose3D), mapped to pixels by the figure's FigureFit. Nothing here allocates.
#pragma once

#include <span>

#include "core/raster/raster.h"
#include "core/raster/stick_figure.h"
#include "core/skeleton/pose.h"

namespace sketchmo::raster {

struct FloorStyle {
  Rgba grid{150, 170, 200, 70};  // at the centre; it fades to nothing at the grid's rim
  float grid_line_width = 1.5f;  // pixels
  double cell_m = 0.5;           // grid spacing on the floor
  int half_cells = 6;            // the grid reaches this many cells from the figure
  Rgba shadow{0, 0, 0, 120};     // at the centre, with the figure on the floor
  double shadow_radius_m = 0.4;  // with the figure on the floor
  float shadow_softness = 0.7f;  // FillSoftEllipse's softness
  // The shadow grows by this share and fades to a third as the figure's lowest joint rises by
  // one metre (a jump, a flip).
  double shadow_spread_per_m = 0.8;
};

// Where the floor and shadow land on the screen for one frame (pixels), from `pose` (the frame
// shown), its fit and camera: the grid's centre (the point of the floor under the figure's
// joint centroid) and the falloff ellipse, the shadow's ellipse and alpha. The camera looks
// around the pelvis, as ProjectOrbit. floor_y: the ground's height (metres).
struct FloorPlacement {
  Vec2 centre;  // below the figure, on the floor
  float grid_rx = 0, grid_ry = 0;
  float shadow_rx = 0, shadow_ry = 0;
  std::uint8_t shadow_alpha = 0;
  double lift_m = 0;  // the lowest joint's height above the floor (>= 0)
};
RasterResult PlaceFloor(const Pose3D& pose, double floor_y, const FigureFit& fit,
                        const OrbitCamera& camera, const FloorStyle& style, FloorPlacement* out);

// Draws the grid (lines x = k cell_m and z = k cell_m of the world, so walking past them shows)
// and then the shadow, clipped to `clip`. kNonFiniteInput for a NaN joint, kBadSize for a bad
// style.
RasterResult DrawFloor(const Canvas& canvas, const Pose3D& pose, double floor_y,
                       const FigureFit& fit, const OrbitCamera& camera, const RectI& clip,
                       const FloorStyle& style);

// A trail: the past positions of one joint, oldest first (metres, world), seen by `camera`
// around `origin` (the pelvis of the frame shown) and mapped by `fit`; drawn as one stroke
// whose width grows from 0 at the oldest point to `width` at the newest, clipped to `clip`.
// At most kMaxTrailPoints points (more: kBadSize).
inline constexpr int kMaxTrailPoints = 64;
RasterResult DrawTrail(const Canvas& canvas, std::span<const Point3> path, const Point3& origin,
                       const FigureFit& fit, const OrbitCamera& camera, const RectI& clip,
                       float width, Rgba colour);

}  // namespace sketchmo::raster
