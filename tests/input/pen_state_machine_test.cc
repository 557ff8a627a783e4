// SPDX-License-Identifier: MIT
// The pen state machine on synthetic frames, one quirk per test. Devices are tables (libinput's
// litest habit); positions are raw device units.
#include "core/input/pen_state_machine.h"

#include <gtest/gtest.h>
#include <linux/input-event-codes.h>

#include <initializer_list>
#include <memory>
#include <vector>

#include "tests/support/alloc_counter.h"

namespace sketchmo {
namespace {

using namespace evcode;

static_assert(kEvSyn == EV_SYN && kEvKey == EV_KEY && kEvAbs == EV_ABS && kEvMsc == EV_MSC);
static_assert(kEvSw == EV_SW && kEvLed == EV_LED && kEvMax == EV_MAX && kEvRel == EV_REL);
static_assert(kSynReport == SYN_REPORT && kSynDropped == SYN_DROPPED &&
              kSynMtReport == SYN_MT_REPORT);
static_assert(kBtnLeft == BTN_LEFT && kBtnToolPen == BTN_TOOL_PEN &&
              kBtnToolRubber == BTN_TOOL_RUBBER && kBtnToolBrush == BTN_TOOL_BRUSH &&
              kBtnToolPencil == BTN_TOOL_PENCIL && kBtnToolAirbrush == BTN_TOOL_AIRBRUSH &&
              kBtnToolFinger == BTN_TOOL_FINGER && kBtnToolMouse == BTN_TOOL_MOUSE &&
              kBtnToolLens == BTN_TOOL_LENS && kBtnStylus3 == BTN_STYLUS3 &&
              kBtnTouch == BTN_TOUCH && kBtnStylus == BTN_STYLUS && kBtnStylus2 == BTN_STYLUS2 &&
              kBtnToolDoubletap == BTN_TOOL_DOUBLETAP && kKeyMax == KEY_MAX);
static_assert(kAbsX == ABS_X && kAbsY == ABS_Y && kAbsPressure == ABS_PRESSURE &&
              kAbsDistance == ABS_DISTANCE && kAbsTiltX == ABS_TILT_X && kAbsTiltY == ABS_TILT_Y &&
              kAbsMtSlot == ABS_MT_SLOT && kAbsMtPositionX == ABS_MT_POSITION_X &&
              kAbsMtPositionY == ABS_MT_POSITION_Y && kAbsMtTrackingId == ABS_MT_TRACKING_ID &&
              kAbsMtPressure == ABS_MT_PRESSURE && kAbsMax == ABS_MAX &&
              kInputPropDirect == INPUT_PROP_DIRECT);

// An Intuos-like pen: tool keys, BTN_TOUCH, pressure 0..2047, old-style tilt 0..127.
DeviceDescription WacomPen() {
  DeviceDescription d;
  for (int k :
       {kBtnToolPen, kBtnToolRubber, kBtnToolLens, kBtnTouch, kBtnStylus, kBtnStylus2, kBtnLeft}) {
    d.keys.set(k);
  }
  d.SetAbs(kAbsX, 0, 44704);
  d.SetAbs(kAbsY, 0, 27940);
  d.SetAbs(kAbsPressure, 0, 2047);
  d.SetAbs(kAbsTiltX, 0, 127);
  d.SetAbs(kAbsTiltY, 0, 127);
  return d;
}

// A UC-Logic-like tablet: no tool keys at all, contact by BTN_TOUCH.
DeviceDescription NoToolTablet() {
  DeviceDescription d;
  d.keys.set(kBtnTouch);
  d.keys.set(kBtnStylus);
  d.SetAbs(kAbsX, 0, 32767, 235);
  d.SetAbs(kAbsY, 0, 32767, 323);
  d.SetAbs(kAbsPressure, 0, 1023);
  return d;
}

// A tablet with neither tool keys nor BTN_TOUCH: contact from pressure alone.
DeviceDescription PressureOnlyTablet() {
  DeviceDescription d;
  d.keys.set(kBtnStylus);
  d.SetAbs(kAbsX, 0, 10000);
  d.SetAbs(kAbsY, 0, 10000);
  d.SetAbs(kAbsPressure, 100, 1100);  // a non-zero minimum, as some tablets report
  return d;
}

// A touch screen with single-touch emulation and multi-touch slots.
DeviceDescription TouchScreen(bool single_touch_axes) {
  DeviceDescription d;
  if (single_touch_axes) {
    d.keys.set(kBtnTouch);
    d.SetAbs(kAbsX, 0, 4095);
    d.SetAbs(kAbsY, 0, 4095);
  }
  d.SetAbs(kAbsMtSlot, 0, 9);
  d.SetAbs(kAbsMtTrackingId, 0, 65535);
  d.SetAbs(kAbsMtPositionX, 0, 4095);
  d.SetAbs(kAbsMtPositionY, 0, 4095);
  d.direct = true;
  return d;
}

struct Ev {
  std::uint16_t type;
  std::uint16_t code;
  std::int32_t value;
};

class Harness {
 public:
  explicit Harness(const DeviceDescription& device, int max_strokes = 8, int points = 64,
                   PenConfig config = {})
      : infos_(max_strokes),
        points_(static_cast<std::size_t>(max_strokes) * points),
        store_(std::make_unique<StrokeStore>(std::span<StrokeInfo>(infos_),
                                             std::span<StrokePoint>(points_))) {
    status_ = machine_.Init(device, config, store_.get());
  }

