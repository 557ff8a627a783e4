// SPDX-License-Identifier: MIT
#include "core/raster/stick_figure.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace sketchmo::raster {
namespace {

constexpr double kInfD = std::numeric_limits<double>::infinity();

enum Group : int { kBody = 0, kLeft = 1, kRight = 2 };

// A bone belongs to the side of the joint it ends at.
constexpr Group BoneGroup(const JointPair& bone) {
  switch (bone.to) {
    case kLElbow:
    case kLHand:
    case kLKnee:
    case kLFoot:
      return kLeft;
    case kRElbow:
    case kRHand:
    case kRKnee:
    case kRFoot:
      return kRight;
    default:
      return kBody;
  }
}

bool GoodStyle(const StickFigureStyle& s) {
  return std::isfinite(s.line_width) && s.line_width >= 0 && s.line_width <= kMaxShapeSize &&
         std::isfinite(s.head_fraction) && s.head_fraction >= 0 && s.head_fraction <= 0.5f &&
         std::isfinite(s.margin) && s.margin >= 0 && s.margin < 0.5f;
}

// The first joint with a NaN or infinite coordinate, or -1.
int FirstNonFiniteJoint(const Posture2D& posture) {
  for (int j = 0; j < kJointCount; ++j) {
    if (!std::isfinite(posture[j].x) || !std::isfinite(posture[j].y)) return j;
  }
  return -1;
}

// The largest s with s * den <= room; -1 when room < 0 (nothing fits), +inf when den is 0.
double Limit(double room, double den) {
  if (room < 0) return -1;
  return den > 0 ? room / den : kInfD;
}

}  // namespace

Bounds2 PostureBounds(const Posture2D& posture) {
  Bounds2 b{kInfD, kInfD, -kInfD, -kInfD};
  for (const Point2& p : posture) {
    b.x0 = std::min(b.x0, p.x), b.y0 = std::min(b.y0, p.y);
    b.x1 = std::max(b.x1, p.x), b.y1 = std::max(b.y1, p.y);
  }
  return b;
}

Bounds2 Union(const Bounds2& a, const Bounds2& b) {
  return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
}

RasterResult FitFigure(const Bounds2& content, const RectI& target, const StickFigureStyle& style,
                       FigureFit* out) {
  if (!GoodStyle(style)) return {RasterStatus::kBadSize, -1};
  const double ext_x = content.x1 - content.x0, ext_y = content.y1 - content.y0;
  if (!std::isfinite(ext_x) || !std::isfinite(ext_y) || ext_x < 0 || ext_y < 0) {
    return {RasterStatus::kNonFiniteInput, -1};
  }
  if (target.w <= 0 || target.h <= 0) return {RasterStatus::kTargetTooSmall, -1};
  const double margin = style.margin * std::min(target.w, target.h);
  // Room for the joints along each axis, once the margins and the 1 px AA border are taken off;
  // the padding is max(line_width / 2, head radius) on each side, and the head radius grows with
  // the scale s as head_fraction * s * extent.
  const double room_x = target.w - 2 * margin - 2, room_y = target.h - 2 * margin - 2;
  const double head = style.head_fraction * std::max(ext_x, ext_y);
  const double lw = style.line_width;
  double s = std::min({Limit(room_x - lw, ext_x), Limit(room_y - lw, ext_y),
                       Limit(room_x, ext_x + 2 * head), Limit(room_y, ext_y + 2 * head)});
  if (s < 0) return {RasterStatus::kTargetTooSmall, -1};
  if (!std::isfinite(s)) s = 0;  // every joint on one point: draw it at the centre
  out->scale = s;
  out->offset_x = target.x + 0.5 * target.w - s * 0.5 * (content.x0 + content.x1);
  out->offset_y = target.y + 0.5 * target.h + s * 0.5 * (content.y0 + content.y1);
  out->head_radius = static_cast<float>(s * head);
  return {};
}

