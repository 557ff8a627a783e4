// SPDX-License-Identifier: MIT
#include "core/raster/scene.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace sketchmo::raster {
namespace {

bool GoodFloorStyle(const FloorStyle& s) {
  return std::isfinite(s.grid_line_width) && s.grid_line_width >= 0 &&
         s.grid_line_width <= kMaxShapeSize && std::isfinite(s.cell_m) && s.cell_m > 0 &&
         s.half_cells >= 1 && s.half_cells <= 64 && std::isfinite(s.shadow_radius_m) &&
         s.shadow_radius_m >= 0 && s.shadow_softness >= 0 && s.shadow_softness <= 1 &&
         std::isfinite(s.shadow_spread_per_m) && s.shadow_spread_per_m >= 0;
}

bool FinitePose(const Pose3D& pose, int* bad) {
  for (int j = 0; j < kJointCount; ++j) {
    if (!std::isfinite(pose[j].x) || !std::isfinite(pose[j].y) || !std::isfinite(pose[j].z)) {
      *bad = j;
      return false;
    }
  }
  return true;
}

// Posture units (y up) to canvas pixels.
Vec2 ToPixels(const FigureFit& fit, const Point2& p) {
  return {static_cast<float>(fit.offset_x + fit.scale * p.x),
          static_cast<float>(fit.offset_y - fit.scale * p.y)};
}

}  // namespace

RasterResult PlaceFloor(const Pose3D& pose, double floor_y, const FigureFit& fit,
                        const OrbitCamera& camera, const FloorStyle& style, FloorPlacement* out) {
  if (!GoodFloorStyle(style)) return {RasterStatus::kBadSize, -1};
  int bad = -1;
  if (!FinitePose(pose, &bad)) return {RasterStatus::kNonFiniteInput, bad};
  if (!std::isfinite(floor_y) || !std::isfinite(camera.azimuth) ||
      !std::isfinite(camera.elevation)) {
    return {RasterStatus::kNonFiniteInput, -1};
  }
  double cx = 0, cz = 0, lowest = pose[0].y;
  for (const Point3& p : pose) {
    cx += p.x / kJointCount;
    cz += p.z / kJointCount;
    lowest = std::min(lowest, p.y);
  }
  out->lift_m = std::max(0.0, lowest - floor_y);
  out->centre = ToPixels(fit, ProjectOrbitPoint({cx, floor_y, cz}, pose[kPelvis], camera));
  // A circle of radius r on the floor is seen as an ellipse r wide and r |sin el| high.
  const double squash = std::max(std::fabs(std::sin(camera.elevation)), 0.02);
  const double grid_r = style.cell_m * style.half_cells * fit.scale;
  out->grid_rx = static_cast<float>(grid_r);
  out->grid_ry = static_cast<float>(std::max(grid_r * squash, 1.0));
  const double spread = 1.0 + style.shadow_spread_per_m * out->lift_m;
  const double shadow_r = style.shadow_radius_m * spread * fit.scale;
  out->shadow_rx = static_cast<float>(shadow_r);
  out->shadow_ry = static_cast<float>(std::max(shadow_r * squash, 1.0));
  // Alpha falls to a third over the first metre of lift (as 1 / (1 + 2 lift)).
  out->shadow_alpha =
      static_cast<std::uint8_t>(std::lround(style.shadow.a / (1.0 + 2.0 * out->lift_m)));
  return {};
}

