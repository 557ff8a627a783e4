// SPDX-License-Identifier: MIT
#include "firmware_app/pen/axis_map.h"

#include <algorithm>

namespace sketchmo::kiosk {
namespace {

// Axis spans in double: max - min of two int32 values does not fit an int32.
double Span(const AbsInfo& a) { return static_cast<double>(a.maximum) - a.minimum; }

// Physical extent of each native axis (mm when both resolutions are known, else units).
void Extents(const AbsInfo& x, const AbsInfo& y, double* ex, double* ey) {
  const bool mm = x.resolution > 0 && y.resolution > 0;
  *ex = Span(x) / (mm ? x.resolution : 1);
  *ey = Span(y) / (mm ? y.resolution : 1);
}

}  // namespace

const char* AxisMap::Problem(const AbsInfo& x, const AbsInfo& y, int rotate_degrees, int width,
                             int height) {
  if (rotate_degrees != 0 && rotate_degrees != 90 && rotate_degrees != 180 &&
      rotate_degrees != 270) {
    return "--rotate is not 0, 90, 180 or 270";
  }
  if (width < 2 || height < 2) return "the canvas is smaller than 2 x 2 pixels";
  if (x.maximum <= x.minimum || y.maximum <= y.minimum) {
    return "a position axis has no range (max <= min)";
  }
  double ex = 0, ey = 0;
  Extents(x, y, &ex, &ey);
  if (!(ex / ey <= kMaxAxisAspect && ey / ex <= kMaxAxisAspect)) {
    return "the position axes are degenerate (one is over 1000 times longer than the other)";
  }
  return nullptr;
}

bool AxisMap::Init(const AbsInfo& x, const AbsInfo& y, int rotate_degrees, int width, int height) {
  if (Problem(x, y, rotate_degrees, width, height) != nullptr) return false;
  x_ = x;
  y_ = y;
  rotate_ = rotate_degrees;
  width_ = width;
  height_ = height;
  double ex = 0, ey = 0;
  Extents(x, y, &ex, &ey);
  const bool quarter = rotate_ == 90 || rotate_ == 270;
  const double tw = quarter ? ey : ex, th = quarter ? ex : ey;
  // Pixel centres span (width - 1) x (height - 1): that is the canvas's aspect here.
  const double tablet_aspect = tw / th,
               canvas_aspect = static_cast<double>(width - 1) / (height - 1);
  u0_ = v0_ = 0;
  u1_ = v1_ = 1;
  if (tablet_aspect > canvas_aspect) {
    const double used = canvas_aspect / tablet_aspect;
    u0_ = (1 - used) / 2;
    u1_ = u0_ + used;
  } else {
    const double used = tablet_aspect / canvas_aspect;
    v0_ = (1 - used) / 2;
    v1_ = v0_ + used;
  }
  return true;
}

void AxisMap::Map(std::int32_t raw_x, std::int32_t raw_y, float* cx, float* cy) const {
  const double nx = (static_cast<double>(raw_x) - x_.minimum) / Span(x_);
  const double ny = (static_cast<double>(raw_y) - y_.minimum) / Span(y_);
  // Native (nx right, ny down) -> as the visitor sees the turned tablet.
  double u = nx, v = ny;
  switch (rotate_) {
    case 90:
      u = 1 - ny;
      v = nx;
      break;
    case 180:
      u = 1 - nx;
      v = 1 - ny;
      break;
    case 270:
      u = ny;
      v = 1 - nx;
      break;
    default:
      break;
  }
  const double fu = std::clamp((u - u0_) / (u1_ - u0_), 0.0, 1.0);
  const double fv = std::clamp((v - v0_) / (v1_ - v0_), 0.0, 1.0);
  *cx = static_cast<float>(fu * (width_ - 1));
  *cy = static_cast<float>(fv * (height_ - 1));
}

}  // namespace sketchmo::kiosk
