// SPDX-License-Identifier: MIT
// What the bundle reader refuses (core/bundle/FORMAT.md, "Validation at load"): each case is
// the builder's test bundle with one SQL mutation, and the exact message that names the row
// and the field. Also the content hash check at load, its opt-out, and paths that are not
// regular files (which must be refused without blocking).
#include <sqlite3.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "core/bundle/bundle.h"

namespace fs = std::filesystem;

namespace sketchmo {
namespace {

fs::path TempDir() {
  const fs::path dir = fs::temp_directory_path() /
                       ("sketchmo_bundle_validation_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

const Bundle& Original() {
  static Bundle* bundle = [] {
    auto* b = new Bundle;
    const Status r = LoadBundle(SKETCHMO_TEST_BUNDLE, b);
    EXPECT_TRUE(r.ok()) << r.error;
    return b;
  }();
  return *bundle;
}

// A copy of the test bundle with `sql` applied.
std::string EditedCopy(const std::string& sql) {
  const fs::path copy = TempDir() / "edited.sketchmo";
  fs::copy_file(SKETCHMO_TEST_BUNDLE, copy, fs::copy_options::overwrite_existing);
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open(copy.c_str(), &db), SQLITE_OK);
  char* err = nullptr;
  EXPECT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err), SQLITE_OK)
      << sql << ": " << (err ? err : "");
  sqlite3_free(err);
  sqlite3_close(db);
  return copy.string();
}

// LoadBundle's error on the edited copy, without the "PATH: " prefix ("" if it loaded).
std::string LoadError(const std::string& sql, BundleLoadOptions options = {}) {
  const std::string path = EditedCopy(sql);
  Bundle b;
  const Status r = LoadBundle(path, &b, options);
  fs::remove(path);
  if (r.ok()) return "";
  EXPECT_EQ(r.error.rfind(path + ": ", 0), 0u) << r.error;
  return r.error.substr(path.size() + 2);
}

std::string Motion(int id) {
  return "motions id " + std::to_string(id) + " (" +
         Original().motions[static_cast<std::size_t>(id)].name + ")";
}

TEST(BundleValidation, TheTestBundleLoadsWithItsHashChecked) {
  ASSERT_FALSE(Original().motions.empty());
  EXPECT_EQ(LoadError(""), "");
}

// Issue 16: 29826162 x 144 bytes wraps to 32 in 32-bit arithmetic; the kiosk then read far
// past the playback frames.
TEST(BundleValidation, BlobSizeIsCheckedIn64Bits) {
  EXPECT_EQ(LoadError("UPDATE motions SET playback_frames=29826162, joints=zeroblob(32)"),
            Motion(0) + ": joints blob has 32 bytes, playback_frames 29826162 needs 4294967328");
}

// Issue 16: a motion without frames crashed Bundle::PlaybackFrame in the kiosk.
TEST(BundleValidation, AMotionWithoutFramesIsRefused) {
  EXPECT_EQ(LoadError("UPDATE motions SET playback_frames=0, joints=X'' WHERE id=2"),
            Motion(2) + ": playback_frames 0 outside 1..2147483647");
  EXPECT_EQ(LoadError("UPDATE motions SET playback_frames=-3 WHERE id=1"),
            Motion(1) + ": playback_frames -3 outside 1..2147483647");
  EXPECT_EQ(LoadError("UPDATE motions SET source_frames=0 WHERE id=1"),
            Motion(1) + ": source_frames 0 outside 1.." +
                std::to_string(2147483647 - Original().motions[1].source_frame_offset));
  EXPECT_EQ(LoadError("UPDATE motions SET source_frame_offset=-1 WHERE id=1"),
            Motion(1) + ": source_frame_offset -1 outside 0..2147483647");
  EXPECT_EQ(LoadError("UPDATE motions SET subject=4294967298 WHERE id=1"),
            Motion(1) + ": subject 4294967298 outside -2147483648..2147483647");
}

TEST(BundleValidation, FrameRatesMustBeSane) {
  EXPECT_EQ(LoadError("UPDATE motions SET playback_fps=0 WHERE id=1"),
            Motion(1) + ": playback_fps 0 is not a frame rate in (0, 10000]");
  EXPECT_EQ(LoadError("UPDATE motions SET source_fps=1e300 WHERE id=3"),
            Motion(3) + ": source_fps 1e+300 is not a frame rate in (0, 10000]");
  EXPECT_EQ(LoadError("UPDATE motions SET source_fps=-9e999 WHERE id=0"),
            Motion(0) + ": source_fps -inf is not a frame rate in (0, 10000]");
  EXPECT_EQ(LoadError("UPDATE meta SET value='inf' WHERE key='playback_fps'"),
            "meta.playback_fps 'inf' is not a frame rate in (0, 10000]");
  EXPECT_EQ(LoadError("UPDATE meta SET value='30x' WHERE key='playback_fps'"),
            "meta.playback_fps '30x' is not a frame rate in (0, 10000]");
}

TEST(BundleValidation, JointsMustBeFinite) {
  // Float 3 of motion 1 is frame 0, joint Spine, x: a NaN (0x7fc00000, little-endian).
  EXPECT_EQ(LoadError("UPDATE motions SET joints=substr(joints,1,12)||X'0000C07F'||"
                      "substr(joints,17) WHERE id=1"),
            Motion(1) + ": joints frame 0 joint Spine x is nan, not a finite coordinate within "
                        "10000 m");
  // The last float of motion 0: the last frame, RFoot, z; +inf.
  const int last = Original().motions[0].playback_frames - 1;
  EXPECT_EQ(LoadError("UPDATE motions SET joints=substr(joints,1,length(joints)-4)||X'0000807F'"
                      " WHERE id=0"),
            Motion(0) + ": joints frame " + std::to_string(last) +
                " joint RFoot z is inf, not a finite coordinate within 10000 m");
  // Key posture 4, float 16: joint LHand (5), y; 1e30 (0x7149f2ca) is finite but absurd.
  EXPECT_EQ(LoadError("UPDATE keyposes SET pose=substr(pose,1,64)||X'CAF24971'||"
                      "substr(pose,69) WHERE id=4"),
            "keyposes id 4: pose frame 0 joint LHand y is 1.00000002e+30, not a finite "
            "coordinate within 10000 m");
}

// Issue 16: one NaN in a feature blob made every query answer no candidates, silently.
TEST(BundleValidation, FeaturesMustBeFiniteAndInTheUnitInterval) {
  const std::string first_dim = Original().selected_names[0];
  EXPECT_EQ(LoadError("UPDATE points SET features=X'0000C07F'||substr(features,5) WHERE id=3"),
            "points id 3: features[0] (" + first_dim + ") is nan, not a number in [0, 1]");
  // 1.5 (0x3fc00000) at dimension 2.
  EXPECT_EQ(LoadError("UPDATE points SET features=substr(features,1,8)||X'0000C03F'||"
                      "substr(features,13) WHERE id=17"),
            "points id 17: features[2] (" + Original().selected_names[2] +
                ") is 1.5, not a number in [0, 1]");
  // -0.25 (0xbe800000).
  EXPECT_EQ(LoadError("UPDATE points SET features=X'000080BE'||substr(features,5) WHERE id=0"),
            "points id 0: features[0] (" + first_dim + ") is -0.25, not a number in [0, 1]");
}

TEST(BundleValidation, ViewsAndReferencesBetweenTablesMustBeValid) {
  const std::string motions = std::to_string(Original().motions.size() - 1);
  const std::string keyposes = std::to_string(Original().keyposes.size() - 1);
  EXPECT_EQ(LoadError("UPDATE points SET view=9 WHERE id=3"), "points id 3: view 9 outside 1..8");
  EXPECT_EQ(LoadError("UPDATE points SET view=0 WHERE id=5"), "points id 5: view 0 outside 1..8");
  EXPECT_EQ(LoadError("UPDATE points SET keypose=-1 WHERE id=6"),
            "points id 6: keypose -1 is not a keyposes id (0.." + keyposes + ")");
  EXPECT_EQ(LoadError("UPDATE keyposes SET motion=999 WHERE id=0"),
            "keyposes id 0: motion 999 is not a motions id (0.." + motions + ")");
}

TEST(BundleValidation, KeyposeFramesAndTimesMustLieWithinTheirMotion) {
  const BundleKeypose& k = Original().keyposes[2];
  const BundleMotion& m = Original().motions[static_cast<std::size_t>(k.motion)];
  char length[32];
  std::snprintf(length, sizeof length, "%.9g", (m.source_frames - 1) / m.source_fps);
  EXPECT_EQ(LoadError("UPDATE keyposes SET time_s=1e9 WHERE id=2"),
            "keyposes id 2: time_s 1e+09 outside motion " + m.name + "'s 0.." + length + " s");
  EXPECT_EQ(LoadError("UPDATE keyposes SET time_s=-9e999 WHERE id=2"),
            "keyposes id 2: time_s -inf outside motion " + m.name + "'s 0.." + length + " s");
  EXPECT_EQ(LoadError("UPDATE keyposes SET source_frame=-5 WHERE id=2"),
            "keyposes id 2: source_frame -5 outside motion " + m.name + "'s kept frames " +
                std::to_string(m.source_frame_offset) + ".." +
                std::to_string(m.source_frame_offset + m.source_frames - 1));
}

TEST(BundleValidation, MetaIntegersMustFit) {
  // 2^32 + 81 used to be cut to 81 and read as a sound dims value.
  EXPECT_EQ(LoadError("UPDATE meta SET value='" + std::to_string((1ll << 32) + Original().dims) +
                      "' WHERE key='dims'"),
            "meta.dims missing or out of range 1..805");
}

// Issue 16: edits the checks above cannot see (a changed feature value still in [0, 1], a
// changed description) were loaded by the kiosk and the query tool and changed answers.
TEST(BundleValidation, TheContentHashIsCheckedByDefault) {
  const std::string stored = *Original().Meta("content_hash");
  for (const char* sql :
       {"UPDATE points SET features=X'0000003F'||substr(features,5) WHERE id=11",
        "UPDATE motions SET description=description||'!' WHERE id=0",
        "UPDATE meta SET value='9' WHERE key='ls_k'"}) {
    const std::string error = LoadError(sql);
    EXPECT_EQ(error.find("content hash "), 0u) << sql << ": " << error;
    EXPECT_NE(error.find(" differs from meta.content_hash " + stored +
                         ": the file was changed after it was built"),
              std::string::npos)
        << error;
    BundleLoadOptions off;
    off.verify_content_hash = false;
    EXPECT_EQ(LoadError(sql, off), "") << sql;
  }
  EXPECT_EQ(LoadError("DELETE FROM meta WHERE key='content_hash'"),
            "meta.content_hash missing (load without the hash check to use it)");
  // A value check still names its field first: the hash is the last check.
  EXPECT_EQ(LoadError("UPDATE points SET view=9 WHERE id=3"), "points id 3: view 9 outside 1..8");
}

TEST(BundleValidation, OnlyRegularFilesAreOpened) {
  const fs::path dir = TempDir();
  const std::string fifo = (dir / "bundle.fifo").string();
  ::unlink(fifo.c_str());
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  Bundle b;
  // Before the fix this blocked for ever in open(); ctest's timeout would fail it.
  EXPECT_EQ(LoadBundle(fifo, &b).error, fifo + ": is a FIFO, not a regular file");
  EXPECT_EQ(LoadBundle(dir.string(), &b).error, dir.string() + ": is a folder, not a regular file");
  EXPECT_EQ(LoadBundle("/dev/null", &b).error, "/dev/null: is a device, not a regular file");
  EXPECT_EQ(LoadBundle((dir / "none").string(), &b).error,
            (dir / "none").string() + ": cannot open: No such file or directory");
  // A symlink to the bundle is followed: it is the regular file behind it that counts.
  const fs::path link = dir / "link.sketchmo";
  fs::remove(link);
  fs::create_symlink(SKETCHMO_TEST_BUNDLE, link);
  EXPECT_TRUE(LoadBundle(link.string(), &b).ok());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace sketchmo
