// SPDX-License-Identifier: MIT
// The kiosk's out-of-order state: the flow that ignores every input, the screen a visitor
// reads (with the error on a staff line), and headless replays on bundles that are missing,
// not regular files, fail validation or fail the content hash: each shows and reports the
// state instead of crashing or exiting before a frame.
#include <sqlite3.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "firmware_app/app/headless.h"
#include "firmware_app/app/image.h"
#include "firmware_app/flow/flow.h"
#include "firmware_app/render/screens.h"
#include "firmware_app/sdl/ttf_text.h"
#include "tests/support/result_assert.h"

namespace sketchmo::kiosk {
namespace {

namespace fs = std::filesystem;
const std::string kSession =
    std::string(SKETCHMO_SOURCE_DIR) + "/tests/data/sessions/clean_to_playback.evemu";

fs::path TempDir() {
  const fs::path dir = fs::temp_directory_path() /
                       ("sketchmo_out_of_order_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

TEST(OutOfOrderFlow, IgnoresEveryInputAndNeverTimesOut) {
  Flow flow;
  FlowConfig config;
  config.width = 640;
  config.height = 360;
  ASSERT_TRUE(IsOk(flow.InitOutOfOrder(config, "b.sketchmo: cannot open")));
  EXPECT_EQ(flow.screen(), Screen::kOutOfOrder);
  EXPECT_STREQ(ScreenName(flow.screen()), "out_of_order");
  EXPECT_TRUE(flow.out_of_order());
  EXPECT_EQ(flow.message(), "b.sketchmo: cannot open");
  flow.Tick(0);
  // A stroke across the drawing area, then a tap where Search is on the drawing screen.
  flow.PointerDown({100, 100, 1, 1000});
  flow.PointerMove({300, 200, 1, 2000});
  flow.PointerUp({300, 200, 1, 3000});
  flow.Press(Button::kSearch, 4000);
  flow.Undo(5000);
  flow.Tick(3'600'000'000);  // an hour: no idle timeout back to attract
  EXPECT_EQ(flow.screen(), Screen::kOutOfOrder);
  EXPECT_EQ(flow.stroke_count(), 0);
  EXPECT_TRUE(flow.outcomes().empty());
  EXPECT_EQ(flow.timeouts(), 0);
  EXPECT_EQ(flow.message(), "b.sketchmo: cannot open");

  FlowConfig bad = config;
  bad.width = 10;
  Flow other;
  EXPECT_EQ(other.InitOutOfOrder(bad, "x").error,
            "kiosk flow: bad configuration (canvas at least 64x64, timeout > 0)");
}

TEST(OutOfOrderScreen, SaysSoToVisitorsAndNamesTheErrorForStaff) {
  Flow flow;
  FlowConfig config;
  config.width = 640;
  config.height = 360;
  // Long enough to need two lines at 110 characters.
  const std::string note =
      "/opt/sketchmo/default.sketchmo: points id 3: features[0] (jj_dist(Pelvis,Head)#2) is "
      "nan, not a number in [0, 1]";
  ASSERT_TRUE(IsOk(flow.InitOutOfOrder(config, note)));
  std::vector<std::uint8_t> pixels(640 * 360 * 4);
  const raster::Canvas canvas{pixels.data(), 640, 360, 640 * 4};
  TextList text;
  ASSERT_TRUE(RenderScreen(flow, canvas, &text).ok());
  std::vector<std::string> lines;
  for (int i = 0; i < text.size(); ++i) lines.emplace_back(text[i].text.data());
  EXPECT_NE(std::find(lines.begin(), lines.end(), "This exhibit is resting"), lines.end());
  // The staff line: the note after "For staff: ", broken at a space, nothing lost.
  // They are the last lines of the screen.
  std::size_t first = 0;
  while (first < lines.size() && lines[first].rfind("For staff: ", 0) != 0) ++first;
  ASSERT_LT(first, lines.size());
  std::string staff = lines[first].substr(11);
  for (std::size_t i = first + 1; i < lines.size(); ++i) staff += " " + lines[i];
  EXPECT_EQ(staff, note);
  EXPECT_EQ(lines.size() - first, 2u);
  for (const std::string& l : lines) EXPECT_LE(l.size(), 110u) << l;
  // No button of any screen is drawn on it.
  for (const std::string& l : lines) EXPECT_NE(l, "Search");
}

class OutOfOrderHeadless : public ::testing::Test {
 protected:
  KioskOptions Options(const std::string& bundle) {
    KioskOptions o;
    o.bundle = bundle;
    o.headless = true;
    o.quiet = true;
    o.replay = kSession;
    o.width = 640;
    o.height = 360;
    o.screenshot = (dir_ / "shot.png").string();
    o.report = (dir_ / "report.json").string();
    return o;
  }
  // A copy of the kiosk test bundle with `sql` applied.
  std::string Edited(const std::string& sql) {
    const fs::path copy = dir_ / "edited.sketchmo";
    fs::copy_file(KIOSK_TEST_BUNDLE, copy, fs::copy_options::overwrite_existing);
    sqlite3* db = nullptr;
    EXPECT_EQ(sqlite3_open(copy.c_str(), &db), SQLITE_OK);
    EXPECT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK) << sql;
    sqlite3_close(db);
    return copy.string();
  }
  // Runs the replay and checks it ended on the out-of-order screen, reporting `why`.
  void ExpectOutOfOrder(const KioskOptions& o, const std::string& why) {
    const Result<HeadlessRun> r = RunHeadless(o, nullptr);
    ASSERT_TRUE(r.ok()) << r.error;
    EXPECT_EQ(r.value->out_of_order, why);
    EXPECT_EQ(r.value->report["final_screen"], "out_of_order");
    EXPECT_EQ(r.value->report["message"], why);
    EXPECT_TRUE(r.value->report["sketches"].empty());
    EXPECT_GT(r.value->report["events"].get<long long>(), 0);
    EXPECT_TRUE(fs::is_regular_file(o.screenshot));
    EXPECT_TRUE(fs::is_regular_file(o.report));
    EXPECT_NE(r.value->summary.find("final screen: out_of_order"), std::string::npos);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_ = TempDir();
};

TEST_F(OutOfOrderHeadless, AMissingBundle) {
  const std::string missing = (dir_ / "missing.sketchmo").string();
  ExpectOutOfOrder(Options(missing), missing + ": cannot open: No such file or directory");
}

// Issue 16: a FIFO as --bundle hung the kiosk before its first frame.
TEST_F(OutOfOrderHeadless, AFifoIsRefusedWithoutBlocking) {
  const std::string fifo = (dir_ / "bundle.fifo").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  ExpectOutOfOrder(Options(fifo), fifo + ": is a FIFO, not a regular file");
}

// Issue 16: this bundle passed the 32-bit blob-size check and the kiosk then crashed.
TEST_F(OutOfOrderHeadless, ABundleThatFailsValidation) {
  const std::string path =
      Edited("UPDATE motions SET playback_frames=29826162, joints=zeroblob(32)");
  const Result<HeadlessRun> r = RunHeadless(Options(path), nullptr);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.value->out_of_order.rfind(path + ": motions id 0 (", 0), 0u)
      << r.value->out_of_order;
  EXPECT_NE(r.value->out_of_order.find(
                "): joints blob has 32 bytes, playback_frames 29826162 needs 4294967328"),
            std::string::npos);
  EXPECT_EQ(r.value->report["final_screen"], "out_of_order");
}

// Issue 16: a changed bundle that passes every value check was loaded and changed answers.
TEST_F(OutOfOrderHeadless, AChangedBundleUnlessTheHashCheckIsOff) {
  const std::string path = Edited("UPDATE motions SET description='changed' WHERE id=0");
  const Result<HeadlessRun> r = RunHeadless(Options(path), nullptr);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.value->out_of_order.rfind(path + ": content hash ", 0), 0u)
      << r.value->out_of_order;
  EXPECT_EQ(r.value->report["final_screen"], "out_of_order");

  KioskOptions o = Options(path);
  o.no_hash_check = true;
  const Result<HeadlessRun> unchecked = RunHeadless(o, nullptr);
  ASSERT_TRUE(unchecked.ok()) << unchecked.error;
  EXPECT_EQ(unchecked.value->out_of_order, "");
  EXPECT_EQ(unchecked.value->report["final_screen"], "playback");
}

}  // namespace
}  // namespace sketchmo::kiosk
