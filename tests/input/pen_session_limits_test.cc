// SPDX-License-Identifier: MIT
// Hostile pen-session files (issue 16): every limit of ReadLimits is enforced with an exact
// "file:line: what" message, files that are not regular are refused without blocking, and
// nesting that used to overflow the stack is refused at the limit.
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

#include "formats/pen_session/evemu.h"
#include "formats/pen_session/libinput_record.h"
#include "formats/pen_session/yaml_subset.h"

namespace sketchmo::pen_session {
namespace {

namespace fs = std::filesystem;

const std::string kData = std::string(SKETCHMO_SOURCE_DIR) + "/tests/data/pen/";
const std::string kTap = kData + "wacom-intuos4_6x9_stylus_tap-evemu_devices.evemu";
const std::string kTapYaml = kData + "libinput-yaml/wacom-intuos4_6x9_stylus_tap-evemu_devices.yml";

constexpr std::string_view kHeader =
    "# EVEMU 1.3\n"
    "N: Test Pen\n"
    "I: 0003 056a 00b9 0104\n"
    "P: 00 00 00 00 00 00 00 00\n"
    "B: 00 0b 00 00 00 00 00 00 00\n"
    "A: 00 0 1000 0 0 10\n";

constexpr std::string_view kYamlHead =
    "version: 1\n"
    "devices:\n"
    "- evdev:\n"
    "    name: \"Pen\"\n"
    "    id: [3, 1386, 185, 260]\n"
    "    codes:\n"
    "      3: [0, 1]\n"
    "  events:\n";

std::string EvemuError(std::string_view text, const ReadLimits& limits = {}) {
  const Result<Session> r = ParseEvemu(text, "bad.evemu", limits);
  EXPECT_FALSE(r.ok());
  return r.error;
}

std::string YamlError(std::string_view text, const ReadLimits& limits = {}) {
  const Result<std::vector<Session>> r = ParseLibinputRecord(text, "bad.yml", limits);
  EXPECT_FALSE(r.ok());
  return r.error;
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Was a stack overflow: the flow parser recursed once per bracket. With the default limits
// such a line is refused for its length already; with the line limit raised, for its depth.
TEST(PenSessionLimits, DeepFlowNestingIsRefusedAtTheLimit) {
  const std::string deep = "key: " + std::string(100000, '[') + std::string(100000, ']') + "\n";
  EXPECT_EQ(ParseYamlSubset("a: 1\n" + deep, "deep.yml").error,
            "deep.yml:2: line of 200005 bytes, over the limit of 65536");
  ReadLimits long_lines;
  long_lines.max_line_bytes = 1 << 20;
  EXPECT_EQ(ParseYamlSubset("a: 1\n" + deep, "deep.yml", long_lines).error,
            "deep.yml:2: nested deeper than 64 levels, over the limit");
  std::string maps = "key: ";
  for (int i = 0; i < 100000; ++i) maps += "{a: ";
  EXPECT_EQ(ParseYamlSubset(maps + "\n", "m.yml", long_lines).error,
            "m.yml:1: nested deeper than 64 levels, over the limit");
  // 64 levels (the block mapping at the top is one) still parse.
  const std::string ok = "key: " + std::string(63, '[') + std::string(63, ']') + "\n";
  EXPECT_TRUE(ParseYamlSubset(ok, "ok.yml").ok());
  const std::string over = "key: " + std::string(64, '[') + std::string(64, ']') + "\n";
  EXPECT_EQ(ParseYamlSubset(over, "o.yml").error,
            "o.yml:1: nested deeper than 64 levels, over the limit");
}

// The same through block sequences written on one line ("- - - ...") and through indentation.
TEST(PenSessionLimits, DeepBlockNestingIsRefusedAtTheLimit) {
  std::string dashes;
  for (int i = 0; i < 30000; ++i) dashes += "- ";
  dashes += "x\n";
  EXPECT_EQ(ParseYamlSubset(dashes, "d.yml").error,
            "d.yml:1: nested deeper than 64 levels, over the limit");
  std::string indented;
  for (int i = 0; i < 200; ++i) indented += std::string(static_cast<std::size_t>(i), ' ') + "k:\n";
  EXPECT_EQ(ParseYamlSubset(indented, "i.yml").error,
            "i.yml:65: nested deeper than 64 levels, over the limit");
  ReadLimits deeper;
  deeper.max_depth = 300;
  EXPECT_TRUE(ParseYamlSubset(indented, "i.yml", deeper).ok());
}

TEST(PenSessionLimits, LongLinesAreRefusedWithTheirLine) {
  const std::string h(kHeader);
  const std::string long_name = "N: " + std::string(70000, 'x') + "\n";
  EXPECT_EQ(EvemuError("# EVEMU 1.3\n" + long_name),
            "bad.evemu:2: line of 70003 bytes, over the limit of 65536");
  EXPECT_EQ(YamlError(std::string(kYamlHead) + "# " + std::string(70000, 'c') + "\n"),
            "bad.yml:9: line of 70002 bytes, over the limit of 65536");
  // The longest line of kHeader is its B: line, 29 bytes without the newline.
  ReadLimits small;
  small.max_line_bytes = 28;
  EXPECT_EQ(EvemuError(h, small), "bad.evemu:5: line of 29 bytes, over the limit of 28");
  small.max_line_bytes = 29;
  EXPECT_TRUE(ParseEvemu(h, "ok.evemu", small).ok());
}

TEST(PenSessionLimits, EventCountsAreBounded) {
  const std::string h(kHeader);
  std::string events;
  for (int i = 0; i < 5; ++i) events += "E: 0.00000" + std::to_string(i) + " 0003 0000 5\n";
  ReadLimits four;
  four.max_events = 4;
  EXPECT_EQ(EvemuError(h + events, four), "bad.evemu:11: more than 4 events, over the limit");
  four.max_events = 5;
  EXPECT_TRUE(ParseEvemu(h + events, "ok.evemu", four).ok());

  std::string yaml(kYamlHead);
  yaml += "  - evdev:\n";
  for (int i = 0; i < 5; ++i) yaml += "    - [0, " + std::to_string(i) + ", 3, 0, 5]\n";
  four.max_events = 4;
  EXPECT_EQ(YamlError(yaml, four), "bad.yml:14: more than 4 events, over the limit");
  // Counted over the whole file: a second device does not start again at 0.
  std::string two(kYamlHead);
  two += "  - evdev:\n    - [0, 1, 3, 0, 5]\n    - [0, 2, 3, 0, 5]\n    - [0, 3, 3, 0, 5]\n";
  two += two.substr(two.find("- evdev:\n    name"));
  four.max_events = 5;
  EXPECT_EQ(YamlError(two, four), "bad.yml:22: more than 5 events, over the limit");
  four.max_events = 6;
  EXPECT_TRUE(ParseLibinputRecord(two, "ok.yml", four).ok());
}

TEST(PenSessionLimits, FileSizeIsBoundedBeforeReading) {
  ReadLimits small;
  small.max_file_bytes = 100;
  const std::uint64_t size = fs::file_size(kTap);
  EXPECT_EQ(ReadEvemuFile(kTap, small).error,
            kTap + ": " + std::to_string(size) + " bytes, over the limit of 100");
  EXPECT_EQ(
      ReadLibinputRecordFile(kTapYaml, small).error,
      kTapYaml + ": " + std::to_string(fs::file_size(kTapYaml)) + " bytes, over the limit of 100");
  small.max_file_bytes = size;
  EXPECT_TRUE(ReadEvemuFile(kTap, small).ok());
}

// Was: /dev/zero read until memory ran out.
TEST(PenSessionLimits, DevicesAndFoldersAreNotSessions) {
  EXPECT_EQ(ReadEvemuFile("/dev/zero").error,
            "/dev/zero: is a character device, not a regular file");
  EXPECT_EQ(ReadLibinputRecordFile("/dev/null").error,
            "/dev/null: is a character device, not a regular file");
  EXPECT_EQ(ReadEvemuFile(kData).error, kData + ": is a directory, not a regular file");
}

// Was: opening a FIFO with no writer blocked forever. The read runs on a thread so that the
// old behaviour fails the test instead of hanging it: after 10 s a writer is opened, which
// releases the reader.
TEST(PenSessionLimits, AFifoIsRefusedWithoutBlocking) {
  const std::string fifo = (fs::path(testing::TempDir()) / "session_fifo.evemu").string();
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::atomic<bool> done{false};
  std::string error;
  std::thread reader([&] {
    error = ReadEvemuFile(fifo).error;
    done = true;
  });
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!done && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const bool blocked = !done;
  if (blocked) {
    const int w = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
    if (w >= 0) ::close(w);
  }
  reader.join();
  EXPECT_FALSE(blocked) << "reading a FIFO blocked";
  EXPECT_EQ(error, fifo + ": is a FIFO, not a regular file");
  fs::remove(fifo);
}

TEST(PenSessionLimits, NulBytesAreRefused) {
  using namespace std::string_literals;
  const std::string h(kHeader);
  EXPECT_EQ(EvemuError(h + "E: 0.000001 0003 0000 5\0\n"s),
            "bad.evemu:7: NUL byte in the line (not a text file?)");
  EXPECT_EQ(EvemuError("# EVEMU 1.3\nN: Pe\0n\nI: 0003 0001 0001 0001\n"s),
            "bad.evemu:2: NUL byte in the line (not a text file?)");
  EXPECT_EQ(YamlError(std::string(kYamlHead) + "  - evdev: [\0]\n"s),
            "bad.yml:9: NUL byte in the line (not a text file?)");
}

// Negative or out-of-range codes used to be stored (as std::map keys -1, 0x7fff...) and written
// back as "A: ffffffff".
TEST(PenSessionLimits, AbsurdCodesAreRefused) {
  const std::string h(kHeader);
  EXPECT_EQ(EvemuError(h + "A: -1 0 10 0 0 0\n"), "bad.evemu:7: A: bad axis code '-1'");
  EXPECT_EQ(EvemuError(h + "A: 40 0 10 0 0 0\n"), "bad.evemu:7: A: bad axis code '40'");
  EXPECT_EQ(EvemuError(h + "B: -3 00\n"), "bad.evemu:7: B: needs an event type 00..1f first");
  EXPECT_EQ(EvemuError(h + "L: -1 1\n"), "bad.evemu:7: L: needs a hex code 00..0f and a value");
  EXPECT_EQ(EvemuError(h + "S: 11 1\n"), "bad.evemu:7: S: needs a hex code 00..10 and a value");
  EXPECT_EQ(EvemuError(h + "E: 0.000001 0003 0300 5\n"), "bad.evemu:7: E: bad event code '0300'");
  EXPECT_EQ(EvemuError(h + "E: 0.000001 -003 0000 5\n"), "bad.evemu:7: E: bad event type '-003'");
  EXPECT_TRUE(ParseEvemu(h + "L: 0f 1\nS: 10 0\n", "ok.evemu").ok());
  // Extreme but valid axis values are kept as they are.
  const Result<Session> wide = ParseEvemu(h + "A: 01 -2147483648 2147483647 0 0 0\n", "w.evemu");
  ASSERT_TRUE(wide.ok()) << wide.error;
  EXPECT_EQ(wide.value->device.absinfo.at(1), (AbsInfo{0, INT32_MIN, INT32_MAX, 0, 0, 0}));
  EXPECT_EQ(EvemuError(h + "A: 01 -2147483649 0 0 0 0\n"),
            "bad.evemu:7: A: bad number '-2147483649'");
}

TEST(PenSessionLimits, HugeTimesAreRefusedOrKeptExactly) {
  const std::string h(kHeader);
  EXPECT_EQ(EvemuError(h + "E: 99999999999999999999.000000 0003 0000 5\n"),
            "bad.evemu:7: E: bad time '99999999999999999999.000000' (want sec.usec, 6 digits of "
            "usec)");
  EXPECT_EQ(EvemuError(h + "E: 4611686018428.000000 0003 0000 5\n"),
            "bad.evemu:7: E: bad time '4611686018428.000000' (want sec.usec, 6 digits of usec)");
  EXPECT_EQ(EvemuError(h + "E: -1.000000 0003 0000 5\n"),
            "bad.evemu:7: E: bad time '-1.000000' (want sec.usec, 6 digits of usec)");
  const Result<Session> far = ParseEvemu(h + "E: 4611686018427.000000 0003 0000 5\n", "f.evemu");
  ASSERT_TRUE(far.ok()) << far.error;
  EXPECT_EQ(far.value->events[0].time_us, 4611686018427000000LL);
  std::string yaml(kYamlHead);
  yaml += "  - evdev:\n    - [2147483648, 0, 3, 0, 5]\n";
  EXPECT_EQ(YamlError(yaml),
            "bad.yml:10: event [sec, usec, type, code, value]: bad integer '2147483648'");
}

// CRLF files (saved on Windows) read exactly like their LF originals, in both formats.
TEST(PenSessionLimits, CrlfFilesReadLikeTheirOriginals) {
  const auto crlf = [](const std::string& text) {
    std::string out;
    for (const char c : text) {
      if (c == '\n') out += '\r';
      out += c;
    }
    return out;
  };
  const std::string evemu = Slurp(kTap);
  const Result<Session> lf = ParseEvemu(evemu, "lf"), cr = ParseEvemu(crlf(evemu), "crlf");
  ASSERT_TRUE(lf.ok()) << lf.error;
  ASSERT_TRUE(cr.ok()) << cr.error;
  EXPECT_EQ(lf.value->device, cr.value->device);
  EXPECT_EQ(lf.value->events, cr.value->events);
  const std::string yaml = Slurp(kTapYaml);
  const auto ylf = ParseLibinputRecord(yaml, "lf"), ycr = ParseLibinputRecord(crlf(yaml), "crlf");
  ASSERT_TRUE(ylf.ok()) << ylf.error;
  ASSERT_TRUE(ycr.ok()) << ycr.error;
  EXPECT_EQ(ylf.value->front().device, ycr.value->front().device);
  EXPECT_EQ(ylf.value->front().events, ycr.value->front().events);
}

// A name that is not UTF-8 is read as the bytes it is (the kiosk replaces them in its JSON).
TEST(PenSessionLimits, NonUtf8NamesAreKeptAsBytes) {
  const std::string text = "# EVEMU 1.3\nN: Caf\xe9 \xff\xfe\nI: 0003 0001 0001 0001\n";
  const Result<Session> r = ParseEvemu(text, "n.evemu");
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.value->device.name, "Caf\xe9 \xff\xfe");
  std::string yaml(kYamlHead);
  yaml.replace(yaml.find("\"Pen\""), 5, "\"P\xe9n\"");
  const auto y = ParseLibinputRecord(yaml, "n.yml");
  ASSERT_TRUE(y.ok()) << y.error;
  EXPECT_EQ(y.value->front().device.name, "P\xe9n");
}

// Recordings are written whole through a temporary file, private whatever the umask, and a
// symlink planted at the path is not followed.
TEST(PenSessionLimits, RecordingsAreWrittenPrivatelyAndAtomically) {
  const fs::path dir = fs::path(testing::TempDir()) / "pen_session_write";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const Result<Session> s = ReadEvemuFile(kTap);
  ASSERT_TRUE(s.ok()) << s.error;
  const mode_t old_mask = ::umask(0);
  const std::string path = (dir / "rec.evemu").string();
  const Status written = WriteEvemuFile(*s.value, path);
  ::umask(old_mask);
  ASSERT_TRUE(written.ok()) << written.error;
  EXPECT_EQ(fs::status(path).permissions() & fs::perms::all, fs::perms(0600));
  EXPECT_EQ(Slurp(path), FormatEvemu(*s.value));

  const fs::path victim = dir / "victim";
  std::ofstream(victim) << "keep me";
  fs::create_symlink(victim, dir / "link.evemu");
  const Status refused = WriteEvemuFile(*s.value, (dir / "link.evemu").string());
  EXPECT_FALSE(refused.ok());
  EXPECT_EQ(refused.error,
            (dir / "link.evemu").string() + ": is a symbolic link, not a regular file");
  EXPECT_EQ(Slurp(victim.string()), "keep me");
  fs::create_symlink(victim, dir / "old.evemu.tmp");
  const Status replaced = WriteEvemuFile(*s.value, (dir / "old.evemu").string());
  ASSERT_TRUE(replaced.ok()) << replaced.error;
  EXPECT_EQ(Slurp(victim.string()), "keep me");
  EXPECT_TRUE(fs::is_symlink(dir / "old.evemu.tmp"));
}

}  // namespace
}  // namespace sketchmo::pen_session