  // Feeds one frame (the events, then SYN_REPORT at time t) and records what came out.
  std::vector<PenEvent> Frame(std::int64_t t, std::initializer_list<Ev> events) {
    std::vector<PenEvent> out;
    for (const Ev& e : events) Collect(machine_.Feed({t, e.type, e.code, e.value}), &out);
    Collect(machine_.Feed({t, kEvSyn, kSynReport, 0}), &out);
    return out;
  }
  std::vector<PenEvent> Raw(std::int64_t t, Ev e) {
    std::vector<PenEvent> out;
    Collect(machine_.Feed({t, e.type, e.code, e.value}), &out);
    return out;
  }
  std::vector<PenEvent> Resync(const DeviceSnapshot& s, std::int64_t t) {
    std::vector<PenEvent> out;
    Collect(machine_.Resync(s, t), &out);
    return out;
  }
  int Count(PenEventKind kind) const {
    int n = 0;
    for (const PenEvent& e : all_) n += e.kind == kind;
    return n;
  }
  const std::vector<PenEvent>& all() const { return all_; }
  PenStatus status() const { return status_; }
  PenStateMachine& machine() { return machine_; }
  StrokeStore& store() { return *store_; }

 private:
  void Collect(std::span<const PenEvent> events, std::vector<PenEvent>* out) {
    for (const PenEvent& e : events) {
      out->push_back(e);
      all_.push_back(e);
    }
  }