RasterResult DrawStickFigure(const Canvas& canvas, const Posture2D& posture, const FigureFit& fit,
                             const RectI& clip, const StickFigureStyle& style) {
  if (RasterResult r = ValidateCanvas(canvas); !r.ok()) return r;
  if (const int j = FirstNonFiniteJoint(posture); j >= 0) {
    return {RasterStatus::kNonFiniteInput, j};
  }
  if (!GoodStyle(style)) return {RasterStatus::kBadSize, -1};
  const Canvas view = Crop(canvas, clip);
  if (view.width == 0) return {};  // nothing of the clip is on the canvas
  // Pixel coordinates relative to the cropped view.
  const double ox = fit.offset_x - std::max(clip.x, 0), oy = fit.offset_y - std::max(clip.y, 0);
  std::array<Vec2, kJointCount> px;
  for (int j = 0; j < kJointCount; ++j) {
    px[j] = {static_cast<float>(ox + fit.scale * posture[j].x),
             static_cast<float>(oy - fit.scale * posture[j].y)};
  }
  const float r = 0.5f * style.line_width;
  const Capsule head{px[kHead], px[kHead], fit.head_radius, fit.head_radius};
  std::array<Capsule, kBoneCount + 1> shapes;
  if (!style.colour_sides) {
    for (int b = 0; b < kBoneCount; ++b) shapes[b] = {px[kBones[b].from], px[kBones[b].to], r, r};
    shapes[kBoneCount] = head;
    return FillCapsules(view, shapes, style.body);
  }
  const Rgba colours[3] = {style.body, style.left, style.right};
  for (Group g : {kRight, kLeft, kBody}) {
    int n = 0;
    for (const JointPair& bone : kBones) {
      if (BoneGroup(bone) == g) shapes[n++] = {px[bone.from], px[bone.to], r, r};
    }
    if (g == kBody) shapes[n++] = head;
    const RasterResult res =
        FillCapsules(view, std::span<const Capsule>(shapes.data(), n), colours[g]);
    if (!res.ok()) return res;
  }
  return {};
}

RasterResult DrawStickFigure(const Canvas& canvas, const Posture2D& posture, const RectI& target,
                             const StickFigureStyle& style) {
  if (const int j = FirstNonFiniteJoint(posture); j >= 0) {
    return {RasterStatus::kNonFiniteInput, j};
  }
  FigureFit fit;
  if (RasterResult r = FitFigure(PostureBounds(posture), target, style, &fit); !r.ok()) return r;
  return DrawStickFigure(canvas, posture, fit, target, style);
}

RasterResult ProjectOrbit(const Pose3D& pose, const OrbitCamera& camera, Posture2D* out) {
  if (!std::isfinite(camera.azimuth) || !std::isfinite(camera.elevation)) {
    return {RasterStatus::kNonFiniteInput, -1};
  }
  for (int j = 0; j < kJointCount; ++j) {
    if (!std::isfinite(pose[j].x) || !std::isfinite(pose[j].y) || !std::isfinite(pose[j].z)) {
      return {RasterStatus::kNonFiniteInput, j};
    }
  }
  for (int j = 0; j < kJointCount; ++j)
    (*out)[j] = ProjectOrbitPoint(pose[j], pose[kPelvis], camera);
  return {};
}

Point2 ProjectOrbitPoint(const Point3& p, const Point3& origin, const OrbitCamera& camera) {
  const double sa = std::sin(camera.azimuth), ca = std::cos(camera.azimuth);
  const double se = std::sin(camera.elevation), ce = std::cos(camera.elevation);
  // right = (ca, 0, -sa); up = d x right = (-se sa, ce, -se ca).
  const double x = p.x - origin.x, y = p.y - origin.y, z = p.z - origin.z;
  return {ca * x - sa * z, -se * sa * x + ce * y - se * ca * z};
}

}  // namespace sketchmo::raster
