// SPDX-License-Identifier: MIT
// Fixture helpers shared by the tests/mocap suites: fixture text read without the library's own
// reader (zlib directly, plain or gzip), gzip members, and a temporary folder per test that
// writes files and strips its own path from import errors. Uses only zlib and the standard
// library, so the suites can still build against older importers.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace sketchmo::mocap::test {

inline const std::string kMocapData = std::string(SKETCHMO_SOURCE_DIR) + "/tests/data/mocap/";
inline const std::string kBuilderData =
    std::string(SKETCHMO_SOURCE_DIR) + "/tests/data/builder/";

// A file's text, inflated when it is gzip.
inline std::string Slurp(const std::string& path) {
  gzFile gz = gzopen(path.c_str(), "rb");
  std::string out;
  char buf[1 << 15];
  int n = 0;
  while (gz && (n = gzread(gz, buf, sizeof buf)) > 0) out.append(buf, static_cast<size_t>(n));
  if (gz) gzclose(gz);
  return out;
}

// One gzip member holding `text`.
inline std::string GzipMember(const std::string& text) {
  z_stream z{};
  EXPECT_EQ(deflateInit2(&z, 9, Z_DEFLATED, 16 + MAX_WBITS, 8, Z_DEFAULT_STRATEGY), Z_OK);
  std::string out(deflateBound(&z, text.size()), '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(text.data()));
  z.avail_in = static_cast<uInt>(text.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  EXPECT_EQ(deflate(&z, Z_FINISH), Z_STREAM_END);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

// A fresh folder named after the running test and the process (two trees running the suite
// at once do not collide), removed at the end.
class TempDir {
 public:
  explicit TempDir(const std::string& prefix) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            (prefix + "_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  // Writes `bytes` at NAME (folders in it are made) and returns the path.
  std::string Write(const std::string& name, const std::string& bytes) const {
    const std::filesystem::path p = path_ / name;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << bytes;
    return p.string();
  }
  std::string path() const { return path_.string(); }
  // An error "DIR/NAME:LINE: what" as "NAME:LINE: what"; other text as it is.
  std::string Stripped(const std::string& error) const {
    const std::string prefix = path() + "/";
    return error.compare(0, prefix.size(), prefix) == 0 ? error.substr(prefix.size()) : error;
  }

 private:
  std::filesystem::path path_;
};

}  // namespace sketchmo::mocap::test
