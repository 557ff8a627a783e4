// SPDX-License-Identifier: MIT
// Random and mutated input never crashes the state machine or the readers (run it under the
// sanitizers): the machine keeps its store consistent, the readers either succeed or give a
// "file:line: what" error.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "formats/file_io/file_io.h"
#include "formats/pen_session/evemu.h"
#include "formats/pen_session/libinput_record.h"

namespace sketchmo::pen_session {
namespace {

using namespace evcode;

const std::string kData = std::string(SKETCHMO_SOURCE_DIR) + "/tests/data/pen/";

TEST(PenRobustness, RandomEventStreamsKeepTheStoreConsistent) {
  const Result<Session> pen =
      ReadEvemuFile(kData + "wacom-cintiq_13hd_long_session-evemu_devices.evemu");
  const Result<Session> touch = ReadEvemuFile(
      kData + "touch-fallback/advanced_silicon-cooltouch_dell_canvas_touch-evemu_devices.evemu");
  ASSERT_TRUE(pen.ok() && touch.ok());
  std::mt19937 rng(42);
  const std::uint16_t codes_key[] = {kBtnToolPen, kBtnToolRubber, kBtnToolLens,  kBtnTouch,
                                     kBtnStylus,  kBtnStylus2,    kBtnToolFinger};
  const std::uint16_t codes_abs[] = {kAbsX,           kAbsY,           kAbsPressure,
                                     kAbsTiltX,       kAbsMtSlot,      kAbsMtTrackingId,
                                     kAbsMtPositionX, kAbsMtPositionY, 0x3f};
  for (const Session* s : {&*pen.value, &*touch.value}) {
    for (int points : {2, 3, 16}) {
      std::vector<StrokeInfo> infos(3);
      std::vector<StrokePoint> pts(3 * points);
      StrokeStore store(infos, pts);
      PenStateMachine m;
      ASSERT_EQ(m.Init(s->device.Description(), PenConfig{}, &store), PenStatus::kOk);
      std::int64_t t = 0;
      for (int i = 0; i < 200000; ++i) {
        InputEvent e{t, 0, 0, 0};
        const int pick = static_cast<int>(rng() % 10);
        if (pick < 3) {
          e.type = kEvKey;
          e.code = codes_key[rng() % std::size(codes_key)];
          e.value = static_cast<std::int32_t>(rng() % 3);
        } else if (pick < 7) {
          e.type = kEvAbs;
          e.code = codes_abs[rng() % std::size(codes_abs)];
          e.value = static_cast<std::int32_t>(rng() % 70000) - 5000;
        } else if (pick < 9) {
          e.type = kEvSyn;
          e.code = kSynReport;
          t += rng() % 10000;
        } else {
          e.type = static_cast<std::uint16_t>(rng() % 0x20);
          e.code = static_cast<std::uint16_t>(rng() % 0x300);
          e.value = static_cast<std::int32_t>(rng());
        }
        for (const PenEvent& p : m.Feed(e)) {
          ASSERT_GE(p.point.pressure, 0.0f);
          ASSERT_LE(p.point.pressure, 1.0f);
        }
        if (rng() % 5000 == 0) m.Resync(DeviceSnapshot{}, t);
        if (store.full() && !store.has_open_stroke()) store.Clear();
      }
      ASSERT_LE(store.size(), store.max_strokes());
      for (int k = 0; k < store.size(); ++k) {
        ASSERT_LE(static_cast<int>(store.points(k).size()), store.points_per_stroke());
        ASSERT_GE(store.info(k).end_us, store.info(k).start_us);
      }
      EXPECT_GT(m.counters().frames, 10000);
    }
  }
}

std::string ReadOrDie(const std::string& path) {
  Result<std::string> r = file_io::ReadRegularFile(path, ReadLimits{}.max_file_bytes);
  EXPECT_TRUE(r.ok()) << r.error;
  return r.ok() ? std::move(*r.value) : std::string();
}

bool LooksLikeAnError(const std::string& error, const std::string& file) {
  return error.rfind(file + ":", 0) == 0 && error.size() > file.size() + 3;
}

TEST(PenRobustness, MutatedFilesGiveAResultOrAnError) {
  const std::string evemu = ReadOrDie(kData + "wacom-intuos4_6x9_stylus_tap-evemu_devices.evemu");
  const std::string yaml =
      ReadOrDie(kData + "libinput-yaml/wacom-intuos4_6x9_stylus_tap-evemu_devices.yml");
  std::mt19937 rng(7);
  const char junk[] = " \t\n#:-[]{},'\"|0123456789abcdefxE";
  int errors = 0, oks = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const bool is_yaml = trial % 2;
    std::string text = is_yaml ? yaml : evemu;
    for (int m = 0; m < 1 + static_cast<int>(rng() % 4); ++m) {
      const std::size_t at = rng() % text.size();
      switch (rng() % 3) {
        case 0:
          text[at] = junk[rng() % (sizeof junk - 1)];
          break;
        case 1:
          text.erase(at, rng() % 40);
          break;
        default:
          text.insert(at, 1, junk[rng() % (sizeof junk - 1)]);
      }
    }
    if (is_yaml) {
      const auto r = ParseLibinputRecord(text, "m.yml");
      r.ok() ? ++oks : ++errors;
      if (!r.ok()) {
        ASSERT_TRUE(LooksLikeAnError(r.error, "m.yml")) << r.error;
      }
    } else {
      const auto r = ParseEvemu(text, "m.evemu");
      r.ok() ? ++oks : ++errors;
      if (!r.ok()) {
        ASSERT_TRUE(LooksLikeAnError(r.error, "m.evemu")) << r.error;
      }
    }
  }
  EXPECT_GT(errors, 100);  // the mutations do hit the checks
  EXPECT_GT(oks, 10);      // and harmless ones (inside comments) still parse
}

TEST(PenRobustness, TruncatedFilesAtEveryLineStillParseOrFail) {
  const std::string text =
      ReadOrDie(kData + "libinput-yaml/wacom-intuos4_6x9_stylus_tap-evemu_devices.yml");
  int oks = 0;
  for (std::size_t cut = 0; cut < text.size(); cut = text.find('\n', cut + 1)) {
    const auto r = ParseLibinputRecord(std::string_view(text).substr(0, cut), "t.yml");
    if (r.ok()) {
      ++oks;
    } else {
      ASSERT_TRUE(LooksLikeAnError(r.error, "t.yml")) << r.error;
    }
  }
  EXPECT_GT(oks, 50);  // every cut after the first event frame is a valid, shorter recording
}

}  // namespace
}  // namespace sketchmo::pen_session