  std::vector<StrokeInfo> infos_;
  std::vector<StrokePoint> points_;
  std::unique_ptr<StrokeStore> store_;
  PenStateMachine machine_;
  PenStatus status_;
  std::vector<PenEvent> all_;
};

std::vector<PenEventKind> Kinds(const std::vector<PenEvent>& events) {
  std::vector<PenEventKind> k;
  for (const PenEvent& e : events) k.push_back(e.kind);
  return k;
}

using K = PenEventKind;

TEST(PenMachine, TiltDegreesInThreeConventions) {
  EXPECT_NEAR(TiltDegrees(AbsInfo{0, -64, 63, 0, 0, 57}, 57), 57.29578, 1e-4);  // 1 rad
  EXPECT_NEAR(TiltDegrees(AbsInfo{0, -9000, 9000, 0, 0, 5730}, 4500), 44.99669, 1e-4);
  EXPECT_DOUBLE_EQ(TiltDegrees(AbsInfo{0, 0, 127, 0, 0, 0}, 64), 0.0);
  EXPECT_DOUBLE_EQ(TiltDegrees(AbsInfo{0, 0, 127, 0, 0, 0}, 100), 36.0);
}

TEST(PenMachine, InitRejectsUnusableDevicesAndConfigs) {
  EXPECT_EQ(Harness(DeviceDescription{}).status(), PenStatus::kNoPosition);
  DeviceDescription hover_only;
  hover_only.keys.set(kBtnToolPen);
  hover_only.SetAbs(kAbsX, 0, 100);
  hover_only.SetAbs(kAbsY, 0, 100);
  EXPECT_EQ(Harness(hover_only).status(), PenStatus::kNoContactSource);
  DeviceDescription flat = PressureOnlyTablet();
  flat.SetAbs(kAbsPressure, 5, 5);
  EXPECT_EQ(Harness(flat).status(), PenStatus::kBadPressureRange);
  PenConfig bad;
  bad.pressure_up = 0.5f;
  bad.pressure_down = 0.1f;
  EXPECT_EQ(Harness(WacomPen(), 8, 64, bad).status(), PenStatus::kBadConfig);
  EXPECT_EQ(Harness(WacomPen(), 8, 1).status(), PenStatus::kBadStore);
  EXPECT_STREQ(PenStatusMessage(PenStatus::kNoPosition),
               "device has no ABS_X/ABS_Y (nor ABS_MT_POSITION_X/Y for touch)");
  Harness ok(WacomPen());
  EXPECT_EQ(ok.status(), PenStatus::kOk);
  EXPECT_EQ(ok.machine().mode(), InputMode::kPen);
  EXPECT_EQ(ok.machine().contact_source(), ContactSource::kTouchButton);
  // An unusable machine ignores input.
  Harness broken(DeviceDescription{});
  EXPECT_TRUE(broken.Frame(0, {{kEvKey, kBtnTouch, 1}}).empty());
}

TEST(PenMachine, ModeIsChosenFromTheDescription) {
  EXPECT_EQ(Harness(NoToolTablet()).machine().mode(), InputMode::kPen);
  EXPECT_EQ(Harness(PressureOnlyTablet()).machine().mode(), InputMode::kPen);
  EXPECT_EQ(Harness(PressureOnlyTablet()).machine().contact_source(), ContactSource::kPressure);
  EXPECT_EQ(Harness(TouchScreen(true)).machine().mode(), InputMode::kTouch);
  EXPECT_EQ(Harness(TouchScreen(false)).machine().mode(), InputMode::kTouch);
}

TEST(PenMachine, HoverThenStrokeThenProximityOut) {
  Harness h(WacomPen());
  auto e = h.Frame(1000, {{kEvAbs, kAbsX, 100}, {kEvAbs, kAbsY, 200}, {kEvKey, kBtnToolPen, 1}});
  ASSERT_EQ(Kinds(e), (std::vector<K>{K::kProximityIn, K::kHover}));
  EXPECT_EQ(e[0].tool, PenTool::kPen);
  EXPECT_EQ(e[1].point.x, 100);
  EXPECT_EQ(e[1].point.y, 200);
  EXPECT_EQ(Kinds(h.Frame(2000, {{kEvAbs, kAbsX, 110}})), (std::vector<K>{K::kHover}));
  // A frame that only changes tilt moves nothing.
  EXPECT_TRUE(h.Frame(2500, {{kEvAbs, kAbsTiltX, 80}, {kEvAbs, kAbsTiltY, 30}}).empty());
  EXPECT_EQ(h.machine().state().tilt_x, 80);
  EXPECT_EQ(h.machine().state().tilt_y, 30);

  e = h.Frame(3000, {{kEvAbs, kAbsPressure, 1023}, {kEvKey, kBtnTouch, 1}});
  ASSERT_EQ(Kinds(e), (std::vector<K>{K::kStrokeBegin}));
  EXPECT_EQ(e[0].stroke, 0);
  EXPECT_NEAR(e[0].point.pressure, 1023.0 / 2047, 1e-6);
  e = h.Frame(4000, {{kEvAbs, kAbsX, 120}, {kEvAbs, kAbsY, 210}, {kEvAbs, kAbsPressure, 2047}});
  ASSERT_EQ(Kinds(e), (std::vector<K>{K::kStrokeMove}));
  EXPECT_FLOAT_EQ(e[0].point.pressure, 1.0f);
  // Pressure alone is a sample too; tilt alone is not.
  EXPECT_EQ(Kinds(h.Frame(5000, {{kEvAbs, kAbsPressure, 0}})), (std::vector<K>{K::kStrokeMove}));
  EXPECT_TRUE(h.Frame(5500, {{kEvAbs, kAbsTiltX, 70}}).empty());
  e = h.Frame(6000, {{kEvKey, kBtnTouch, 0}});
  ASSERT_EQ(Kinds(e), (std::vector<K>{K::kStrokeEnd}));
  e = h.Frame(7000, {{kEvAbs, kAbsX, 0}, {kEvAbs, kAbsY, 0}, {kEvKey, kBtnToolPen, 0}});
  ASSERT_EQ(Kinds(e), (std::vector<K>{K::kProximityOut}));
  EXPECT_EQ(e[0].point.x, 120);  // the last real position, not the zeroed axes

  ASSERT_EQ(h.store().size(), 1);
  const StrokeInfo& s = h.store().info(0);
  EXPECT_EQ(s.start_us, 3000);
  EXPECT_EQ(s.end_us, 6000);
  EXPECT_FALSE(s.open);
  EXPECT_EQ(s.tool, PenTool::kPen);
  const auto pts = h.store().points(0);
  ASSERT_EQ(pts.size(), 3u);
  EXPECT_EQ(pts[0].x, 110);
  EXPECT_EQ(pts[0].y, 200);
  EXPECT_EQ(pts[0].time_us, 3000);
  EXPECT_NEAR(pts[0].pressure, 1023.0 / 2047, 1e-6);
  EXPECT_EQ(pts[1], (StrokePoint{120, 210, 1.0f, 4000}));
  EXPECT_EQ(pts[2], (StrokePoint{120, 210, 0.0f, 5000}));
}

TEST(PenMachine, ZeroedAxesOnProximityOutDoNotDrawToTheOrigin) {
  // The Wacom prox-out frame lifts, drops the tool and zeroes every axis at once.
  Harness h(WacomPen());
  h.Frame(0, {{kEvAbs, kAbsX, 5000}, {kEvAbs, kAbsY, 6000}, {kEvKey, kBtnToolPen, 1}});
  h.Frame(10, {{kEvAbs, kAbsPressure, 900}, {kEvKey, kBtnTouch, 1}});
  h.Frame(20, {{kEvAbs, kAbsX, 5100}, {kEvAbs, kAbsPressure, 800}});
  const auto e = h.Frame(30, {{kEvAbs, kAbsX, 0},
                              {kEvAbs, kAbsY, 0},
                              {kEvAbs, kAbsPressure, 0},
                              {kEvAbs, kAbsTiltX, 0},
                              {kEvKey, kBtnTouch, 0},
                              {kEvKey, kBtnToolPen, 0}});
  ASSERT_EQ(Kinds(e), (std::vector<K>{K::kStrokeEnd, K::kProximityOut}));
  EXPECT_EQ(e[0].point.x, 5100);
  ASSERT_EQ(h.store().size(), 1);
  for (const StrokePoint& p : h.store().points(0)) {
    EXPECT_FALSE(p.x == 0 && p.y == 0);
  }
  EXPECT_EQ(h.store().points(0).size(), 2u);
  for (const PenEvent& ev : h.all()) EXPECT_FALSE(ev.point.x == 0 && ev.point.y == 0);
  // The next proximity starts from the new position, with no line from the old one.
  const auto in =
      h.Frame(40, {{kEvAbs, kAbsX, 300}, {kEvAbs, kAbsY, 400}, {kEvKey, kBtnToolPen, 1}});
  ASSERT_EQ(Kinds(in), (std::vector<K>{K::kProximityIn, K::kHover}));
  EXPECT_EQ(in[1].point.x, 300);
}

TEST(PenMachine, TabletWithoutToolKeysDrawsWithBtnTouch) {
  Harness h(NoToolTablet());
  auto e = h.Frame(0, {{kEvAbs, kAbsX, 9870}, {kEvAbs, kAbsY, 8000}});
  ASSERT_EQ(Kinds(e), (std::vector<K>{K::kProximityIn, K::kHover}));
  EXPECT_TRUE(h.machine().state().implicit_tool);
  e = h.Frame(8000, {{kEvKey, kBtnTouch, 1}, {kEvAbs, kAbsPressure, 300}});
  ASSERT_EQ(Kinds(e), (std::vector<K>{K::kStrokeBegin}));
  h.Frame(16000, {{kEvAbs, kAbsX, 9900}});
  e = h.Frame(24000, {{kEvKey, kBtnTouch, 0}, {kEvAbs, kAbsPressure, 0}});
  ASSERT_EQ(Kinds(e), (std::vector<K>{K::kStrokeEnd}));
  EXPECT_EQ(h.store().size(), 1);
  EXPECT_EQ(h.store().points(0).size(), 2u);
  // Still "in proximity" (the device cannot say otherwise): hovering goes on.
  EXPECT_EQ(Kinds(h.Frame(32000, {{kEvAbs, kAbsX, 9950}})), (std::vector<K>{K::kHover}));
}

TEST(PenMachine, PressureThresholdWithHysteresisWhenThereIsNoBtnTouch) {
  Harness h(PressureOnlyTablet());  // range 100..1100: down above 120, up at or below 110
  h.Frame(0, {{kEvAbs, kAbsX, 50}, {kEvAbs, kAbsY, 60}, {kEvAbs, kAbsPressure, 100}});
  EXPECT_EQ(Kinds(h.Frame(1, {{kEvAbs, kAbsPressure, 120}})), (std::vector<K>{}));
  auto e = h.Frame(2, {{kEvAbs, kAbsPressure, 121}});
  ASSERT_EQ(Kinds(e), (std::vector<K>{K::kStrokeBegin}));
  EXPECT_NEAR(e[0].point.pressure, 0.021f, 1e-6);
  // Between the two thresholds: still touching.
  EXPECT_EQ(Kinds(h.Frame(3, {{kEvAbs, kAbsPressure, 115}, {kEvAbs, kAbsX, 51}})),
            (std::vector<K>{K::kStrokeMove}));
  EXPECT_EQ(Kinds(h.Frame(4, {{kEvAbs, kAbsPressure, 110}})), (std::vector<K>{K::kStrokeEnd}));
  h.Frame(5, {{kEvAbs, kAbsPressure, 600}});
  h.Frame(6, {{kEvAbs, kAbsPressure, 0}});  // below the minimum: clamped to 0
  EXPECT_EQ(h.Count(K::kStrokeBegin), 2);
  EXPECT_EQ(h.Count(K::kStrokeEnd), 2);
  EXPECT_EQ(h.store().size(), 2);
}

TEST(PenMachine, PenAlreadyHoveringAtStartNeedsNoProximityIn) {
  Harness h(WacomPen());
  // No BTN_TOOL_PEN 1 ever: the recording started while the pen hovered.
  auto e = h.Frame(0, {{kEvAbs, kAbsX, 7000}, {kEvAbs, kAbsY, 3000}});
  ASSERT_EQ(Kinds(e), (std::vector<K>{K::kProximityIn, K::kHover}));
  EXPECT_EQ(e[0].tool, PenTool::kPen);
  EXPECT_TRUE(h.machine().state().implicit_tool);
  h.Frame(10, {{kEvKey, kBtnTouch, 1}, {kEvAbs, kAbsPressure, 500}});
  h.Frame(20, {{kEvAbs, kAbsX, 7100}});
  h.Frame(30, {{kEvKey, kBtnTouch, 0}});
  // The first tool event is a release.
  e = h.Frame(40, {{kEvAbs, kAbsX, 0}, {kEvAbs, kAbsY, 0}, {kEvKey, kBtnToolPen, 0}});
  ASSERT_EQ(Kinds(e), (std::vector<K>{K::kProximityOut}));
  EXPECT_EQ(h.store().size(), 1);
  EXPECT_EQ(h.machine().state().tool, PenTool::kNone);
  // Once tool keys have been seen, stray axis frames with no tool do not mean proximity...
  EXPECT_TRUE(h.Frame(50, {{kEvAbs, kAbsX, 10}}).empty());
  // ... but a touch does.
  e = h.Frame(60, {{kEvKey, kBtnTouch, 1}});
  ASSERT_EQ(Kinds(e), (std::vector<K>{K::kProximityIn, K::kStrokeBegin}));
}

TEST(PenMachine, EraserContactUndoesTheLastStrokeAndDrawsNothing) {
  Harness h(WacomPen());
  auto stroke = [&](std::int64_t t, int x) {
    h.Frame(t, {{kEvAbs, kAbsX, x}, {kEvAbs, kAbsY, 100}, {kEvKey, kBtnToolPen, 1}});
    h.Frame(t + 1, {{kEvKey, kBtnTouch, 1}, {kEvAbs, kAbsPressure, 100}});
    h.Frame(t + 2, {{kEvAbs, kAbsX, x + 5}});
    h.Frame(t + 3, {{kEvKey, kBtnTouch, 0}, {kEvAbs, kAbsPressure, 0}});
    h.Frame(t + 4, {{kEvAbs, kAbsX, 0}, {kEvAbs, kAbsY, 0}, {kEvKey, kBtnToolPen, 0}});
  };
  stroke(0, 1000);
  stroke(100, 2000);
  ASSERT_EQ(h.store().size(), 2);
  auto e = h.Frame(200, {{kEvAbs, kAbsX, 3000}, {kEvAbs, kAbsY, 100}, {kEvKey, kBtnToolRubber, 1}});
  ASSERT_EQ(Kinds(e), (std::vector<K>{K::kProximityIn, K::kHover}));
  EXPECT_EQ(e[0].tool, PenTool::kEraser);
  e = h.Frame(201, {{kEvKey, kBtnTouch, 1}, {kEvAbs, kAbsPressure, 500}});
  ASSERT_EQ(Kinds(e), (std::vector<K>{K::kUndo}));
  EXPECT_EQ(e[0].stroke, 1);
  EXPECT_TRUE(h.Frame(202, {{kEvAbs, kAbsX, 3050}}).empty());  // rubbing draws nothing
  EXPECT_TRUE(h.Frame(203, {{kEvKey, kBtnTouch, 0}}).empty());
  ASSERT_EQ(h.store().size(), 1);
  EXPECT_EQ(h.store().points(0)[0].x, 1000);
  // Two more eraser contacts: the first stroke goes, then there is nothing left to undo.
  h.Frame(204, {{kEvKey, kBtnTouch, 1}});
  h.Frame(205, {{kEvKey, kBtnTouch, 0}});
  e = h.Frame(206, {{kEvKey, kBtnTouch, 1}});
  ASSERT_EQ(Kinds(e), (std::vector<K>{K::kUndo}));
  EXPECT_EQ(e[0].stroke, -1);
  EXPECT_EQ(h.store().size(), 0);
  EXPECT_EQ(h.Count(K::kStrokeBegin), 2);
}

TEST(PenMachine, SwitchingPenToEraserInOneFrameEndsTheStroke) {
  Harness h(WacomPen());
  h.Frame(0, {{kEvAbs, kAbsX, 10}, {kEvAbs, kAbsY, 10}, {kEvKey, kBtnToolPen, 1}});
  h.Frame(1, {{kEvKey, kBtnTouch, 1}});
  const auto e = h.Frame(2, {{kEvKey, kBtnToolPen, 0}, {kEvKey, kBtnToolRubber, 1}});
  ASSERT_EQ(Kinds(e), (std::vector<K>{K::kStrokeEnd, K::kProximityOut, K::kProximityIn, K::kUndo}));
  EXPECT_EQ(e[1].tool, PenTool::kPen);
  EXPECT_EQ(e[2].tool, PenTool::kEraser);
  EXPECT_EQ(h.store().size(), 0);  // the eraser, still touching, took the stroke back
}

TEST(PenMachine, SideButtonsAreReportedWhileHoveringAndDrawing) {
  Harness h(WacomPen());
  h.Frame(0, {{kEvAbs, kAbsX, 10}, {kEvAbs, kAbsY, 10}, {kEvKey, kBtnToolPen, 1}});
  auto e = h.Frame(1, {{kEvKey, kBtnStylus, 1}});
  ASSERT_EQ(Kinds(e), (std::vector<K>{K::kButton}));
  EXPECT_EQ(e[0].button, kBtnStylus);
  EXPECT_TRUE(e[0].pressed);
  EXPECT_TRUE(h.machine().state().stylus);
  e = h.Frame(2, {{kEvKey, kBtnStylus, 0}, {kEvKey, kBtnStylus2, 1}, {kEvKey, kBtnTouch, 1}});
  ASSERT_EQ(Kinds(e), (std::vector<K>{K::kStrokeBegin, K::kButton, K::kButton}));
  EXPECT_EQ(e[1].button, kBtnStylus);
  EXPECT_FALSE(e[1].pressed);
  EXPECT_EQ(e[2].button, kBtnStylus2);
  EXPECT_TRUE(e[2].pressed);
  // Released in the prox-out frame: still reported.
  e = h.Frame(3, {{kEvKey, kBtnTouch, 0}, {kEvKey, kBtnStylus2, 0}, {kEvKey, kBtnToolPen, 0}});
  ASSERT_EQ(Kinds(e), (std::vector<K>{K::kStrokeEnd, K::kProximityOut, K::kButton}));
  EXPECT_FALSE(e[2].pressed);
  // A repeated value (no change) is not a press.
  EXPECT_TRUE(h.Frame(4, {{kEvKey, kBtnStylus2, 0}}).empty());
}

TEST(PenMachine, CursorToolsNeverDraw) {
  Harness h(WacomPen());
  auto e = h.Frame(0, {{kEvAbs, kAbsX, 10}, {kEvAbs, kAbsY, 10}, {kEvKey, kBtnToolLens, 1}});
  ASSERT_EQ(Kinds(e), (std::vector<K>{K::kProximityIn}));
  EXPECT_EQ(e[0].tool, PenTool::kCursor);
  EXPECT_TRUE(h.Frame(1, {{kEvKey, kBtnLeft, 1}, {kEvAbs, kAbsX, 50}}).empty());
  EXPECT_TRUE(h.Frame(2, {{kEvKey, kBtnTouch, 1}, {kEvAbs, kAbsX, 60}}).empty());
  EXPECT_EQ(h.store().size(), 0);
}

TEST(PenMachine, SynDroppedMidStrokeResyncsAndContinuesTheStroke) {
  Harness h(WacomPen());
  h.Frame(0, {{kEvAbs, kAbsX, 100}, {kEvAbs, kAbsY, 100}, {kEvKey, kBtnToolPen, 1}});
  h.Frame(10, {{kEvKey, kBtnTouch, 1}, {kEvAbs, kAbsPressure, 1000}});
  h.Frame(20, {{kEvAbs, kAbsX, 110}});
  h.Raw(25, {kEvAbs, kAbsX, 115});  // a partial frame the kernel then gave up on
  auto e = h.Raw(30, {kEvSyn, kSynDropped, 0});
  ASSERT_EQ(Kinds(e), (std::vector<K>{K::kDropped}));
  EXPECT_TRUE(h.machine().dropping());
  // Everything up to the next SYN_REPORT is thrown away, including a lift.
  EXPECT_TRUE(h.Raw(31, {kEvAbs, kAbsX, 9999}).empty());
  EXPECT_TRUE(h.Raw(32, {kEvKey, kBtnTouch, 0}).empty());
  EXPECT_TRUE(h.Raw(33, {kEvSyn, kSynReport, 0}).empty());
  EXPECT_FALSE(h.machine().dropping());
  EXPECT_EQ(h.machine().counters().drops, 1);
  EXPECT_EQ(h.machine().counters().discarded_events, 3);
  // libevdev's view: still touching with the pen, further along.
  DeviceSnapshot snap;
  snap.keys.set(kBtnToolPen);
  snap.keys.set(kBtnTouch);
  snap.abs[kAbsX] = 200;
  snap.abs[kAbsY] = 150;
  snap.abs[kAbsPressure] = 1200;
  e = h.Resync(snap, 40);
  ASSERT_EQ(Kinds(e), (std::vector<K>{K::kStrokeMove, K::kResynced}));
  EXPECT_EQ(e[0].point.x, 200);
  EXPECT_EQ(e[0].stroke, 0);
  h.Frame(50, {{kEvKey, kBtnTouch, 0}});
  ASSERT_EQ(h.store().size(), 1);
  const auto pts = h.store().points(0);
  ASSERT_EQ(pts.size(), 3u);
  EXPECT_EQ(pts[1].x, 110);
  EXPECT_EQ(pts[2].x, 200);
  for (const StrokePoint& p : pts) EXPECT_NE(p.x, 9999);
}

TEST(PenMachine, SynDroppedThenSnapshotOutOfProximityEndsTheStrokeWithoutALineToZero) {
  Harness h(WacomPen());
  h.Frame(0, {{kEvAbs, kAbsX, 100}, {kEvAbs, kAbsY, 100}, {kEvKey, kBtnToolPen, 1}});
  h.Frame(10, {{kEvKey, kBtnTouch, 1}});
  h.Raw(20, {kEvSyn, kSynDropped, 0});
  h.Raw(21, {kEvSyn, kSynReport, 0});
  const auto e = h.Resync(DeviceSnapshot{}, 30);  // nothing pressed, all axes 0
  ASSERT_EQ(Kinds(e), (std::vector<K>{K::kStrokeEnd, K::kProximityOut, K::kResynced}));
  ASSERT_EQ(h.store().size(), 1);
  EXPECT_EQ(h.store().points(0).size(), 1u);
  EXPECT_EQ(h.store().info(0).end_us, 30);
  EXPECT_EQ(h.machine().state().tool, PenTool::kNone);
}

TEST(PenMachine, SynDroppedWithoutResyncGoesOnFromTheNextFrames) {
  Harness h(WacomPen());
  h.Frame(0, {{kEvAbs, kAbsX, 100}, {kEvAbs, kAbsY, 100}, {kEvKey, kBtnToolPen, 1}});
  h.Frame(10, {{kEvKey, kBtnTouch, 1}});
  h.Raw(20, {kEvSyn, kSynDropped, 0});
  h.Raw(21, {kEvKey, kBtnTouch, 0});
  h.Raw(22, {kEvSyn, kSynReport, 0});
  // libevdev's synthetic sync frame (or simply the next real frame).
  const auto e = h.Frame(30, {{kEvAbs, kAbsX, 300}, {kEvKey, kBtnTouch, 0}});
  ASSERT_EQ(Kinds(e), (std::vector<K>{K::kStrokeEnd, K::kHover}));
  EXPECT_EQ(h.store().size(), 1);
}

TEST(PenMachine, ResyncAtStartPutsAHoveringPenInProximity) {
  Harness h(WacomPen());
  DeviceSnapshot snap;
  snap.keys.set(kBtnToolPen);
  snap.abs[kAbsX] = 4000;
  snap.abs[kAbsY] = 5000;
  const auto e = h.Resync(snap, 0);
  ASSERT_EQ(Kinds(e), (std::vector<K>{K::kProximityIn, K::kHover, K::kResynced}));
  EXPECT_FALSE(h.machine().state().implicit_tool);
  EXPECT_EQ(e[1].point.x, 4000);
}

TEST(PenMachine, LongStrokeIsDecimatedNotTruncated) {
  Harness h(WacomPen(), 4, 8);  // 8 points per stroke
  h.Frame(0, {{kEvAbs, kAbsX, 0}, {kEvAbs, kAbsY, 1}, {kEvKey, kBtnToolPen, 1}});
  h.Frame(1, {{kEvKey, kBtnTouch, 1}, {kEvAbs, kAbsPressure, 10}});
  for (int i = 1; i <= 100; ++i) h.Frame(1 + i, {{kEvAbs, kAbsX, i}});
  h.Frame(200, {{kEvKey, kBtnTouch, 0}});
  ASSERT_EQ(h.store().size(), 1);
  const StrokeInfo& s = h.store().info(0);
  EXPECT_TRUE(s.decimated());
  EXPECT_EQ(s.samples, 101);
  const auto pts = h.store().points(0);
  ASSERT_LE(pts.size(), 8u);
  ASSERT_GE(pts.size(), 4u);
  EXPECT_EQ(pts.front().x, 0);
  EXPECT_EQ(pts.back().x, 100);  // the real end of the stroke is kept
  for (std::size_t i = 1; i < pts.size(); ++i) {
    EXPECT_GT(pts[i].x, pts[i - 1].x);
    EXPECT_GT(pts[i].time_us, pts[i - 1].time_us);
  }
  // Every event was still reported, so a live drawing loses nothing.
  EXPECT_EQ(h.Count(K::kStrokeMove), 100);
}

TEST(PenMachine, FullStoreRefusesNewStrokesGracefully) {
  Harness h(WacomPen(), 2, 8);
  h.Frame(0, {{kEvAbs, kAbsX, 10}, {kEvAbs, kAbsY, 10}, {kEvKey, kBtnToolPen, 1}});
  for (int i = 0; i < 3; ++i) {
    h.Frame(10 * i + 1, {{kEvKey, kBtnTouch, 1}});
    h.Frame(10 * i + 2, {{kEvAbs, kAbsX, 20 + i}});
    h.Frame(10 * i + 3, {{kEvKey, kBtnTouch, 0}});
  }
  EXPECT_EQ(h.Count(K::kStrokeBegin), 2);
  EXPECT_EQ(h.Count(K::kStoreFull), 1);
  EXPECT_EQ(h.Count(K::kStrokeEnd), 2);
  EXPECT_EQ(h.store().size(), 2);
  // Undo frees a slot; the next contact draws again.
  h.Frame(100, {{kEvKey, kBtnToolPen, 0}, {kEvKey, kBtnToolRubber, 1}});
  h.Frame(101, {{kEvKey, kBtnTouch, 1}});
  h.Frame(102, {{kEvKey, kBtnTouch, 0}, {kEvKey, kBtnToolRubber, 0}});
  h.Frame(103, {{kEvKey, kBtnToolPen, 1}, {kEvKey, kBtnTouch, 1}});
  EXPECT_EQ(h.Count(K::kStrokeBegin), 3);
}

TEST(PenMachine, ClearingTheStoreMidStrokeDropsThatStroke) {
  Harness h(WacomPen());
  h.Frame(0, {{kEvAbs, kAbsX, 10}, {kEvAbs, kAbsY, 10}, {kEvKey, kBtnToolPen, 1}});
  h.Frame(1, {{kEvKey, kBtnTouch, 1}});
  h.store().Clear();
  EXPECT_TRUE(h.Frame(2, {{kEvAbs, kAbsX, 20}}).empty());
  EXPECT_TRUE(h.Frame(3, {{kEvKey, kBtnTouch, 0}}).empty());
  EXPECT_EQ(h.store().size(), 0);
  const auto e = h.Frame(4, {{kEvKey, kBtnTouch, 1}});
  ASSERT_EQ(Kinds(e), (std::vector<K>{K::kStrokeBegin}));
  EXPECT_EQ(e[0].stroke, 0);
}

TEST(PenMachine, TouchScreenSingleTouchAxesDrawWithOneFinger) {
  Harness h(TouchScreen(true));
  auto e = h.Frame(0, {{kEvAbs, kAbsMtSlot, 0},
                       {kEvAbs, kAbsMtTrackingId, 7},
                       {kEvAbs, kAbsMtPositionX, 100},
                       {kEvAbs, kAbsMtPositionY, 200},
                       {kEvKey, kBtnTouch, 1},
                       {kEvAbs, kAbsX, 100},
                       {kEvAbs, kAbsY, 200}});
  ASSERT_EQ(Kinds(e), (std::vector<K>{K::kProximityIn, K::kStrokeBegin}));
  EXPECT_EQ(e[0].tool, PenTool::kFinger);
  EXPECT_FLOAT_EQ(e[1].point.pressure, 1.0f);
  h.Frame(10, {{kEvAbs, kAbsMtPositionX, 110}, {kEvAbs, kAbsX, 110}});
  e = h.Frame(20, {{kEvAbs, kAbsMtTrackingId, -1}, {kEvKey, kBtnTouch, 0}});
  ASSERT_EQ(Kinds(e), (std::vector<K>{K::kStrokeEnd, K::kProximityOut}));
  ASSERT_EQ(h.store().size(), 1);
  EXPECT_EQ(h.store().points(0).size(), 2u);
  EXPECT_EQ(h.Count(K::kHover), 0);
}

TEST(PenMachine, TouchScreenWithSlotsOnlyFollowsTheFirstFinger) {
  Harness h(TouchScreen(false));
  h.Frame(0, {{kEvAbs, kAbsMtSlot, 0},
              {kEvAbs, kAbsMtTrackingId, 1},
              {kEvAbs, kAbsMtPositionX, 100},
              {kEvAbs, kAbsMtPositionY, 100}});
  // A second finger lands and moves: ignored.
  h.Frame(10, {{kEvAbs, kAbsMtSlot, 1},
               {kEvAbs, kAbsMtTrackingId, 2},
               {kEvAbs, kAbsMtPositionX, 3000},
               {kEvAbs, kAbsMtPositionY, 3000}});
  h.Frame(20, {{kEvAbs, kAbsMtPositionX, 3100}});
  h.Frame(30, {{kEvAbs, kAbsMtSlot, 0}, {kEvAbs, kAbsMtPositionX, 150}});
  // The first finger lifts: the stroke ends, even though the second is still down...
  auto e = h.Frame(40, {{kEvAbs, kAbsMtTrackingId, -1}});
  ASSERT_EQ(Kinds(e), (std::vector<K>{K::kStrokeEnd, K::kProximityOut}));
  // ... and the remaining finger starts the next stroke from where it is, with no line between.
  e = h.Frame(50, {{kEvAbs, kAbsMtSlot, 1}, {kEvAbs, kAbsMtPositionX, 3200}});
  ASSERT_EQ(Kinds(e), (std::vector<K>{K::kProximityIn, K::kStrokeBegin}));
  EXPECT_EQ(e[1].point.x, 3200);
  ASSERT_EQ(h.store().size(), 2);
  const auto first = h.store().points(0);
  ASSERT_EQ(first.size(), 2u);
  EXPECT_EQ(first[1].x, 150);
}

TEST(PenMachine, FeedingAFrameAllocatesNothing) {
  Harness h(WacomPen(), 4, 16);
  testing::AllocationScope scope;
  for (int round = 0; round < 50; ++round) {
    const std::int64_t t = round * 100;
    for (const InputEvent& e :
         {InputEvent{t, kEvAbs, kAbsX, 100 + round}, InputEvent{t, kEvAbs, kAbsY, 100},
          InputEvent{t, kEvKey, kBtnToolPen, 1}, InputEvent{t, kEvSyn, kSynReport, 0},
          InputEvent{t + 1, kEvKey, kBtnTouch, 1}, InputEvent{t + 1, kEvSyn, kSynReport, 0},
          InputEvent{t + 2, kEvAbs, kAbsX, 200}, InputEvent{t + 2, kEvSyn, kSynReport, 0},
          InputEvent{t + 3, kEvKey, kBtnTouch, 0}, InputEvent{t + 3, kEvKey, kBtnToolPen, 0},
          InputEvent{t + 3, kEvSyn, kSynReport, 0}}) {
      h.machine().Feed(e);
    }
    h.machine().Resync(DeviceSnapshot{}, t + 4);
  }
  EXPECT_EQ(scope.Count(), 0u);
  EXPECT_EQ(h.store().size(), 4);
}

TEST(PenStore, StrokeStorageHasItsOwnMemory) {
  auto storage = std::make_unique<StrokeStorage<32, 2048>>();
  StrokeStore& s = storage->store();
  EXPECT_EQ(s.max_strokes(), 32);
  EXPECT_EQ(s.points_per_stroke(), 2048);
  EXPECT_EQ(s.Begin(5, PenTool::kPen), 0);
  EXPECT_EQ(s.Begin(6, PenTool::kPen), -1);  // one open stroke at a time
  s.Append({1, 2, 0.5f, 5});
  s.End(9);
  EXPECT_EQ(s.info(0).end_us, 9);
  EXPECT_EQ(s.points(0).size(), 1u);
  EXPECT_TRUE(s.PopLast());
  EXPECT_FALSE(s.PopLast());
}

}  // namespace
}  // namespace sketchmo
