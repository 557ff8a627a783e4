// SPDX-License-Identifier: MIT
// Readers and writer of recorded pen sessions: real fixtures, a round trip, and malformed input
// with its exact "file:line: what" message.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include <unistd.h>

#include "formats/pen_session/evemu.h"
#include "formats/pen_session/libinput_record.h"
#include "formats/pen_session/yaml_subset.h"

namespace sketchmo::pen_session {
namespace {

using namespace evcode;
namespace fs = std::filesystem;

const std::string kData = std::string(SKETCHMO_SOURCE_DIR) + "/tests/data/pen/";

Session ReadEvemuOrDie(const std::string& path) {
  Result<Session> r = ReadEvemuFile(path);
  EXPECT_TRUE(r.ok()) << r.error;
  return r.ok() ? *r.value : Session{};
}

TEST(PenSessionEvemu, ReadsTheIntuos4TapRecording) {
  const Session s = ReadEvemuOrDie(kData + "wacom-intuos4_6x9_stylus_tap-evemu_devices.evemu");
  EXPECT_EQ(s.device.name, "Wacom Intuos4 6x9");
  EXPECT_EQ(s.device.bustype, 0x03);
  EXPECT_EQ(s.device.vendor, 0x056a);
  EXPECT_EQ(s.device.product, 0x00b9);
  EXPECT_EQ(s.device.version, 0x0104);
  ASSERT_EQ(s.events.size(), 396u);
  EXPECT_EQ(s.events[0], (InputEvent{1364787604345233, kEvAbs, kAbsX, 19558}));
  EXPECT_EQ(s.events[7], (InputEvent{1364787604345233, kEvMsc, 0, -1719661677}));
  EXPECT_EQ(s.events[8], (InputEvent{1364787604345233, kEvSyn, kSynReport, 0}));
  const DeviceDescription d = s.device.Description();
  EXPECT_TRUE(d.HasKey(kBtnToolPen));
  EXPECT_TRUE(d.HasKey(kBtnToolRubber));
  EXPECT_TRUE(d.HasKey(kBtnTouch));
  EXPECT_TRUE(d.HasKey(kBtnStylus2));
  EXPECT_FALSE(d.HasKey(kBtnToolFinger));
  EXPECT_TRUE(d.HasAbs(kAbsX));
  EXPECT_TRUE(d.HasAbs(kAbsTiltY));
  EXPECT_FALSE(d.HasAbs(kAbsMtSlot));
  EXPECT_EQ(d.absinfo[kAbsX], (AbsInfo{0, 0, 44704, 4, 0, 0}));
  EXPECT_EQ(d.absinfo[kAbsPressure].maximum, 2047);
  EXPECT_FALSE(d.direct);
  EXPECT_TRUE(s.device.HasCode(0, kEvAbs));
  EXPECT_FALSE(s.device.HasCode(0, kEvSw + 1));
}

TEST(PenSessionEvemu, ReadsOldLayoutsAndEvemu13Comments) {
  // No "# EVEMU" header and 4-number A: lines (xorg-integration-tests, evemu 1.0).
  Session s = ReadEvemuOrDie(
      kData + "wacom-intuos5_touch_m_pen_hover_expresskeys-xorg_integration_tests.evemu");
  EXPECT_EQ(s.device.name, "Wacom Intuos5 touch M Pen");
  EXPECT_EQ(s.device.absinfo.at(kAbsX), (AbsInfo{0, 0, 44704, 4, 0, 0}));
  EXPECT_EQ(s.events.size(), 4958u);
  // evemu 1.3: zero-padded values, "-001" negatives and "# EV_ABS / ..." comments after a tab.
  s = ReadEvemuOrDie(kData + "wacom-isdv4_4200_dell_canvas_pen-evemu_devices.evemu");
  EXPECT_EQ(s.events.size(), 2839u);
  EXPECT_EQ(s.events[0], (InputEvent{1, kEvAbs, kAbsX, 38433}));
  EXPECT_EQ(s.device.absinfo.at(kAbsTiltX), (AbsInfo{0, -9000, 9000, 0, 0, 5730}));
  EXPECT_EQ(s.device.absinfo.at(kAbsX).resolution, 100);
  EXPECT_TRUE(s.device.Description().direct);
  bool negative = false;
  for (const InputEvent& e : s.events) negative = negative || (e.type == kEvAbs && e.value < 0);
  EXPECT_TRUE(negative);
}

TEST(PenSessionEvemu, DescriptionOnlyFilesHaveNoEvents) {
  int files = 0;
  for (const auto& entry : fs::directory_iterator(kData + "descriptions")) {
    const Session s = ReadEvemuOrDie(entry.path().string());
    EXPECT_TRUE(s.events.empty()) << entry.path();
    EXPECT_FALSE(s.device.name.empty()) << entry.path();
    const DeviceDescription d = s.device.Description();
    EXPECT_TRUE(d.HasAbs(kAbsX) && d.HasAbs(kAbsY) && d.HasAbs(kAbsPressure)) << entry.path();
    // Every description is a pen the state machine accepts.
    std::vector<StrokeInfo> infos(2);
    std::vector<StrokePoint> points(8);
    StrokeStore store(infos, points);
    PenStateMachine m;
    EXPECT_EQ(m.Init(d, PenConfig{}, &store), PenStatus::kOk) << entry.path();
    EXPECT_EQ(m.mode(), InputMode::kPen) << entry.path();
    ++files;
  }
  EXPECT_EQ(files, 14);
}

std::string ParseError(std::string_view text) {
  const Result<Session> r = ParseEvemu(text, "bad.evemu");
  EXPECT_FALSE(r.ok());
  return r.error;
}

constexpr std::string_view kHeader =
    "# EVEMU 1.3\n"
    "N: Test Pen\n"
    "I: 0003 056a 00b9 0104\n"
    "P: 00 00 00 00 00 00 00 00\n"
    "B: 00 0b 00 00 00 00 00 00 00\n"
    "A: 00 0 1000 0 0 10\n";

TEST(PenSessionEvemu, MalformedFilesNameTheFileAndLine) {
  const std::string h(kHeader);
  EXPECT_EQ(ParseError("# EVEMU 2.0\nN: x\n"),
            "bad.evemu:1: unsupported evemu version 2.0 (this reader knows 1.0 to 1.3)");
  EXPECT_EQ(ParseError("# EVEMU 1.7\n"),
            "bad.evemu:1: unsupported evemu version 1.7 (this reader knows 1.0 to 1.3)");
  EXPECT_EQ(ParseError("# EVEMU one\n"), "bad.evemu:1: bad version header '# EVEMU one'");
  EXPECT_EQ(ParseError(h + "E: 0.000001 0003 0000 5\nE: 0.000001 zz 0000 1\n"),
            "bad.evemu:8: E: bad event type 'zz'");
  EXPECT_EQ(ParseError(h + "E: 0.1 0003 0000 5\n"),
            "bad.evemu:7: E: bad time '0.1' (want sec.usec, 6 digits of usec)");
  EXPECT_EQ(ParseError(h + "E: 0.000001 0003 0000\n"),
            "bad.evemu:7: E: needs 'sec.usec type code value'");
  EXPECT_EQ(ParseError(h + "E: 0.000001 0003 0000 5x\n"), "bad.evemu:7: E: bad value '5x'");
  EXPECT_EQ(ParseError(h + "E: 0.000009 0003 0000 5\nE: 0.000002 0000 0000 0\n"),
            "bad.evemu:8: E: time goes backwards");
  EXPECT_EQ(ParseError(h + "E: 0.000001 0003 0000 5\nA: 01 0 10 0 0 0\n"),
            "bad.evemu:8: description line after the events");
  EXPECT_EQ(ParseError(h + "Q: what\n"), "bad.evemu:7: unknown line 'Q: what'");
  EXPECT_EQ(ParseError(h + "A: 01 0 10\n"), "bad.evemu:7: A: needs a code and 4 or 5 numbers");
  EXPECT_EQ(ParseError(h + "A: 01 10 0 0 0 0\n"), "bad.evemu:7: A: axis max below min");
  EXPECT_EQ(ParseError(h + "B: 03 0g\n"), "bad.evemu:7: B: bad hex byte '0g'");
  EXPECT_EQ(ParseError("N: x\nI: 0003 056a\n"),
            "bad.evemu:2: I: needs 4 hex numbers (bus vendor product version)");
  EXPECT_EQ(ParseError("# EVEMU 1.3\nE: 0.000001 0003 0000 5\n"),
            "bad.evemu:2: event before the device description (N:, I:)");
  EXPECT_EQ(ParseError("# EVEMU 1.3\n# nothing else\n"),
            "bad.evemu:3: no device description (N: and I: lines)");
  EXPECT_EQ(ReadEvemuFile(kData + "no-such-file.evemu").error,
            kData + "no-such-file.evemu: cannot open: No such file or directory");
}

// Every fixture survives write -> read unchanged, and writing again gives the same text.
TEST(PenSessionEvemu, RoundTripKeepsEveryEventAndTheDescription) {
  // Per process: two trees (or two checkouts) may run this test at the same time.
  const fs::path out_dir =
      fs::temp_directory_path() / ("sketchmo_pen_roundtrip_" + std::to_string(::getpid()));
  fs::create_directories(out_dir);
  int files = 0;
  for (const char* sub : {"", "touch-fallback"}) {
    for (const auto& entry : fs::directory_iterator(kData + sub)) {
      if (entry.path().extension() != ".evemu") continue;
      const Session original = ReadEvemuOrDie(entry.path().string());
      const std::string text = FormatEvemu(original);
      const std::string path = (out_dir / entry.path().filename()).string();
      const Status written = WriteEvemuFile(original, path);
      ASSERT_TRUE(written.ok()) << written.error;
      const Session back = ReadEvemuOrDie(path);
      EXPECT_EQ(back.events, original.events) << entry.path();
      EXPECT_EQ(back.device, original.device) << entry.path();
      EXPECT_EQ(FormatEvemu(back), text) << entry.path();
      ++files;
    }
  }
  EXPECT_EQ(files, 19);
  fs::remove_all(out_dir);
}

TEST(PenSessionEvemu, WriterOutputLooksLikeEvemuRecord) {
  Session s;
  s.device.name = "Pen";
  s.device.bustype = 3;
  s.device.vendor = 0x56a;
  s.device.SetCode(kEvKey, kBtnToolPen);
  s.device.SetCode(kEvAbs, kAbsX);
  s.device.absinfo[kAbsX] = AbsInfo{0, 0, 100, 0, 0, 5};
  s.device.SetProperty(kInputPropDirect);
  s.events = {{1500000, kEvAbs, kAbsX, -1}, {1500000, kEvSyn, kSynReport, 0}};
  const std::string text = FormatEvemu(s);
  EXPECT_EQ(text.rfind("# EVEMU 1.3\n", 0), 0u);
  EXPECT_NE(text.find("\nN: Pen\nI: 0003 056a 0000 0000\nP: 02 00 00 00 00 00 00 00\n"),
            std::string::npos);
  EXPECT_NE(text.find("\nB: 00 0a 00 00 00 00 00 00 00\n"), std::string::npos);  // KEY, ABS
  EXPECT_NE(text.find("\nB: 03 01 00 00 00 00 00 00 00\n"), std::string::npos);
  EXPECT_NE(text.find("\nA: 00 0 100 0 0 5\n"), std::string::npos);
  EXPECT_NE(text.find("\nE: 1.500000 0003 0000 -001\nE: 1.500000 0000 0000 0000\n"),
            std::string::npos);
  const Result<Session> back = ParseEvemu(text, "written");
  ASSERT_TRUE(back.ok()) << back.error;
  EXPECT_EQ(back.value->events, s.events);
  EXPECT_TRUE(back.value->device.Description().HasKey(kBtnToolPen));
  // 12 B: 01 lines: the whole EV_KEY mask, as evemu writes it.
  std::size_t lines = 0;
  for (std::size_t p = text.find("\nB: 01 "); p != std::string::npos;
       p = text.find("\nB: 01 ", p + 1)) {
    ++lines;
  }
  EXPECT_EQ(lines, 12u);
}

TEST(PenSessionEvemu, StreamedPiecesMakeTheSameFileAndADescriptionConverts) {
  const Session s = ReadEvemuOrDie(kData + "wacom-dth2242_pen_strokes-evemu_devices.evemu");
  std::string streamed = FormatEvemuHeader(s.device);
  for (const InputEvent& e : s.events) streamed += FormatEvemuEvent(e);
  EXPECT_EQ(streamed, FormatEvemu(s));
  // A session cut short after the header and a few events is still a valid file.
  const std::string cut = FormatEvemuHeader(s.device) + FormatEvemuEvent(s.events[0]);
  const Result<Session> back = ParseEvemu(cut, "cut.evemu");
  ASSERT_TRUE(back.ok()) << back.error;
  EXPECT_EQ(back.value->events.size(), 1u);
  // The kiosk's path: a DeviceDescription from libevdev back to an evemu device.
  const DeviceDescription d = s.device.Description();
  EvdevDevice dev = EvdevDevice::FromDescription(d);
  dev.name = "Recorded";
  const DeviceDescription again = dev.Description();
  EXPECT_EQ(again.keys, d.keys);
  EXPECT_EQ(again.abs, d.abs);
  EXPECT_EQ(again.direct, d.direct);
  EXPECT_EQ(again.absinfo[kAbsPressure], d.absinfo[kAbsPressure]);
  EXPECT_TRUE(dev.HasCode(0, kEvKey) && dev.HasCode(0, kEvAbs) && !dev.HasCode(0, kEvRel));
  // A name with a newline cannot break the line structure.
  dev.name = "two\nlines";
  const Result<Session> named = ParseEvemu(FormatEvemuHeader(dev), "n.evemu");
  ASSERT_TRUE(named.ok()) << named.error;
  EXPECT_EQ(named.value->device.name, "two lines");
}

TEST(PenSessionYaml, ParsesTheSubsetLibinputRecordWrites) {
  const std::string text =
      "# comment\n"
      "version: 1\n"
      "name: \"Pen # not a comment\"  # a comment\n"
      "quote: 'it''s'\n"
      "list:\n"
      "- a\n"
      "- key: 1\n"
      "  other: [1, -2, [3, 4], {x: 5}]\n"
      "-\n"
      "  - nested\n"
      "map:\n"
      "  0: [0, 1]   # EV_SYN\n"
      "  empty:\n"
      "dmi: dmi:bvnLENOVO:bvr\n";
  const Result<YamlNode> r = ParseYamlSubset(text, "t.yml");
  ASSERT_TRUE(r.ok()) << r.error;
  const YamlNode& root = *r.value;
  EXPECT_EQ(root.Find("version")->scalar, "1");
  EXPECT_EQ(root.Find("name")->scalar, "Pen # not a comment");
  EXPECT_EQ(root.Find("quote")->scalar, "it's");
  EXPECT_EQ(root.Find("dmi")->scalar, "dmi:bvnLENOVO:bvr");
  const YamlNode* list = root.Find("list");
  ASSERT_TRUE(list && list->is_seq());
  ASSERT_EQ(list->seq.size(), 3u);
  EXPECT_EQ(list->seq[0].scalar, "a");
  EXPECT_EQ(list->seq[1].Find("key")->scalar, "1");
  const YamlNode* other = list->seq[1].Find("other");
  ASSERT_TRUE(other && other->is_seq());
  ASSERT_EQ(other->seq.size(), 4u);
  EXPECT_EQ(other->seq[1].scalar, "-2");
  EXPECT_EQ(other->seq[2].seq[1].scalar, "4");
  EXPECT_EQ(other->seq[3].Find("x")->scalar, "5");
  EXPECT_EQ(other->line, 8);
  EXPECT_EQ(list->seq[2].seq[0].scalar, "nested");
  EXPECT_EQ(root.Find("map")->Find("0")->seq.size(), 2u);
  EXPECT_TRUE(root.Find("map")->Find("empty")->scalar.empty());
}

std::string YamlError(std::string_view text) {
  const Result<std::vector<Session>> r = ParseLibinputRecord(text, "bad.yml");
  EXPECT_FALSE(r.ok());
  return r.error;
}

constexpr std::string_view kYamlDevice =
    "version: 1\n"
    "ndevices: 1\n"
    "devices:\n"
    "- node: /dev/input/event0\n"
    "  evdev:\n"
    "    name: \"Pen\"\n"
    "    id: [3, 1386, 185, 260]\n"
    "    codes:\n"
    "      0: [0, 1, 2]\n"
    "      1: [320, 330]\n"
    "      3: [0, 1]\n"
    "    absinfo:\n"
    "      0: [0, 1000, 4, 0, 10]\n"
    "      1: [0, 800, 4, 0, 10]\n"
    "    properties: [1]\n"
    "  events:\n";

TEST(PenSessionLibinput, ReadsAMinimalRecording) {
  const std::string text = std::string(kYamlDevice) +
                           "  - evdev:\n"
                           "    - [  0,      0,   3,   0,     500] # EV_ABS / ABS_X\n"
                           "    - [  0,      0,   1, 320,       1]\n"
                           "    - [  0,      0,   0,   0,       0]\n"
                           "  - libinput:\n"
                           "    - {time: 0.000000, type: TABLET_TOOL_PROXIMITY}\n"
                           "  - evdev:\n"
                           "    - [  1,      5,   0,   0,       0]\n";
  const Result<std::vector<Session>> r = ParseLibinputRecord(text, "ok.yml");
  ASSERT_TRUE(r.ok()) << r.error;
  ASSERT_EQ(r.value->size(), 1u);
  const Session& s = (*r.value)[0];
  EXPECT_EQ(s.device.name, "Pen");
  EXPECT_EQ(s.device.vendor, 1386);
  ASSERT_EQ(s.events.size(), 4u);
  EXPECT_EQ(s.events[0], (InputEvent{0, kEvAbs, kAbsX, 500}));
  EXPECT_EQ(s.events[3], (InputEvent{1000005, kEvSyn, kSynReport, 0}));
  const DeviceDescription d = s.device.Description();
  EXPECT_TRUE(d.HasKey(kBtnToolPen) && d.HasKey(kBtnTouch) && !d.HasKey(kBtnStylus));
  EXPECT_EQ(d.absinfo[kAbsY], (AbsInfo{0, 0, 800, 4, 0, 10}));
  EXPECT_TRUE(d.direct);
  EXPECT_TRUE(s.device.HasCode(0, kEvAbs));
  EXPECT_FALSE(s.device.HasCode(0, kEvMsc));
}

// The layout of a real recording: indented device list, comment blocks, keys we ignore (hid,
// udev, quirks, hid report events), several devices.
TEST(PenSessionLibinput, IgnoresKeysItDoesNotNeedAndReadsEveryDevice) {
  const std::string text =
      "version: 1\n"
      "ndevices: 2\n"
      "libinput:\n"
      "  version: 1.22.0\n"
      "system:\n"
      "  os: \"debian:12\"\n"
      "  dmi: \"dmi:bvnX:bvrY:\"\n"
      "devices:\n"
      "  - node: /dev/input/event4\n"
      "    evdev:\n"
      "      # Name: Some Tablet Pen\n"
      "      # Supported Events:\n"
      "      name: Some Tablet Pen\n"
      "      id: [3, 9580, 109, 256]\n"
      "      codes:\n"
      "        0: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15] # EV_SYN\n"
      "        1: [320, 330, 331] # EV_KEY\n"
      "        3: [0, 1, 24] # EV_ABS\n"
      "      absinfo:\n"
      "        0: [0, 50800, 0, 0, 200]\n"
      "        1: [0, 31750, 0, 0, 200]\n"
      "        24: [0, 8191, 0, 0, 0]\n"
      "      properties: []\n"
      "    hid: [5, 13, 9, 2, 161, 1]\n"
      "    udev:\n"
      "      properties:\n"
      "      - ID_INPUT=1\n"
      "      - ID_INPUT_TABLET=1\n"
      "    quirks:\n"
      "      - AttrPressureRange=10:8\n"
      "    events:\n"
      "      # Current time is 10:00:00\n"
      "      - hid:\n"
      "          time: [ 0, 0]\n"
      "          hidraw3: [2, 161, 0]\n"
      "      - evdev:\n"
      "        - [  0,      0,   3,   0,   25400] # EV_ABS / ABS_X  25400\n"
      "        - [  0,      0,   1, 320,       1] # EV_KEY / BTN_TOOL_PEN  1\n"
      "        - [  0,      0,   0,   0,       0] # ------------ SYN_REPORT (0) ------- +0ms\n"
      "  # second device\n"
      "  - node: /dev/input/event5\n"
      "    evdev:\n"
      "      name: \"Some Tablet Pad\"\n"
      "      id: [3, 9580, 109, 256]\n"
      "      codes:\n"
      "        1: [256, 257]\n"
      "    events: []\n";
  const Result<std::vector<Session>> r = ParseLibinputRecord(text, "full.yml");
  ASSERT_TRUE(r.ok()) << r.error;
  ASSERT_EQ(r.value->size(), 2u);
  const Session& pen = (*r.value)[0];
  EXPECT_EQ(pen.device.name, "Some Tablet Pen");
  ASSERT_EQ(pen.events.size(), 3u);
  EXPECT_EQ(pen.events[1], (InputEvent{0, kEvKey, kBtnToolPen, 1}));
  EXPECT_EQ(pen.device.absinfo.at(kAbsPressure).maximum, 8191);
  EXPECT_FALSE(pen.device.Description().direct);
  EXPECT_EQ((*r.value)[1].device.name, "Some Tablet Pad");
  EXPECT_TRUE((*r.value)[1].events.empty());
  EXPECT_TRUE((*r.value)[1].device.Description().HasKey(257));
}

TEST(PenSessionLibinput, MalformedFilesNameTheFileAndLine) {
  const std::string dev(kYamlDevice);
  EXPECT_EQ(YamlError("version: 2\ndevices:\n- evdev: {}\n"),
            "bad.yml:1: unsupported libinput record version 2 (this reader knows 1)");
  EXPECT_EQ(YamlError("ndevices: 1\n"), "bad.yml:1: missing 'version' (a libinput record file?)");
  EXPECT_EQ(YamlError("version: 1\nndevices: 1\n"), "bad.yml:1: missing or empty 'devices' list");
  EXPECT_EQ(YamlError(dev + "  - evdev:\n    - [0, 0, 3, 0]\n"),
            "bad.yml:18: event [sec, usec, type, code, value]: expected a list of 5 integers");
  EXPECT_EQ(YamlError(dev + "  - evdev:\n    - [0, 0, 3, 0, x1]\n"),
            "bad.yml:18: event [sec, usec, type, code, value]: bad integer 'x1'");
  EXPECT_EQ(YamlError(dev + "  - evdev:\n    - [0, 0, 3, 0, 1\n"),
            "bad.yml:18: unterminated flow collection (missing ']')");
  EXPECT_EQ(YamlError(dev + "  - evdev:\n    - [0, 9, 3, 0, 1]\n    - [0, 2, 0, 0, 0]\n"),
            "bad.yml:19: event: time goes backwards");
  EXPECT_EQ(YamlError(dev + "  - evdev:\n    - [0, 0, 99, 0, 0]\n"), "bad.yml:18: event: bad type");
  EXPECT_EQ(YamlError(dev + "  - evdev:\n\t- [0, 0, 0, 0, 0]\n"), "bad.yml:18: tab in indentation");
  EXPECT_EQ(YamlError(dev + "  - evdev: |\n    text\n"),
            "bad.yml:17: block scalars (| or >) are not supported");
  EXPECT_EQ(YamlError(dev + "  - evdev:\n    - [0, 0, 0, 0, 0]\n      - [1]\n"),
            "bad.yml:19: unexpected indentation");
  EXPECT_EQ(YamlError(dev + "      extra: 1\n"), "bad.yml:17: events: expected a list");
  EXPECT_EQ(YamlError("version: 1\nndevices: 2\ndevices:\n- evdev:\n    name: x\n"),
            "bad.yml:2: 'ndevices' does not match the devices listed");
  std::string no_id(kYamlDevice);
  no_id.erase(no_id.find("    id:"), std::string("    id: [3, 1386, 185, 260]\n").size());
  EXPECT_EQ(YamlError(no_id), "bad.yml:6: evdev: missing 'id'");
  std::string bad_abs(kYamlDevice);
  bad_abs.replace(bad_abs.find("[0, 800, 4, 0, 10]"), 18, "[0, 800, 4]");
  EXPECT_EQ(YamlError(bad_abs),
            "bad.yml:14: absinfo [min, max, fuzz, flat, resolution]: expected a list of 5 "
            "integers");
  EXPECT_EQ(ReadLibinputRecordFile(kData + "missing.yml").error,
            kData + "missing.yml: cannot open: No such file or directory");
}

// The derived YAML files carry exactly the events and the device of their evemu originals.
TEST(PenSessionLibinput, BothReadersSeeTheSameSessions) {
  int files = 0;
  for (const auto& entry : fs::directory_iterator(kData + "libinput-yaml")) {
    const Result<std::vector<Session>> y = ReadLibinputRecordFile(entry.path().string());
    ASSERT_TRUE(y.ok()) << y.error;
    ASSERT_EQ(y.value->size(), 1u);
    const Session& ys = y.value->front();
    const std::string evemu = kData + entry.path().stem().string() + ".evemu";
    const Session es = ReadEvemuOrDie(evemu);
    ASSERT_EQ(ys.events.size(), es.events.size()) << evemu;
    ASSERT_FALSE(es.events.empty());
    const std::int64_t t0 = es.events.front().time_us;
    for (std::size_t i = 0; i < es.events.size(); ++i) {
      InputEvent e = es.events[i];
      e.time_us -= t0;
      ASSERT_EQ(ys.events[i], e) << evemu << " event " << i;
    }
    EXPECT_EQ(ys.device.name, es.device.name);
    EXPECT_EQ(ys.device.vendor, es.device.vendor);
    EXPECT_EQ(ys.device.product, es.device.product);
    const DeviceDescription a = ys.device.Description(), b = es.device.Description();
    EXPECT_EQ(a.keys, b.keys) << evemu;
    EXPECT_EQ(a.abs, b.abs) << evemu;
    EXPECT_EQ(a.direct, b.direct) << evemu;
    for (int c = 0; c < kAbsCount; ++c) {
      EXPECT_EQ(a.absinfo[c].minimum, b.absinfo[c].minimum) << evemu << " axis " << c;
      EXPECT_EQ(a.absinfo[c].maximum, b.absinfo[c].maximum) << evemu << " axis " << c;
      EXPECT_EQ(a.absinfo[c].resolution, b.absinfo[c].resolution) << evemu << " axis " << c;
    }
    ++files;
  }
  EXPECT_EQ(files, 13);
}

}  // namespace
}  // namespace sketchmo::pen_session
