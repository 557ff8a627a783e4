// SPDX-License-Identifier: MIT
#include "tools/session_gen/pen_script.h"

#include <algorithm>
#include <cmath>

namespace sketchmo::session_gen {
namespace {

using namespace evcode;
constexpr std::int64_t kFrameUs = 5000;  // 200 Hz, a typical pen report rate
constexpr int kMscSerial = 0;

}  // namespace

PenScript::PenScript(const pen_session::EvdevDevice& device, int width, int height, int rotate,
                     std::uint32_t seed)
    : device_(device), width_(width), height_(height), rotate_(rotate), rng_(seed) {
  const auto get = [&](int code) {
    auto it = device.absinfo.find(code);
    return it == device.absinfo.end() ? AbsInfo{} : it->second;
  };
  ax_ = get(kAbsX);
  ay_ = get(kAbsY);
  ap_ = get(kAbsPressure);
  const bool mm = ax_.resolution > 0 && ay_.resolution > 0;
  const double ex = double(ax_.maximum - ax_.minimum) / (mm ? ax_.resolution : 1);
  const double ey = double(ay_.maximum - ay_.minimum) / (mm ? ay_.resolution : 1);
  const bool quarter = rotate == 90 || rotate == 270;
  const double ta = quarter ? ey / ex : ex / ey, ca = double(width - 1) / (height - 1);
  if (ta > ca) {
    u0_ = (1 - ca / ta) / 2;
    u1_ = u0_ + ca / ta;
  } else {
    v0_ = (1 - ta / ca) / 2;
    v1_ = v0_ + ta / ca;
  }
}

void PenScript::ToTablet(double cx, double cy, int* tx, int* ty) const {
  const double u = u0_ + (u1_ - u0_) * std::clamp(cx / (width_ - 1), 0.0, 1.0);
  const double v = v0_ + (v1_ - v0_) * std::clamp(cy / (height_ - 1), 0.0, 1.0);
  double nx = u, ny = v;  // undo the kiosk's turn
  if (rotate_ == 90) {
    nx = v;
    ny = 1 - u;
  } else if (rotate_ == 180) {
    nx = 1 - u;
    ny = 1 - v;
  } else if (rotate_ == 270) {
    nx = 1 - v;
    ny = u;
  }
  *tx = static_cast<int>(std::lround(ax_.minimum + nx * (ax_.maximum - ax_.minimum)));
  *ty = static_cast<int>(std::lround(ay_.minimum + ny * (ay_.maximum - ay_.minimum)));
}

void PenScript::Emit(int type, int code, int value) {
  events_.push_back(
      {t_us_, static_cast<std::uint16_t>(type), static_cast<std::uint16_t>(code), value});
}

void PenScript::Syn() {
  if (drop_next_) {
    // The kernel's buffer overflowed here: what follows up to the next report is lost.
    drop_next_ = false;
    Emit(kEvSyn, kSynDropped, 0);
    t_us_ += kFrameUs;
    Emit(kEvAbs, kAbsX, events_.size() > 3 ? events_[events_.size() - 3].value : 0);
  }
  Emit(kEvMsc, kMscSerial, 0x1234567);
  Emit(kEvSyn, kSynReport, 0);
  t_us_ += kFrameUs;
}

void PenScript::Position(const CanvasPoint& p) {
  int tx = 0, ty = 0;
  ToTablet(p.x, p.y, &tx, &ty);
  Emit(kEvAbs, kAbsX, tx);
  Emit(kEvAbs, kAbsY, ty);
  cursor_ = p;
}

void PenScript::Wait(double seconds) { t_us_ += static_cast<std::int64_t>(seconds * 1e6); }

void PenScript::EmptyFrame() {
  Emit(kEvSyn, kSynReport, 0);
  t_us_ += kFrameUs;
}

void PenScript::EnterProximity(const CanvasPoint& at) {
  if (in_proximity_) return;
  Position(at);
  Emit(kEvAbs, kAbsDistance, 20);
  Emit(kEvKey, kBtnToolPen, 1);
  Syn();
  in_proximity_ = true;
}

void PenScript::LeaveProximity() {
  if (!in_proximity_) return;
  Emit(kEvAbs, kAbsX, 0);
  Emit(kEvAbs, kAbsY, 0);
  Emit(kEvAbs, kAbsDistance, 0);
  Emit(kEvKey, kBtnToolPen, 0);
  Syn();
  in_proximity_ = false;
}

void PenScript::HoverTo(const CanvasPoint& to, double seconds) {
  if (!in_proximity_) EnterProximity(to);
  const CanvasPoint from = cursor_;
  const int frames = std::max(1, static_cast<int>(seconds * 1e6 / kFrameUs));
  for (int i = 1; i <= frames; ++i) {
    const double f = double(i) / frames;
    Position({from.x + f * (to.x - from.x), from.y + f * (to.y - from.y), 0});
    Emit(kEvAbs, kAbsDistance, 10);
    Syn();
  }
}

void PenScript::Stroke(const std::vector<CanvasPoint>& points, bool lift, bool begin) {
  if (points.empty()) return;
  if (begin) HoverTo(points.front(), 0.15);
  std::normal_distribution<double> noise(0.0, pressure_noise > 0 ? pressure_noise : 1e-9);
  auto pressure = [&](double p) {
    const double v = std::clamp(p + (pressure_noise > 0 ? noise(rng_) : 0.0), 0.02, 1.0);
    return static_cast<int>(std::lround(ap_.minimum + v * (ap_.maximum - ap_.minimum)));
  };
  for (std::size_t i = 0; i < points.size(); ++i) {
    Position(points[i]);
    Emit(kEvAbs, kAbsDistance, 0);
    Emit(kEvAbs, kAbsPressure, pressure(points[i].pressure));
    if (i == 0 && begin) Emit(kEvKey, kBtnTouch, 1);
    Syn();
  }
  if (!lift) return;
  Emit(kEvAbs, kAbsPressure, 0);
  Emit(kEvKey, kBtnTouch, 0);
  Syn();
}

void PenScript::Tap(double fx, double fy) {
  const CanvasPoint at{fx * (width_ - 1), fy * (height_ - 1), 0.5};
  Stroke({at, at, at});
  HoverTo(at, 0.1);
}

void PenScript::EraserTap(const CanvasPoint& at) {
  // Turning the pen over: the pen leaves, the eraser enters, touches, leaves.
  LeaveProximity();
  Wait(0.4);
  Position(at);
  Emit(kEvAbs, kAbsDistance, 20);
  Emit(kEvKey, kBtnToolRubber, 1);
  Syn();
  for (int i = 0; i < 3; ++i) {
    Position(at);
    Emit(kEvAbs, kAbsPressure, static_cast<int>(0.4 * ap_.maximum));
    if (i == 0) Emit(kEvKey, kBtnTouch, 1);
    Syn();
  }
  Emit(kEvAbs, kAbsPressure, 0);
  Emit(kEvKey, kBtnTouch, 0);
  Syn();
  Emit(kEvAbs, kAbsX, 0);
  Emit(kEvAbs, kAbsY, 0);
  Emit(kEvKey, kBtnToolRubber, 0);
  Syn();
  Wait(0.4);
}

void PenScript::SideButton() {
  Emit(kEvKey, kBtnStylus, 1);
  Syn();
  Wait(0.1);
  Emit(kEvKey, kBtnStylus, 0);
  Syn();
}

std::vector<CanvasPoint> Sample(const std::vector<CanvasPoint>& polyline, double step_px) {
  std::vector<CanvasPoint> out;
  if (polyline.empty()) return out;
  out.push_back(polyline.front());
  for (std::size_t i = 1; i < polyline.size(); ++i) {
    const CanvasPoint a = polyline[i - 1], b = polyline[i];
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    const int n = std::max(1, static_cast<int>(std::ceil(len / step_px)));
    for (int k = 1; k <= n; ++k) {
      const double f = double(k) / n;
      out.push_back({a.x + f * (b.x - a.x), a.y + f * (b.y - a.y),
                     a.pressure + f * (b.pressure - a.pressure)});
    }
  }
  return out;
}

}  // namespace sketchmo::session_gen
