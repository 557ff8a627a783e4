// SPDX-License-Identifier: MIT
// The kiosk against hostile sessions and a hostile output folder (issue 16): a bad session is
// refused with a message and never aborts the kiosk; the report, the screenshot and the
// recording are written whole, with exact modes, never through a planted symlink, and an
// existing output survives every failure.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "firmware_app/app/headless.h"
#include "firmware_app/app/report.h"

namespace sketchmo::kiosk {
namespace {

using json = nlohmann::ordered_json;
namespace fs = std::filesystem;

const std::string kRoot = SKETCHMO_SOURCE_DIR;
const std::string kSession = kRoot + "/tests/data/sessions/eraser_undo.evemu";
const std::string kYaml =
    kRoot + "/tests/data/pen/libinput-yaml/wacom-intuos4_6x9_stylus_tap-evemu_devices.yml";

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void Spit(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// A fresh folder per test.
fs::path Dir(const std::string& name) {
  const fs::path d = fs::path(testing::TempDir()) / ("kiosk_hostile_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

KioskOptions Options(const std::string& replay) {
  KioskOptions o;
  o.bundle = KIOSK_TEST_BUNDLE;
  o.headless = true;
  o.quiet = true;
  o.replay = replay;
  o.width = 320;  // small frames: these tests are about files, not pixels
  o.height = 180;
  return o;
}

// `text` with its first line starting with `prefix` replaced by `line`.
std::string ReplaceLine(std::string text, const std::string& prefix, const std::string& line) {
  const std::size_t at = text.find("\n" + prefix) + 1;
  const std::size_t end = text.find('\n', at);
  return text.replace(at, end - at, line);
}

unsigned Mode(const fs::path& p) {
  struct stat st {};
  EXPECT_EQ(::stat(p.c_str(), &st), 0) << p;
  return st.st_mode & 07777;
}

TEST(KioskUtf8, InvalidBytesBecomeReplacementCharacters) {
  EXPECT_EQ(ValidUtf8("plain"), "plain");
  EXPECT_EQ(ValidUtf8("caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x96\x8a"),
            "caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x96\x8a");
  EXPECT_EQ(ValidUtf8("caf\xe9"), "caf\xef\xbf\xbd");
  EXPECT_EQ(ValidUtf8("\x80\xbf"), "\xef\xbf\xbd\xef\xbf\xbd");  // stray continuations
  EXPECT_EQ(ValidUtf8("\xc0\xaf"), "\xef\xbf\xbd\xef\xbf\xbd");  // overlong '/'
  EXPECT_EQ(ValidUtf8("\xed\xa0\x80"), "\xef\xbf\xbd\xef\xbf\xbd\xef\xbf\xbd");  // surrogate
  EXPECT_EQ(ValidUtf8("\xf4\x90\x80\x80").size(), 12u);                          // over U+10FFFF
  EXPECT_EQ(ValidUtf8("\xe2\x82"), "\xef\xbf\xbd\xef\xbf\xbd");          // truncated at the end
  EXPECT_EQ(ValidUtf8(std::string("a\0b", 3)), std::string("a\0b", 3));  // NUL is valid UTF-8
}

// Was: nlohmann threw type_error 316 while dumping the report, and the kiosk aborted.
TEST(KioskHostile, NonUtf8DeviceNameGivesAValidReport) {
  const fs::path dir = Dir("utf8");
  const fs::path evemu = dir / "cafe.evemu";
  Spit(evemu, ReplaceLine(Slurp(kSession), "N: ", "N: Caf\xe9 Pen \xff"));
  KioskOptions o = Options(evemu.string());
  o.report = (dir / "report.json").string();
  Spit(o.report, "old report\n");
  const Result<HeadlessRun> r = RunHeadless(o, nullptr);
  ASSERT_TRUE(r.ok()) << r.error;
  const json rep = json::parse(Slurp(o.report));  // throws (fails the test) if not UTF-8
  EXPECT_EQ(rep["device"], "Caf\xef\xbf\xbd Pen \xef\xbf\xbd");
  EXPECT_EQ(r.value->report["device"], "Caf\xef\xbf\xbd Pen \xef\xbf\xbd");

  // The same through a libinput record file, whose name is a quoted YAML scalar.
  const fs::path yml = dir / "cafe.yml";
  Spit(yml, ReplaceLine(Slurp(kYaml), "    name: ", "    name: \"Caf\xe9\""));
  o = Options(yml.string());
  o.report = (dir / "report.json").string();
  const Result<HeadlessRun> y = RunHeadless(o, nullptr);
  ASSERT_TRUE(y.ok()) << y.error;
  EXPECT_EQ(json::parse(Slurp(o.report))["device"], "Caf\xef\xbf\xbd");
}

// Was: the report went to OUT.tmp through whatever was there. A symlink at report.json.tmp
// pointing at the report itself truncated it to 0 bytes before the dump threw.
TEST(KioskHostile, PlantedSymlinksAreNeverFollowed) {
  const fs::path dir = Dir("symlinks");
  const fs::path victim = dir / "victim.txt";
  Spit(victim, "precious\n");
  const std::string evemu = (dir / "cafe.evemu").string();
  Spit(evemu, ReplaceLine(Slurp(kSession), "N: ", "N: Caf\xe9"));

  // At the old fixed temporary names: ignored, the outputs are written, the links stay links.
  KioskOptions o = Options(evemu);
  o.report = (dir / "report.json").string();
  o.screenshot = (dir / "final.png").string();
  Spit(o.report, "old report\n");
  fs::create_symlink(o.report, o.report + ".tmp");
  fs::create_symlink(victim, o.screenshot + ".tmp");
  const Result<HeadlessRun> r = RunHeadless(o, nullptr);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(Slurp(victim.string()), "precious\n");
  EXPECT_TRUE(fs::is_symlink(o.report + ".tmp"));
  EXPECT_TRUE(fs::is_symlink(o.screenshot + ".tmp"));
  EXPECT_EQ(json::parse(Slurp(o.report))["format"], "sketchmo-kiosk-report");
  EXPECT_EQ(Slurp(o.screenshot).substr(1, 3), "PNG");

  // At the output paths themselves: refused with a message, nothing written through them.
  for (const char* output : {"report", "screenshot"}) {
    KioskOptions l = Options(kSession);
    const fs::path link = dir / (std::string(output) + "-link");
    fs::create_symlink(victim, link);
    (std::string(output) == "report" ? l.report : l.screenshot) = link.string();
    const Result<HeadlessRun> refused = RunHeadless(l, nullptr);
    ASSERT_FALSE(refused.ok()) << output;
    EXPECT_NE(refused.error.find(link.string() + ": is a symbolic link, not a regular file"),
              std::string::npos)
        << refused.error;
    EXPECT_TRUE(fs::is_symlink(link));
    EXPECT_EQ(Slurp(victim.string()), "precious\n");
  }

  // A recording lands at RECORD_DIR/STEM.evemu: a link there is not followed either.
  const fs::path rec = dir / "rec";
  fs::create_directories(rec);
  fs::create_symlink(victim, rec / "eraser_undo.evemu");
  KioskOptions k = Options(kSession);
  k.record_dir = rec.string();
  const Result<HeadlessRun> recorded = RunHeadless(k, nullptr);
  ASSERT_FALSE(recorded.ok());
  EXPECT_NE(recorded.error.find("is a symbolic link, not a regular file"), std::string::npos)
      << recorded.error;
  EXPECT_EQ(Slurp(victim.string()), "precious\n");
}

// Was: report 0666 & ~umask, recording likewise; now exact whatever the umask.
TEST(KioskHostile, OutputModesDoNotDependOnTheUmask) {
  const fs::path dir = Dir("modes");
  KioskOptions o = Options(kSession);
  o.report = (dir / "report.json").string();
  o.screenshot = (dir / "final.png").string();
  o.record_dir = (dir / "not" / "yet" / "made").string();  // created when missing
  const mode_t old_mask = ::umask(0);
  const Result<HeadlessRun> r = RunHeadless(o, nullptr);
  ::umask(old_mask);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(Mode(o.report), 0644u);
  EXPECT_EQ(Mode(o.screenshot), 0644u);
  EXPECT_EQ(r.value->recorded_path, (fs::path(o.record_dir) / "eraser_undo.evemu").string());
  EXPECT_EQ(Mode(r.value->recorded_path), 0600u);
  // No temporary file is left behind.
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 2);
}

TEST(KioskHostile, AFailingRunLeavesTheOldOutputs) {
  const fs::path dir = Dir("failing");
  KioskOptions o = Options(kSession);
  o.report = (dir / "report.json").string();
  o.screenshot = (dir / "final.png").string();
  Spit(o.report, "old report\n");
  Spit(o.screenshot, "old png\n");
  // The recording cannot be written (a file where the folder should be): found before any
  // output is written.
  Spit(dir / "file", "x");
  o.record_dir = (dir / "file").string();
  Result<HeadlessRun> r = RunHeadless(o, nullptr);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error, (dir / "file").string() + ": is a regular file, not a folder");
  EXPECT_EQ(Slurp(o.report), "old report\n");
  EXPECT_EQ(Slurp(o.screenshot), "old png\n");
  // A session that cannot be read: nothing is touched.
  o = Options((dir / "missing.evemu").string());
  o.report = (dir / "report.json").string();
  o.screenshot = (dir / "final.png").string();
  r = RunHeadless(o, nullptr);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(Slurp(o.report), "old report\n");
  EXPECT_EQ(Slurp(o.screenshot), "old png\n");
}

// Was: --report (or --screenshot) naming the session or the bundle replaced it.
TEST(KioskHostile, OutputsNeverReplaceTheInputs) {
  const fs::path dir = Dir("inputs");
  const fs::path session = dir / "session.evemu";
  fs::copy_file(kSession, session);
  fs::copy_file(KIOSK_TEST_BUNDLE, dir / "bundle.sketchmo");
  const std::string before = Slurp(session.string());
  KioskOptions o = Options(session.string());
  o.report = session.string();
  Result<HeadlessRun> r = RunHeadless(o, nullptr);
  EXPECT_EQ(r.error, session.string() + ": --report would overwrite the session being replayed");
  o = Options(session.string());
  o.bundle = (dir / "bundle.sketchmo").string();
  o.screenshot = (dir / "." / "bundle.sketchmo").string();
  r = RunHeadless(o, nullptr);
  EXPECT_EQ(r.error, o.screenshot + ": --screenshot would overwrite the bundle");
  EXPECT_EQ(Slurp(session.string()), before);
  EXPECT_EQ(Slurp((dir / "bundle.sketchmo").string()), Slurp(KIOSK_TEST_BUNDLE));
  // Recording a session into the folder it came from rewrites the same events: allowed.
  o = Options(session.string());
  o.record_dir = dir.string();
  r = RunHeadless(o, nullptr);
  ASSERT_TRUE(r.ok()) << r.error;
}

// Was: std::ifstream on a FIFO blocked forever; /dev/zero grew without bound.
TEST(KioskHostile, ReplayInputsMustBeRegularFiles) {
  const fs::path dir = Dir("fifo");
  const std::string fifo = (dir / "session.evemu").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::atomic<bool> done{false};
  std::string error;
  std::thread run([&] {
    error = RunHeadless(Options(fifo), nullptr).error;
    done = true;
  });
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!done && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const bool blocked = !done;
  if (blocked) {  // release the old reader so that the test fails instead of hanging
    const int w = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
    if (w >= 0) ::close(w);
  }
  run.join();
  EXPECT_FALSE(blocked) << "the replay blocked on a FIFO";
  EXPECT_EQ(error, fifo + ": is a FIFO, not a regular file");
  EXPECT_EQ(RunHeadless(Options("/dev/zero"), nullptr).error,
            "/dev/zero: is a character device, not a regular file");
  EXPECT_EQ(RunHeadless(Options(dir.string()), nullptr).error,
            dir.string() + ": is a directory, not a regular file");
}

TEST(KioskHostile, SessionLimitsRefuseTheSessionWithAMessage) {
  KioskOptions o = Options(kSession);
  o.session_limits.max_events = 100;
  EXPECT_NE(RunHeadless(o, nullptr).error.find(": more than 100 events, over the limit"),
            std::string::npos);
  o = Options(kSession);
  o.session_limits.max_file_bytes = 1000;
  EXPECT_EQ(
      RunHeadless(o, nullptr).error,
      kSession + ": " + std::to_string(fs::file_size(kSession)) + " bytes, over the limit of 1000");
  o = Options(kSession);
  o.session_limits.max_line_bytes = 10;
  EXPECT_EQ(RunHeadless(o, nullptr).error, kSession + ":1: line of 11 bytes, over the limit of 10");
}

// Was: signed overflow of max - min in AxisMap::Map (UBSan), positions mirrored to 0.
TEST(KioskHostile, ExtremeAxisRangesReplay) {
  const fs::path dir = Dir("axes");
  std::string text = Slurp(kSession);
  text = ReplaceLine(text, "A: 00 ", "A: 00 -2147483648 2147483647 0 0 0");
  text = ReplaceLine(text, "A: 01 ", "A: 01 -2147483648 2147483647 0 0 0");
  Spit(dir / "wide.evemu", text);
  const Result<HeadlessRun> r = RunHeadless(Options((dir / "wide.evemu").string()), nullptr);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.value->report["strokes"], 7);  // as many contacts as the original session
  // One axis 1 unit long at 2^31 units/mm, the other 2^32 units at 1 unit/mm: refused.
  text = ReplaceLine(text, "A: 00 ", "A: 00 0 1 0 0 2147483647");
  text = ReplaceLine(text, "A: 01 ", "A: 01 -2147483648 2147483647 0 0 1");
  Spit(dir / "thin.evemu", text);
  const Result<HeadlessRun> thin = RunHeadless(Options((dir / "thin.evemu").string()), nullptr);
  ASSERT_FALSE(thin.ok());
  EXPECT_EQ(thin.error, (dir / "thin.evemu").string() +
                            ": Wacom Intuos5 M Pen: the position axes are degenerate (one is "
                            "over 1000 times longer than the other)");
}

// Times near the top of what evemu allows, and a gap of 146,000 years between two events: the
// replay runs (the idle timeout fires) and reports a finite duration.
TEST(KioskHostile, HugeTimeGapsReplay) {
  const fs::path dir = Dir("times");
  std::string text = Slurp(kSession);
  const std::size_t last = text.rfind("\nE: ") + 1;
  text = text.substr(0, last) + "E: 4611686018427.387903 0000 0000 0000\n";
  Spit(dir / "gap.evemu", text);
  const Result<HeadlessRun> r = RunHeadless(Options((dir / "gap.evemu").string()), nullptr);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_GT(r.value->report["duration_s"].get<double>(), 4.6e12);
  EXPECT_EQ(r.value->report["final_screen"], "attract");
  EXPECT_GE(r.value->report["timeouts"].get<int>(), 1);
}

}  // namespace
}  // namespace sketchmo::kiosk
