// SPDX-License-Identifier: MIT
// The bundle's SQLite schema (FORMAT.md beside this file), spelled once: the tables, their
// columns in the order readers and writers bind them, the meta keys, and the rows the content
// hash covers. The reader (bundle.cc), the writer (tools/builder/bundle_writer.cc) and
// sketchmo-inspect all use these names; a column added here reaches all three.
#pragma once

namespace sketchmo::schema {

inline constexpr const char* kCreateTables = R"sql(
CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE selected_dims(rank INTEGER PRIMARY KEY, dim INTEGER NOT NULL, name TEXT NOT NULL,
                           score REAL);
CREATE TABLE motions(id INTEGER PRIMARY KEY, name TEXT NOT NULL UNIQUE, subject INTEGER NOT NULL,
                     trial INTEGER NOT NULL, description TEXT NOT NULL, categories TEXT NOT NULL,
                     source_file TEXT NOT NULL, source_format TEXT NOT NULL,
                     source_fps REAL NOT NULL, source_frame_offset INTEGER NOT NULL,
                     source_frames INTEGER NOT NULL, playback_fps REAL NOT NULL,
                     playback_frames INTEGER NOT NULL, joints BLOB NOT NULL);
CREATE TABLE keyposes(id INTEGER PRIMARY KEY, motion INTEGER NOT NULL, source_frame INTEGER NOT NULL,
                      time_s REAL NOT NULL, pose BLOB NOT NULL);
CREATE TABLE points(id INTEGER PRIMARY KEY, keypose INTEGER NOT NULL, view INTEGER NOT NULL,
                    features BLOB NOT NULL);
CREATE TABLE titles(motion INTEGER PRIMARY KEY, title TEXT NOT NULL, subtitle TEXT NOT NULL);
CREATE TABLE search_index(part INTEGER PRIMARY KEY, name TEXT NOT NULL, data BLOB NOT NULL);
)sql";

// Each table's columns in kCreateTables order. The enums index both the SELECT results and
// (plus one) the INSERT parameters, so reader and writer cannot disagree on a position.
namespace meta {
inline constexpr const char* kSelect = "SELECT key, value FROM meta ORDER BY key";
inline constexpr const char* kInsert = "INSERT INTO meta(key, value) VALUES (?, ?)";
enum Column { kKey = 0, kValue };
}  // namespace meta

namespace dims {
inline constexpr const char* kSelect =
    "SELECT rank, dim, name, score FROM selected_dims ORDER BY rank";
inline constexpr const char* kInsert =
    "INSERT INTO selected_dims(rank, dim, name, score) VALUES (?, ?, ?, ?)";
enum Column { kRank = 0, kDim, kName, kScore };
}  // namespace dims

namespace motions {
inline constexpr const char* kSelect =
    "SELECT id, name, subject, trial, description, categories, source_file, source_format, "
    "source_fps, source_frame_offset, source_frames, playback_fps, playback_frames, joints "
    "FROM motions ORDER BY id";
inline constexpr const char* kInsert =
    "INSERT INTO motions(id, name, subject, trial, description, categories, source_file, "
    "source_format, source_fps, source_frame_offset, source_frames, playback_fps, "
    "playback_frames, joints) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)";
enum Column {
  kId = 0,
  kName,
  kSubject,
  kTrial,
  kDescription,
  kCategories,
  kSourceFile,
  kSourceFormat,
  kSourceFps,
  kSourceFrameOffset,
  kSourceFrames,
  kPlaybackFps,
  kPlaybackFrames,
  kJoints,
};
}  // namespace motions

namespace keyposes {
inline constexpr const char* kSelect =
    "SELECT id, motion, source_frame, time_s, pose FROM keyposes ORDER BY id";
inline constexpr const char* kInsert =
    "INSERT INTO keyposes(id, motion, source_frame, time_s, pose) VALUES (?, ?, ?, ?, ?)";
enum Column { kId = 0, kMotion, kSourceFrame, kTimeS, kPose };
}  // namespace keyposes

namespace points {
inline constexpr const char* kSelect =
    "SELECT id, keypose, view, features FROM points ORDER BY id";
inline constexpr const char* kInsert =
    "INSERT INTO points(id, keypose, view, features) VALUES (?, ?, ?, ?)";
enum Column { kId = 0, kKeypose, kView, kFeatures };
}  // namespace points

// Since format version 2: the curated title and subtitle of some motions.
namespace titles {
inline constexpr const char* kSelect = "SELECT motion, title, subtitle FROM titles ORDER BY motion";
inline constexpr const char* kInsert =
    "INSERT INTO titles(motion, title, subtitle) VALUES (?, ?, ?)";
enum Column { kMotion = 0, kTitle, kSubtitle };
}  // namespace titles

// Since format version 3: the stored search index (search_index.h), outside the content hash.
namespace search_index {
inline constexpr const char* kInsert =
    "INSERT INTO search_index(part, name, data) VALUES (?, ?, ?)";
enum Column { kPart = 0, kName, kData };
}  // namespace search_index
inline constexpr int kFirstFormatWithSearchIndex = 3;
// From version 4, selected_dims may name the joint coordinates (dims 783 to 804,
// core/descriptor/DESCRIPTOR.md "Joint coordinates"); before, only the 2GPD's 783.
inline constexpr int kFirstFormatWithJointCoordinates = 4;

// Meta keys (FORMAT.md, "meta").
namespace key {
inline constexpr const char* kFormat = "format";  // always kFormatName
inline constexpr const char* kDescriptorVersion = "descriptor_version";
inline constexpr const char* kDistanceBins = "distance_bins";
inline constexpr const char* kAngleBins = "angle_bins";
inline constexpr const char* kDirectionSectors = "direction_sectors";
inline constexpr const char* kDims = "dims";
inline constexpr const char* kSelection = "selection";
inline constexpr const char* kMaxCorrelation = "max_correlation";
inline constexpr const char* kLsK = "ls_k";
inline constexpr const char* kLsT = "ls_t";
inline constexpr const char* kLsSamples = "ls_samples";
inline constexpr const char* kLabelledPairs = "labelled_pairs";
inline constexpr const char* kKeyposeErrorM = "keypose_error_m";
inline constexpr const char* kEveryFrame = "every_frame";
inline constexpr const char* kPlaybackFps = "playback_fps";
inline constexpr const char* kBuilderVersion = "builder_version";
inline constexpr const char* kImporterVersion = "importer_version";
inline constexpr const char* kCorpusHash = "corpus_hash";
inline constexpr const char* kBuildTime = "build_time";
inline constexpr const char* kContentHash = "content_hash";
}  // namespace key
inline constexpr const char* kFormatName = "sketchmo-bundle";

// The rows the content hash covers, in hashing order: every table, every column, with only
// build_time and the hash itself left out of meta. The titles table (format version 2 on)
// comes last, so a version 1 bundle hashes as it always did.
inline constexpr const char* kContentHashQueries[] = {
    "SELECT key, value FROM meta WHERE key NOT IN ('build_time', 'content_hash') ORDER BY key",
    "SELECT * FROM selected_dims ORDER BY rank",
    "SELECT * FROM motions ORDER BY id",
    "SELECT * FROM keyposes ORDER BY id",
    "SELECT * FROM points ORDER BY id",
    "SELECT * FROM titles ORDER BY motion",
};
inline constexpr int kFirstFormatWithTitles = 2;

}  // namespace sketchmo::schema
