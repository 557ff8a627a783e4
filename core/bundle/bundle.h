// SPDX-License-Identifier: MIT
// Reader of the posture bundle (FORMAT.md beside this file). Loading allocates; nothing here
// is on the query path. The engine searches the stored search index when the bundle has a
// sound one, else it builds one from `features` (Engine::Init).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/bundle/lane_hash.h"
#include "core/bundle/search_index.h"
#include "core/descriptor/descriptor.h"
#include "core/result/result.h"
#include "core/skeleton/pose.h"

struct sqlite3;

namespace sketchmo {

// The version written; the reader also reads every version from kOldestBundleFormatVersion
// (FORMAT.md, "Versioning": version 1 has no titles, which then come from the descriptions;
// versions 1 and 2 have no stored search index, which the engine then builds; versions 1 to 3
// select 2GPD dimensions only).
inline constexpr int kBundleFormatVersion = 4;
inline constexpr int kOldestBundleFormatVersion = 1;
// Floats per stored pose (playback frames and key postures): 12 joints x (x, y, z).
inline constexpr int kPoseFloats = kJointCount * 3;

struct BundleMotion {
  std::string name;  // the motion id: "49_02" for a CMU trial, else the file's stem ("walk")
  int subject = 0, trial = 0;  // CMU's numbers; -1 for a motion that is not a CMU trial
  std::string description, categories, source_file, source_format;
  // What a visitor reads: "Cartwheel" / "dance, pirouettes and a jete". Curated (the titles
  // table) or, without a curated row, FallbackTitle() of the description.
  std::string title, subtitle;
  bool curated_title = false;
  double source_fps = 0;
  int source_frame_offset = 0, source_frames = 0;
  double playback_fps = 0;
  int playback_frames = 0;
  std::size_t first_playback_frame = 0;  // index into Bundle::playback
  int first_keypose = 0, keypose_count = 0;  // range in Bundle::keyposes
};

struct BundleKeypose {
  int motion = 0;
  int source_frame = 0;
  double time_s = 0;
  std::array<float, kPoseFloats> pose{};  // metres, Y up
};

struct Bundle {
  int format_version = kBundleFormatVersion;  // PRAGMA user_version of the file read
  // Parameters the bundle was built with.
  DescriptorParams params;
  int dims = 0;
  std::vector<int> selected_dims;  // dims entries, indices into the 783-dim descriptor
  std::vector<std::string> selected_names;
  std::vector<double> selected_scores;
  std::string selection;  // smallest | highest | all
  double playback_fps = 0;
  bool every_frame = false;
  std::vector<std::pair<std::string, std::string>> meta;  // every meta row, key order

  std::vector<BundleMotion> motions;
  std::vector<BundleKeypose> keyposes;
  std::vector<float> playback;  // all motions' frames, 12 x 3 floats each

  // Index points: point i is (point_keypose[i], point_view[i]) with features at
  // features[i * dims .. (i + 1) * dims), or, when all_features is false, at PointFeatures(i).
  std::vector<std::int32_t> point_keypose;
  std::vector<std::uint8_t> point_view;
  std::vector<float> features;
  // False for a bundle loaded with BundleLoadOptions::all_features false whose stored search
  // index the reader accepted: `features` then holds only the spot-check points' rows
  // (SpotCheckStride), in point order.
  bool all_features = true;

  // The stored search index (FORMAT.md "Search index"), null when the file has none or one
  // that does not fit it; then search_problem says why (empty: none stored). The writer
  // stores it when set.
  std::shared_ptr<const StoredSearch> search;
  std::string search_problem;