RasterResult DrawFloor(const Canvas& canvas, const Pose3D& pose, double floor_y,
                       const FigureFit& fit, const OrbitCamera& camera, const RectI& clip,
                       const FloorStyle& style) {
  if (RasterResult r = ValidateCanvas(canvas); !r.ok()) return r;
  FloorPlacement at;
  if (RasterResult r = PlaceFloor(pose, floor_y, fit, camera, style, &at); !r.ok()) return r;
  const Canvas view = Crop(canvas, clip);
  if (view.width == 0) return {};
  const float ox = static_cast<float>(std::max(clip.x, 0)),
              oy = static_cast<float>(std::max(clip.y, 0));
  // Grid lines of the world near the figure: x = k cell and z = k cell, each spanning the
  // grid's square; the falloff turns the square into a fading disc on the floor.
  double cx = 0, cz = 0;
  for (const Point3& p : pose) cx += p.x / kJointCount, cz += p.z / kJointCount;
  const int n = style.half_cells;
  const double reach = style.cell_m * n;
  const long kx = std::lround(cx / style.cell_m), kz = std::lround(cz / style.cell_m);
  std::array<Capsule, 2 * (2 * 64 + 1)> lines;
  int count = 0;
  const float r = 0.5f * style.grid_line_width;
  auto add = [&](Point3 a, Point3 b) {
    Vec2 pa = ToPixels(fit, ProjectOrbitPoint(a, pose[kPelvis], camera));
    Vec2 pb = ToPixels(fit, ProjectOrbitPoint(b, pose[kPelvis], camera));
    lines[static_cast<std::size_t>(count++)] = {
        {pa.x - ox, pa.y - oy}, {pb.x - ox, pb.y - oy}, r, r};
  };
  for (int i = -n; i <= n; ++i) {
    const double x = (kx + i) * style.cell_m, z = (kz + i) * style.cell_m;
    add({x, floor_y, cz - reach}, {x, floor_y, cz + reach});
    add({cx - reach, floor_y, z}, {cx + reach, floor_y, z});
  }
  const Falloff fall{{at.centre.x - ox, at.centre.y - oy}, at.grid_rx, at.grid_ry};
  if (RasterResult res = FillCapsulesFaded(
          view, std::span<const Capsule>(lines.data(), static_cast<std::size_t>(count)), style.grid,
          fall);
      !res.ok()) {
    return res;
  }
  Rgba shadow = style.shadow;
  shadow.a = at.shadow_alpha;
  return FillSoftEllipse(view, {at.centre.x - ox, at.centre.y - oy}, at.shadow_rx, at.shadow_ry,
                         style.shadow_softness, shadow);
}

RasterResult DrawTrail(const Canvas& canvas, std::span<const Point3> path, const Point3& origin,
                       const FigureFit& fit, const OrbitCamera& camera, const RectI& clip,
                       float width, Rgba colour) {
  if (RasterResult r = ValidateCanvas(canvas); !r.ok()) return r;
  if (path.size() > static_cast<std::size_t>(kMaxTrailPoints) || !std::isfinite(width) ||
      width < 0 || width > kMaxShapeSize) {
    return {RasterStatus::kBadSize, -1};
  }
  if (!std::isfinite(origin.x) || !std::isfinite(origin.y) || !std::isfinite(origin.z) ||
      !std::isfinite(camera.azimuth) || !std::isfinite(camera.elevation)) {
    return {RasterStatus::kNonFiniteInput, -1};
  }
  const Canvas view = Crop(canvas, clip);
  if (view.width == 0 || path.size() < 2) return {};
  const float ox = static_cast<float>(std::max(clip.x, 0)),
              oy = static_cast<float>(std::max(clip.y, 0));
  std::array<StrokePoint, kMaxTrailPoints> pts;
  const int n = static_cast<int>(path.size());
  for (int i = 0; i < n; ++i) {
    const Point3& p = path[static_cast<std::size_t>(i)];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      return {RasterStatus::kNonFiniteInput, i};
    }
    const Vec2 px = ToPixels(fit, ProjectOrbitPoint(p, origin, camera));
    pts[static_cast<std::size_t>(i)] = {px.x - ox, px.y - oy,
                                        width * static_cast<float>(i) / static_cast<float>(n - 1)};
  }
  return DrawPolyline(view, std::span<const StrokePoint>(pts.data(), static_cast<std::size_t>(n)),
                      colour);
}

}  // namespace sketchmo::raster
