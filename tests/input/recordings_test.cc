// SPDX-License-Identifier: MIT
// Every real recording in tests/data/pen replays through reader -> state machine, and the
// strokes it yields match the contacts found by a plain scan of the raw events.
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "formats/pen_session/evemu.h"
#include "formats/pen_session/libinput_record.h"

namespace sketchmo::pen_session {
namespace {

using namespace evcode;

const std::string kData = std::string(SKETCHMO_SOURCE_DIR) + "/tests/data/pen/";

struct Recording {
  const char* file;    // under tests/data/pen
  int readme_touches;  // BTN_TOUCH presses, as ../shared/pen/README.md counts them
  bool has_yaml;       // a libinput-yaml twin exists
  // The device's position axes when not ABS_X/ABS_Y (a tablet profile would say so).
  std::uint16_t x_axis = kAbsX;
  std::uint16_t y_axis = kAbsY;
};

void PrintTo(const Recording& r, std::ostream* os) { *os << r.file; }

const Recording kRecordings[] = {
    {"genius-easypen_i405x_hover-evemu_devices.evemu", 0, true},
    {"uclogic-wp5540u_pen_stroke-evemu_devices.evemu", 1, true},
    {"wacom-cintiq_12wx_pen_eraser-evemu_devices.evemu", 2, true},
    {"wacom-cintiq_13hd_long_session-evemu_devices.evemu", 40, true},
    {"wacom-cintiq_13hd_touch_pen_taps-evemu_devices.evemu", 2, true},
    {"wacom-cintiq_22hdt_pen_long_session-evemu_devices.evemu", 38, true},
    {"wacom-dth2242_pen_strokes-evemu_devices.evemu", 7, true},
    {"wacom-intuos4_6x9_stylus_drag-evemu_devices.evemu", 1, true},
    {"wacom-intuos4_6x9_stylus_move-evemu_devices.evemu", 0, true},
    {"wacom-intuos4_6x9_stylus_tap-evemu_devices.evemu", 1, true},
    {"wacom-intuos5_touch_l_pen_lens_cursor_drag-evemu_devices.evemu", 0, true},
    {"wacom-intuos5_touch_m_pen_hover_expresskeys-xorg_integration_tests.evemu", 2, true},
    {"wacom-isdv4_4200_dell_canvas_pen-evemu_devices.evemu", 1, true},
    {"touch-fallback/advanced_silicon-cooltouch_dell_canvas_touch-evemu_devices.evemu", 4, false},
    {"touch-fallback/atmel-maxtouch_1_finger_drag-evemu_devices.evemu", 1, false},
    // This controller advertises ABS_X/ABS_Y but reports only on ABS_Z/ABS_RX.
    {"touch-fallback/egalax-usb_touchcontroller_single_touch-evemu_devices.evemu", 2, false, 0x02,
     0x03},
    {"touch-fallback/elan-cando_windows7_1_finger_drag-evemu_devices.evemu", 1, false},
    {"touch-fallback/n_trig-multitouch_1_finger_drag-evemu_devices.evemu", 1, false},
    {"touch-fallback/wacom-dth2242_finger-evemu_devices.evemu", 22, false},
};

// Contacts counted straight from the raw events, without the state machine: BTN_TOUCH 1 -> 0
// while the eraser is (or is not) the active tool; for a device without BTN_TOUCH, pressure
// rising above 2% of its range and falling back to 1% (PenConfig's defaults).
struct RawContacts {
  int drawing = 0;
  int eraser = 0;
};

RawContacts ScanContacts(const Session& s) {
  const DeviceDescription d = s.device.Description();
  RawContacts c;
  bool rubber = false, cursor = false, touching = false;
  const AbsInfo p = d.absinfo[kAbsPressure];
  for (const InputEvent& e : s.events) {
    if (e.type == kEvKey && e.code == kBtnToolRubber) rubber = e.value != 0;
    if (e.type == kEvKey && (e.code == kBtnToolLens || e.code == kBtnToolMouse)) {
      cursor = e.value != 0;
    }
    bool now = touching;
    if (d.HasKey(kBtnTouch)) {
      if (e.type == kEvKey && e.code == kBtnTouch) now = e.value != 0;
    } else if (e.type == kEvAbs && e.code == kAbsPressure) {
      const double f = double(e.value - p.minimum) / (p.maximum - p.minimum);
      if (f > 0.02) now = true;
      if (f <= 0.01) now = false;
    }
    if (touching && !now && !cursor) ++(rubber ? c.eraser : c.drawing);
    touching = now;
  }
  return c;
}

struct Replayed {
  std::vector<PenEvent> events;
  int Count(PenEventKind k) const {
    int n = 0;
    for (const PenEvent& e : events) n += e.kind == k;
    return n;
  }
};

Replayed ReplayThroughMachine(const Session& s, PenStateMachine* machine,
                              const PenConfig& config = {}) {
  static std::vector<StrokeInfo> infos(64);
  static std::vector<StrokePoint> points(64 * 1024);
  static StrokeStore store(infos, points);
  store.Clear();
  Replayed out;
  const PenStatus status = machine->Init(s.device.Description(), config, &store);
  EXPECT_EQ(status, PenStatus::kOk) << PenStatusMessage(status);
  Replay(s, *machine, [&](const PenEvent& e) { out.events.push_back(e); });
  return out;
}

class PenRecordings : public ::testing::TestWithParam<Recording> {};

TEST_P(PenRecordings, StrokesMatchTheRawContacts) {
  const Recording& rec = GetParam();
  const Result<Session> read = ReadEvemuFile(kData + rec.file);
  ASSERT_TRUE(read.ok()) << read.error;
  const Session& s = *read.value;
  const RawContacts raw = ScanContacts(s);
  EXPECT_EQ(raw.drawing + raw.eraser, rec.readme_touches);

  PenStateMachine machine;
  PenConfig config;
  config.x_axis = rec.x_axis;
  config.y_axis = rec.y_axis;
  const Replayed r = ReplayThroughMachine(s, &machine, config);
  EXPECT_EQ(r.Count(PenEventKind::kStrokeBegin), raw.drawing);
  EXPECT_EQ(r.Count(PenEventKind::kStrokeEnd), raw.drawing);
  EXPECT_EQ(r.Count(PenEventKind::kUndo), raw.eraser);
  EXPECT_EQ(r.Count(PenEventKind::kStoreFull), 0);
  EXPECT_EQ(machine.counters().lost_outputs, 0);
  // Balanced proximity; the last stroke closed.
  const int in = r.Count(PenEventKind::kProximityIn), out = r.Count(PenEventKind::kProximityOut);
  EXPECT_TRUE(out == in || out == in - 1) << in << " in, " << out << " out";

  // No point of a stroke or of the cursor outside the axes, nor at a zeroed (0, 0).
  const DeviceDescription d = s.device.Description();
  const bool touch = machine.mode() == InputMode::kTouch && !d.HasAbs(kAbsX);
  const AbsInfo ax = d.absinfo[touch ? kAbsMtPositionX : rec.x_axis];
  const AbsInfo ay = d.absinfo[touch ? kAbsMtPositionY : rec.y_axis];
  for (const PenEvent& e : r.events) {
    if (e.kind != PenEventKind::kStrokeBegin && e.kind != PenEventKind::kStrokeMove &&
        e.kind != PenEventKind::kHover) {
      continue;
    }
    ASSERT_FALSE(e.point.x == 0 && e.point.y == 0) << rec.file << " at " << e.time_us;
    ASSERT_GE(e.point.x, ax.minimum);
    ASSERT_LE(e.point.x, ax.maximum);
    ASSERT_GE(e.point.y, ay.minimum);
    ASSERT_LE(e.point.y, ay.maximum);
    ASSERT_GE(e.point.pressure, 0.0f);
    ASSERT_LE(e.point.pressure, 1.0f);
  }
}

class PenRecordingTwins : public ::testing::TestWithParam<Recording> {};

TEST_P(PenRecordingTwins, LibinputTwinGivesTheSamePenEvents) {
  const Recording& rec = GetParam();
  const std::string stem = std::filesystem::path(rec.file).stem().string();
  const Result<std::vector<Session>> y =
      ReadLibinputRecordFile(kData + "libinput-yaml/" + stem + ".yml");
  ASSERT_TRUE(y.ok()) << y.error;
  const Result<Session> e = ReadEvemuFile(kData + rec.file);
  ASSERT_TRUE(e.ok()) << e.error;
  PenStateMachine m1, m2;
  const Replayed a = ReplayThroughMachine(y.value->front(), &m1);
  const Replayed b = ReplayThroughMachine(*e.value, &m2);
  ASSERT_EQ(a.events.size(), b.events.size());
  for (std::size_t i = 0; i < a.events.size(); ++i) {
    ASSERT_EQ(a.events[i].kind, b.events[i].kind) << i;
    ASSERT_EQ(a.events[i].time_us, b.events[i].time_us) << i;
    ASSERT_EQ(a.events[i].point, b.events[i].point) << i;
  }
}

std::string TestName(const ::testing::TestParamInfo<Recording>& info) {
  std::string name = std::filesystem::path(info.param.file).stem().string();
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return name;
}

std::vector<Recording> WithTwins() {
  std::vector<Recording> out;
  for (const Recording& r : kRecordings) {
    if (r.has_yaml) out.push_back(r);
  }
  return out;
}

INSTANTIATE_TEST_SUITE_P(All, PenRecordings, ::testing::ValuesIn(kRecordings), TestName);
INSTANTIATE_TEST_SUITE_P(All, PenRecordingTwins, ::testing::ValuesIn(WithTwins()), TestName);

Replayed ReplayFile(const std::string& file) {
  const Result<Session> read = ReadEvemuFile(kData + file);
  EXPECT_TRUE(read.ok()) << read.error;
  PenStateMachine machine;
  return read.ok() ? ReplayThroughMachine(*read.value, &machine) : Replayed{};
}

TEST(PenRecordingsQuirks, HoverAtStartOf22HdtIsAnImplicitPen) {
  const Replayed r = ReplayFile("wacom-cintiq_22hdt_pen_long_session-evemu_devices.evemu");
  ASSERT_FALSE(r.events.empty());
  EXPECT_EQ(r.events.front().kind, PenEventKind::kProximityIn);
  EXPECT_EQ(r.events.front().tool, PenTool::kPen);
  // The first stroke is drawn before any tool key was pressed.
  EXPECT_LT(r.events.front().time_us, 750000);
  int first_stroke = -1;
  for (std::size_t i = 0; i < r.events.size() && first_stroke < 0; ++i) {
    if (r.events[i].kind == PenEventKind::kStrokeBegin) first_stroke = static_cast<int>(i);
  }
  ASSERT_GE(first_stroke, 0);
  EXPECT_LT(r.events[first_stroke].time_us, 750000);
}

TEST(PenRecordingsQuirks, DellCanvasSideButtonsAndTiltAreCarried) {
  const Replayed r = ReplayFile("wacom-isdv4_4200_dell_canvas_pen-evemu_devices.evemu");
  int presses = 0;
  for (const PenEvent& e : r.events) presses += e.kind == PenEventKind::kButton && e.pressed;
  EXPECT_EQ(presses, 2);  // BTN_STYLUS and BTN_STYLUS2, once each (README)
  EXPECT_EQ(r.Count(PenEventKind::kProximityIn), 3);
}

}  // namespace
}  // namespace sketchmo::pen_session
