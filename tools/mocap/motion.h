// SPDX-License-Identifier: MIT
// Motion-capture importers (offline code): CMU ASF/AMC and the BVH conversions of CMU, read into
// per-frame positions of the 12 joints of core/skeleton (metres, Y up). What each format and
// naming convention accepts, the joint mapping tables, units, the frame-rate rule, the T-pose
// rule and bad frames are specified in FORMATS.md beside this file.
//
// Nothing here throws on bad input: every failure comes back as an ImportError saying which
// file, which line (0 when not tied to one) and what.
#pragma once

#include <cstdint>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "core/result/result.h"
#include "core/skeleton/pose.h"

namespace sketchmo::mocap {

// Bump when the meaning of RawMotion's fields or the joint mapping changes; bundles record it.
inline constexpr int kImporterVersion = 1;

struct ImportError {
  std::string file;
  int line = 0;  // 1-based; 0 when the error is not tied to a line
  std::string what;
  // "file:line: what".
  std::string ToString() const;
};

struct RawMotion {
  // From the file name (MotionNameOf): "49_02" for a CMU trial, else the file's stem ("walk").
  std::string id;
  int subject = -1;  // the CMU subject and trial numbers; -1 when the name is not a CMU trial
  int trial = -1;
  std::string source_file;  // the path as given
  // "amc", "bvh-motionbuilder", "bvh-3dsmax", "bvh-daz", "bvh-asfnames".
  std::string format;
  double fps = 0;  // the rate used: the index's (fps_hint) when known, else the file's, else 120
  double file_fps = 0;          // the rate the file itself states (BVH Frame Time); 0 if none
  int source_frame_offset = 0;  // index in the file's frame list of frames[0] (1: T-pose dropped)
  std::vector<sketchmo::Pose3D> frames;  // the 12 joints per frame, metres, Y up
  std::vector<bool> bad_frame;           // same size as frames: true for frames to skip
  int BadFrameCount() const;
};


// Resource limits per file (FORMATS.md "Limits"). A file past one is refused, naming the file,
// the line and the limit; the defaults are far above anything in CMU's data (the shipped files
// reach 3.5 MB of text, 43 joints, 96 channels, 1.4 kB lines, chains 10 joints deep) so that
// only broken or hostile files reach them. sketchmo-build has a flag for each.
struct ImportLimits {
  std::uint64_t max_file_bytes = 256ull << 20;      // a file as stored (compressed for .gz)
  std::uint64_t max_inflated_bytes = 512ull << 20;  // a .gz file's text after inflation
  std::uint64_t max_line_bytes = 1u << 20;          // one line of text
  int max_joints = 1000;                            // ASF bones or BVH joints (End Sites excluded)
  int max_depth = 128;                              // joints from the root to the deepest leaf
  int max_channels = 6000;                          // values per frame (BVH channels, AMC dofs)
  int max_frames = 1000000;                         // frames in one file
};

// Value rules that are not resource limits (FORMATS.md "Values"): every number in a motion or
// skeleton file is finite with |v| <= kMaxAbsValue (file units or degrees); a BVH Frame Time and
// an index frame rate lie in these ranges; every imported joint is within kMaxJointMetres of
// the origin on each axis.
inline constexpr double kMaxAbsValue = 1e6;
inline constexpr double kMinFrameTime = 1e-4;  // seconds: 10,000 frames per second
inline constexpr double kMaxFrameTime = 1.0;   // seconds: one frame per second
inline constexpr double kMinFps = 1.0, kMaxFps = 10000.0;
inline constexpr double kMaxJointMetres = 1e4;

// Options beyond the frame rate. The defaults are what the product uses.
struct ImportOptions {
  double fps_hint = 0;  // the CMU index's frame rate; 0 = unknown
  // ASF bones treated as length zero during forward kinematics (AMC only). Used to compare an
  // AMC with the cgspeed BVH conversions, which leave out CMU's "thorax".
  std::vector<std::string> zero_length_bones;
  // Keep every frame of the file even where FORMATS.md says a T-pose frame is dropped.
  bool keep_tpose_frame = false;
  ImportLimits limits;
};

// A motion's id and CMU numbers from its file's path (FORMATS.md "Files and names"): a stem
// SUBJECT_TRIAL of two whole numbers (02_01, 131_4) is a CMU trial, id "SS_TT" with at least two
// digits each ("131_04"); any other stem is the id as it stands (walk.bvh.gz -> "walk"), with
// subject and trial -1. Whether such an id may go into a bundle is the bundle's rule
// (MotionNameProblem, core/bundle/FORMAT.md).
struct MotionName {
  std::string id;
  int subject = -1, trial = -1;
  bool cmu() const { return subject >= 0; }
};
MotionName MotionNameOf(const std::string& path);

// The skeleton file an AMC uses (FORMATS.md "Files and names"): for a CMU trial name
// <dir>/SS.asf, <dir>/SS.asf.gz, <dir>/../asf/SS.asf, <dir>/../asf/SS.asf.gz; for any other
// name <dir>/STEM.asf(.gz), else the one ASF in <dir>. Fails ("file:0: what") when there is
// none.
Result<std::string> FindAsfForAmc(const std::string& amc_path);

// Reads one file by extension: .amc (needs a skeleton, FindAsfForAmc), .bvh; each also as .gz
// read through zlib.
// fps_hint: the frame rate from the CMU index (0 = unknown: the file's own, else 120).
// Fails with ImportError::ToString() ("file:line: what").
Result<RawMotion> ImportMotionFile(const std::string& path, double fps_hint);
Result<RawMotion> ImportMotionFile(const std::string& path, const ImportOptions& options);

// A motion index: description and frame rate per motion id, read from CMU's index.csv or from
// a sketchmo index keyed by motion id (MOTION_INDEX.md beside this file).
struct IndexEntry {
  std::string motion;         // the motion id it describes: "02_01", "walk"
  int subject = -1, trial = -1;  // CMU's numbers (CMU index rows); -1 in a sketchmo index
  std::string description;
  double fps = 0;  // 0 = unknown
};
struct MotionIndex {
  std::vector<IndexEntry> entries;
  // nullptr when the index does not list the motion (the first row wins in a CMU index, which
  // may repeat one). Pointers stay valid until the index is loaded again.
  const IndexEntry* Find(const std::string& motion_id) const;
  const IndexEntry* Find(int subject, int trial) const;
};
// A sketchmo index begins with the line "# sketchmo-index 1"; this reader reads version 1.
inline constexpr std::string_view kSketchmoIndexMagic = "# sketchmo-index";
inline constexpr int kSketchmoIndexVersion = 1;
inline constexpr std::size_t kMaxIndexDescriptionBytes = 256;  // in a sketchmo index
// Reads either format (plain or .gz), told apart by the first line (MOTION_INDEX.md). Fails
// with ImportError::ToString() ("file:line: what") on a malformed row.
Result<MotionIndex> LoadMotionIndex(const std::string& path);

}  // namespace sketchmo::mocap
