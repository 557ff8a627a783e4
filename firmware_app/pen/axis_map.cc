// SPDX-License-Identifier: MIT
#include "firmware_app/pen/axis_map.h"

#include <algorithm>

namespace sketchmo::kiosk {

bool AxisMap::Init(const AbsInfo& x, const AbsInfo& y, int rotate_degrees, int width, int height) {
  if (rotate_degrees != 0 && rotate_degrees != 90 && rotate_degrees != 180 &&
      rotate_degrees != 270) {
    return false;
  }
  if (x.maximum <= x.minimum || y.maximum <= y.minimum || width < 2 || height < 2) return false;
  x_ = x;
  y_ = y;
  rotate_ = rotate_degrees;
  width_ = width;
  height_ = height;
  // Physical extent of each native axis (mm when both resolutions are known, else units).
  const bool mm = x.resolution > 0 && y.resolution > 0;
  const double ex = (static_cast<double>(x.maximum) - x.minimum) / (mm ? x.resolution : 1);
  const double ey = (static_cast<double>(y.maximum) - y.minimum) / (mm ? y.resolution : 1);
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
  const double nx = (static_cast<double>(raw_x) - x_.minimum) / (x_.maximum - x_.minimum);
  const double ny = (static_cast<double>(raw_y) - y_.minimum) / (y_.maximum - y_.minimum);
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
