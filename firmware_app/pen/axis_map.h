// SPDX-License-Identifier: MIT
// Tablet axes -> canvas pixels. The tablet may be mounted turned by 0, 90, 180 or 270 degrees
// clockwise (--rotate); after turning, the largest centred part of its surface with the
// canvas's aspect ratio maps onto the whole canvas (aspect kept, as the Wacom driver's "force
// proportions" does), so every pixel is reachable and a circle stays round. Positions outside
// that part clamp to the canvas edge.
#pragma once

#include "core/input/device.h"

namespace sketchmo::kiosk {

// An axis may be at most this many times longer than the other (after resolutions). Real
// tablets and touch screens are within 1:4; beyond this the used part of the surface would
// round to nothing and positions to NaN.
inline constexpr double kMaxAxisAspect = 1000;

class AxisMap {
 public:
  // Why Init would refuse these axes (a sentence), or nullptr when it would not: a rotation not
  // one of 0/90/180/270, a canvas under 2 pixels a side, an axis with max <= min, or axes whose
  // physical aspect is beyond kMaxAxisAspect. Any int32 min and max are handled (in double).
  static const char* Problem(const AbsInfo& x, const AbsInfo& y, int rotate_degrees, int width,
                             int height);
  // False when Problem() is not null. Axis resolutions (units/mm) are used for the physical
  // aspect when both are set.
  bool Init(const AbsInfo& x, const AbsInfo& y, int rotate_degrees, int width, int height);
  // Raw axis values -> canvas pixels (y down).
  void Map(std::int32_t raw_x, std::int32_t raw_y, float* cx, float* cy) const;
  int rotation() const { return rotate_; }

 private:
  AbsInfo x_{}, y_{};
  int rotate_ = 0;
  int width_ = 0, height_ = 0;
  // The used part of the turned tablet, in fractions of its turned width and height.
  double u0_ = 0, u1_ = 1, v0_ = 0, v1_ = 1;
};

}  // namespace sketchmo::kiosk
