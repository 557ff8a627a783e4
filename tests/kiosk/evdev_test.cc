// SPDX-License-Identifier: MIT
// Device discovery by capability, and the evdev description read from libevdev, on devices
// built in memory (libevdev_new + enabled codes): no /dev/input, no root.
#include <gtest/gtest.h>
#include <libevdev/libevdev.h>

#include <string>

#include "firmware_app/evdev/evdev_source.h"
#include "formats/pen_session/evemu.h"

namespace sketchmo::kiosk {
namespace {

const std::string kPen = std::string(SKETCHMO_SOURCE_DIR) + "/tests/data/pen/";

pen_session::EvdevDevice Read(const std::string& file) {
  auto r = pen_session::ReadEvemuFile(kPen + file);
  EXPECT_TRUE(r.ok()) << r.error;
  return r.ok() ? r.value->device : pen_session::EvdevDevice{};
}

TEST(KioskEvdev, PenTabletsComeBeforeTouchScreens) {
  const pen_session::EvdevDevice pen = Read("descriptions/Wacom_Intuos5_M_Pen.desc");
  EXPECT_EQ(PenSuitability(pen.Description(), pen.HasProperty(INPUT_PROP_DIRECT)), 2);
  const pen_session::EvdevDevice touch =
      Read("touch-fallback/atmel-maxtouch_1_finger_drag-evemu_devices.evemu");
  EXPECT_EQ(PenSuitability(touch.Description(), touch.HasProperty(INPUT_PROP_DIRECT)), 1);
  // A touch pad (not direct, BTN_TOOL_FINGER) is not a drawing surface.
  DeviceDescription pad = touch.Description();
  pad.keys.set(evcode::kBtnToolFinger);
  EXPECT_EQ(PenSuitability(pad, false), 0);
  DeviceDescription keyboard;
  keyboard.keys.set(30);
  EXPECT_EQ(PenSuitability(keyboard, false), 0);
}

// Found by the VM tests (tests/vm, vm_recordings_*): the live kiosk never opened the UC-Logic
// WP5540U (BTN_STYLUS and BTN_TOUCH, no BTN_TOOL_PEN) nor the N-Trig touch screen (no
// INPUT_PROP_DIRECT), while their direct replays drew strokes. Every real tablet of
// tests/data/pen must be found as a pen tablet, every touch screen at least as a touch screen
// (the eGalax has BTN_TOOL_PEN: a pen tablet to the kiosk).
TEST(KioskEvdev, EveryRealTabletIsFoundAsAPenTablet) {
  for (const char* f : {"genius-easypen_i405x_hover-evemu_devices.evemu",
                        "uclogic-wp5540u_pen_stroke-evemu_devices.evemu",
                        "wacom-cintiq_12wx_pen_eraser-evemu_devices.evemu",
                        "wacom-cintiq_13hd_long_session-evemu_devices.evemu",
                        "wacom-cintiq_13hd_touch_pen_taps-evemu_devices.evemu",
                        "wacom-cintiq_22hdt_pen_long_session-evemu_devices.evemu",
                        "wacom-dth2242_pen_strokes-evemu_devices.evemu",
                        "wacom-intuos4_6x9_stylus_drag-evemu_devices.evemu",
                        "wacom-intuos5_touch_l_pen_lens_cursor_drag-evemu_devices.evemu",
                        "wacom-intuos5_touch_m_pen_hover_expresskeys-xorg_integration_tests.evemu",
                        "wacom-isdv4_4200_dell_canvas_pen-evemu_devices.evemu"}) {
    const pen_session::EvdevDevice d = Read(f);
    EXPECT_EQ(PenSuitability(d.Description(), d.HasProperty(INPUT_PROP_DIRECT)), 2) << f;
  }
  for (const char* f : {"touch-fallback/advanced_silicon-cooltouch_dell_canvas_touch-evemu_devices.evemu",
                        "touch-fallback/atmel-maxtouch_1_finger_drag-evemu_devices.evemu",
                        "touch-fallback/egalax-usb_touchcontroller_single_touch-evemu_devices.evemu",
                        "touch-fallback/elan-cando_windows7_1_finger_drag-evemu_devices.evemu",
                        "touch-fallback/n_trig-multitouch_1_finger_drag-evemu_devices.evemu",
                        "touch-fallback/wacom-dth2242_finger-evemu_devices.evemu"}) {
    const pen_session::EvdevDevice d = Read(f);
    EXPECT_GE(PenSuitability(d.Description(), d.HasProperty(INPUT_PROP_DIRECT)), 1) << f;
  }
}

TEST(KioskEvdev, DescribesALibevdevDevice) {
  libevdev* dev = libevdev_new();
  ASSERT_NE(dev, nullptr);
  libevdev_set_name(dev, "test pen");
  libevdev_set_id_vendor(dev, 0x56a);
  const input_absinfo x{0, 0, 44704, 4, 0, 200}, y{0, 0, 27940, 4, 0, 200}, p{0, 0, 2047, 0, 0, 0};
  libevdev_enable_event_code(dev, EV_ABS, ABS_X, &x);
  libevdev_enable_event_code(dev, EV_ABS, ABS_Y, &y);
  libevdev_enable_event_code(dev, EV_ABS, ABS_PRESSURE, &p);
  libevdev_enable_event_code(dev, EV_KEY, BTN_TOOL_PEN, nullptr);
  libevdev_enable_event_code(dev, EV_KEY, BTN_TOUCH, nullptr);
  libevdev_enable_property(dev, INPUT_PROP_DIRECT);
  const pen_session::EvdevDevice d = DescribeEvdev(dev);
  libevdev_free(dev);
  EXPECT_EQ(d.name, "test pen");
  EXPECT_EQ(d.vendor, 0x56a);
  EXPECT_TRUE(d.HasCode(EV_KEY, BTN_TOOL_PEN));
  EXPECT_TRUE(d.HasCode(EV_ABS, ABS_PRESSURE));
  EXPECT_FALSE(d.HasCode(EV_KEY, BTN_STYLUS));
  EXPECT_TRUE(d.HasProperty(INPUT_PROP_DIRECT));
  ASSERT_EQ(d.absinfo.count(ABS_X), 1u);
  EXPECT_EQ(d.absinfo.at(ABS_X).maximum, 44704);
  EXPECT_EQ(d.absinfo.at(ABS_X).resolution, 200);
  EXPECT_EQ(PenSuitability(d.Description(), true), 2);
  // What a recording of it would say (--record-dir): the evemu text round-trips.
  const std::string text = pen_session::FormatEvemu({d, {}});
  const auto back = pen_session::ParseEvemu(text, "mem");
  ASSERT_TRUE(back.ok()) << back.error;
  EXPECT_EQ(back.value->device.absinfo.at(ABS_Y).maximum, 27940);
}

// An explicit --device that does not exist: no crash, a status that says so, retried later.
TEST(KioskEvdev, MissingDeviceIsRetriedWithoutCrashing) {
  EvdevSource source;
  int opened = 0;
  EvdevSource::Callbacks cb;
  cb.opened = [&](const pen_session::EvdevDevice&, const std::string&) { ++opened; };
  source.Start("/nonexistent/event99", cb);
  for (std::int64_t t = 0; t < 10'000'000; t += 100'000) source.Poll(t);
  EXPECT_FALSE(source.connected());
  EXPECT_EQ(opened, 0);
  EXPECT_NE(source.status().find("/nonexistent/event99"), std::string::npos) << source.status();
}

}  // namespace
}  // namespace sketchmo::kiosk