  std::size_t point_count() const { return point_keypose.size(); }
  // Point p's features (dims floats), or null when the bundle was loaded without them.
  const float* PointFeatures(std::size_t p) const;
  // Frame f of a motion's playback as a Pose3D.
  Pose3D PlaybackFrame(const BundleMotion& m, int f) const;
  Pose3D KeyposePose(int keypose) const;
  const std::string* Meta(const std::string& key) const;
};

// Bounds of a title and a subtitle, in bytes of UTF-8 (the builder's table and the reader
// refuse longer ones; FallbackTitle cuts at a word to stay within them).
inline constexpr std::size_t kMaxTitleBytes = 48;
inline constexpr std::size_t kMaxSubtitleBytes = 96;

struct MotionTitle {
  std::string title, subtitle;
};
// A title from CMU's description when no curated one exists (FORMAT.md, "Titles"): the first
// clause ("dance - cartwheel-like start, pirouettes" -> "Dance"), underscores and CamelCase
// spaced out, capitalised; the rest of the description is the subtitle. Both are bounded by
// the limits above (cut at a word, with an ellipsis). An empty description gives
// "Motion NAME" and no subtitle.
MotionTitle FallbackTitle(const std::string& description, const std::string& name);
// "" when `s` is a title or subtitle the bundle may hold (valid UTF-8, no control
// characters, at most `max_bytes`), else what is wrong with it.
std::string CheckTitleText(const std::string& s, std::size_t max_bytes);

// Limits of what the reader accepts (FORMAT.md, "Validation at load").
inline constexpr double kMaxBundleFrameRate = 10000;  // frames per second, source and playback
inline constexpr double kMaxBundleCoordinate = 1e4;   // metres, any joint coordinate

// Motion names (FORMAT.md "Motion names"): 1 to 64 bytes of printable ASCII, without
// , " \ or /, not beginning with # or a space, not ending with a space. Safe as they are in
// JSON, CSV fields, terminals, the kiosk's text and file names.
inline constexpr std::size_t kMaxMotionNameBytes = 64;
// Why `name` cannot name a motion ("is empty", "has byte 0x07 at 3, ..."), or "" when it can.
std::string MotionNameProblem(std::string_view name);

struct BundleLoadOptions {
  // Recompute the content hash and refuse the bundle when it differs from meta.content_hash.
  // On by default; its cost is in FORMAT.md ("Content hash at load").
  bool verify_content_hash = true;
  // Keep every point's features. False: when the stored search index passes the reader's
  // checks, keep only the spot-check points' (the engine searches the index's own rows, so
  // the features would be a second copy of the largest array: 157 MB at 754k points of 52
  // dims). Every row is still read, checked and hashed. LoadForSearch (core/retrieval) reads
  // the bundle again in full when the engine refuses the stored index.
  bool all_features = true;
};

// The points whose features a bundle holds when loaded without all of them: every
// SpotCheckStride(points)-th from 0, the ones the engine rotates by a stored index's axes and
// compares with the index's rows (about kSpotCheckPoints of them).
inline constexpr std::size_t kSpotCheckPoints = 64;
inline std::size_t SpotCheckStride(std::size_t points) {
  return points / kSpotCheckPoints > 1 ? points / kSpotCheckPoints : 1;
}

// Opens PATH read-only (a regular file only: a FIFO, device or folder is refused without
// blocking), checks the format version, descriptor version and parameters, every blob's size,
// every stored value's range and every reference between tables, then the content hash;
// fills `out` only when all of it is sound.
Status LoadBundle(const std::string& path, Bundle* out,
                  const BundleLoadOptions& options = {});  // error: "PATH: what"

// FNV-1a 64 over the bundle's content as FORMAT.md defines it, as 16 hex digits; fails when a
// table cannot be read. Shared by the writer and the readers.
Result<std::string> ComputeBundleContentHash(sqlite3* db);

// Incremental FNV-1a 64, for the corpus hash and the content hash of format 1 and 2 bundles.
struct Fnv1a64 {
  std::uint64_t state = 0xcbf29ce484222325ull;
  void Add(const void* data, std::size_t size);
  void AddString(const std::string& s);  // length-prefixed, so "ab"+"c" != "a"+"bc"
  std::string Hex() const;
};

// The content hash of a bundle of format `version` (FORMAT.md "meta keys", content_hash):
// FNV-1a 64 up to version 2, LaneHash64 (lane_hash.h) from version 3, over the same bytes.
class ContentHash {
 public:
  explicit ContentHash(int version) : lanes_(version >= kFirstFormatWithLaneHash) {}
  static constexpr int kFirstFormatWithLaneHash = 3;
  void Add(const void* data, std::size_t size) {
    if (lanes_)
      lane_.Add(data, size);
    else
      fnv_.Add(data, size);
  }
  void AddString(const std::string& s) {  // length-prefixed
    const std::uint64_t n = s.size();
    Add(&n, sizeof n);
    Add(s.data(), s.size());
  }
  std::string Hex() const;

 private:
  bool lanes_;
  Fnv1a64 fnv_;
  LaneHash64 lane_;
};

// Little-endian float32 blobs (the bundle's only number encoding).
void AppendFloat32LE(std::vector<std::uint8_t>* out, float v);
float ReadFloat32LE(const std::uint8_t* p);

}  // namespace sketchmo
