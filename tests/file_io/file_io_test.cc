// SPDX-License-Identifier: MIT
// formats/file_io: regular files only on input, atomic writes that never follow a planted
// symlink, never widen with the umask and never damage the old output.
#include "formats/file_io/file_io.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace sketchmo::file_io {
namespace {

namespace fs = std::filesystem;

class FileIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("sketchmo_file_io_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Path(const char* name) const { return (dir_ / name).string(); }
  static std::string Slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  static unsigned ModeOf(const std::string& path) {
    struct stat st {};
    EXPECT_EQ(::stat(path.c_str(), &st), 0);
    return st.st_mode & 0777;
  }
  int EntriesIn() const {
    int n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir_)) ++n;
    return n;
  }

  fs::path dir_;
};

TEST_F(FileIoTest, RefusesAFifoADeviceAndADirectoryWithoutBlocking) {
  const std::string fifo = Path("fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // A FIFO with no writer: a plain open would block here forever.
  Result<std::string> r = ReadRegularFile(fifo, 1 << 20);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error, fifo + ": is a FIFO, not a regular file");
  EXPECT_EQ(CheckRegularFile(fifo).error, fifo + ": is a FIFO, not a regular file");

  r = ReadRegularFile("/dev/zero", 1 << 20);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error, "/dev/zero: is a character device, not a regular file");

  r = ReadRegularFile(dir_.string(), 1 << 20);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error, dir_.string() + ": is a directory, not a regular file");

  EXPECT_NE(ReadRegularFile(Path("missing"), 10).error.find("missing: cannot open"),
            std::string::npos);
}

TEST_F(FileIoTest, ReadsWholeFilesAndRefusesOnesOverTheBound) {
  const std::string p = Path("a.txt");
  std::ofstream(p) << "hello\n";
  Result<std::string> r = ReadRegularFile(p, 6);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(*r.value, "hello\n");
  r = ReadRegularFile(p, 5);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error, p + ": 6 bytes, over the limit of 5");
}

TEST_F(FileIoTest, WritesWithTheGivenModeWhateverTheUmask) {
  const mode_t old = ::umask(0);  // the loosest umask: 0666 would come out world-writable
  const std::string report = Path("report.json");
  const std::string recording = Path("session.evemu");
  ASSERT_TRUE(WriteFileAtomically(report, "{}\n").ok());
  ASSERT_TRUE(WriteFileAtomically(recording, "E: 0\n", kModePrivate).ok());
  ::umask(077);  // the tightest: the shared mode still applies
  const std::string shot = Path("shot.png");
  ASSERT_TRUE(WriteFileAtomically(shot, "png").ok());
  ::umask(old);
  EXPECT_EQ(ModeOf(report), 0644u);
  EXPECT_EQ(ModeOf(recording), 0600u);
  EXPECT_EQ(ModeOf(shot), 0644u);
  EXPECT_EQ(Slurp(report), "{}\n");
  EXPECT_EQ(EntriesIn(), 3);  // no temporary file left behind
}

TEST_F(FileIoTest, ReplacesAnExistingOutputWhole) {
  const std::string p = Path("report.json");
  std::ofstream(p) << "old report, longer than the new one\n";
  ASSERT_TRUE(WriteFileAtomically(p, "new\n").ok());
  EXPECT_EQ(Slurp(p), "new\n");
  EXPECT_EQ(EntriesIn(), 1);
}

TEST_F(FileIoTest, NeverWritesThroughASymlinkPlantedAtTheOutput) {
  const std::string victim = Path("victim");
  std::ofstream(victim) << "precious\n";
  const std::string out = Path("report.json");
  ASSERT_EQ(::symlink(victim.c_str(), out.c_str()), 0);
  const Status s = WriteFileAtomically(out, "overwritten\n");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error, out + ": is a symbolic link, not a regular file");
  EXPECT_EQ(Slurp(victim), "precious\n");
  EXPECT_TRUE(fs::is_symlink(out));
  EXPECT_EQ(EntriesIn(), 2);
}

TEST_F(FileIoTest, ASymlinkAtTheOldFixedTemporaryNameIsIgnored) {
  // Before: the report went to "OUT.tmp" first, so a link planted there was written through.
  const std::string victim = Path("victim");
  std::ofstream(victim) << "precious\n";
  const std::string out = Path("report.json");
  ASSERT_EQ(::symlink(victim.c_str(), (out + ".tmp").c_str()), 0);
  ASSERT_TRUE(WriteFileAtomically(out, "report\n").ok());
  EXPECT_EQ(Slurp(out), "report\n");
  EXPECT_EQ(Slurp(victim), "precious\n");
}

TEST_F(FileIoTest, AFailedWriteLeavesTheOldOutputAndNoTemporary) {
  const std::string p = Path("sub");
  fs::create_directories(p);
  std::ofstream(p + "/report.json") << "old\n";
  ::chmod(p.c_str(), 0500);  // the folder cannot take the temporary file
  const Status s = WriteFileAtomically(p + "/report.json", "new\n");
  ::chmod(p.c_str(), 0700);
  if (::geteuid() == 0) {
    // root ignores the folder's mode, so the write above succeeded: put the old output back
    // and make the write itself fail instead, with a file size limit that root obeys too.
    ASSERT_TRUE(s.ok()) << s.error;
    std::ofstream(p + "/report.json") << "old\n";
    rlimit old_limit{};
    ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old_limit), 0);
    rlimit tiny = old_limit;
    tiny.rlim_cur = 2;
    const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);  // EFBIG instead of a signal
    ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &tiny), 0);
    const Status too_big = WriteFileAtomically(p + "/report.json", "new\n");
    ::setrlimit(RLIMIT_FSIZE, &old_limit);
    std::signal(SIGXFSZ, old_handler);
    ASSERT_FALSE(too_big.ok());
    EXPECT_NE(too_big.error.find("report.json: cannot write"), std::string::npos) << too_big.error;
    const Status missing = WriteFileAtomically(Path("nowhere/report.json"), "new\n");
    ASSERT_FALSE(missing.ok());
    EXPECT_NE(missing.error.find("nowhere/report.json: cannot create a temporary file"),
              std::string::npos);
  } else {
    ASSERT_FALSE(s.ok());
  }
  EXPECT_EQ(Slurp(p + "/report.json"), "old\n");
  int n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(p)) ++n;
  EXPECT_EQ(n, 1);
}

TEST_F(FileIoTest, EnsureDirectoryCreatesParentsAndRefusesAFile) {
  const std::string d = Path("a/b/c");
  ASSERT_TRUE(EnsureDirectory(d).ok());
  EXPECT_TRUE(fs::is_directory(d));
  EXPECT_TRUE(EnsureDirectory(d).ok());  // idempotent
  const std::string f = Path("file");
  std::ofstream(f) << "x";
  EXPECT_EQ(EnsureDirectory(f).error, f + ": is a regular file, not a folder");
}

}  // namespace
}  // namespace sketchmo::file_io
