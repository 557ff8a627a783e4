// SPDX-License-Identifier: MIT
#include "tools/query/pose_query.h"

#include <cmath>
#include <filesystem>
#include <system_error>

#include "core/projection/projection.h"
#include "formats/file_io/file_io.h"

namespace sketchmo::query {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

// True when `path` is `root` or lies inside it (both already canonical).
bool Inside(const fs::path& path, const fs::path& root) {
  auto p = path.begin();
  for (auto r = root.begin(); r != root.end(); ++r, ++p)
    if (p == path.end() || *p != *r) return false;
  return true;
}

// The angle `key` of `pose` in degrees, 0 when not given.
Result<double> ReadAngle(const nlohmann::ordered_json& pose, const char* key) {
  if (!pose.contains(key)) return Result<double>::Ok(0);
  const nlohmann::ordered_json& v = pose[key];
  if (!v.is_number() || !std::isfinite(v.get<double>())) {
    return Result<double>::Fail(std::string("pose: \"") + key +
                                "\" must be a finite number of degrees");
  }
  return Result<double>::Ok(v.get<double>());
}

}  // namespace

Result<std::string> ResolveExampleFile(const std::string& file, const PoseFiles& files) {
  using R = Result<std::string>;
  if (file.empty()) return R::Fail("pose: \"file\" is empty");
  std::error_code ec;
  const fs::path root = fs::canonical(files.root, ec);
  if (ec) return R::Fail("--root " + files.root + ": " + ec.message());
  const fs::path given(file);
  if (given.is_absolute() && !files.allow_outside_root)
    return R::Fail(file + ": absolute paths are refused (names are relative to --root; "
                          "--allow-outside-root allows them)");
  const fs::path resolved = fs::weakly_canonical(given.is_absolute() ? given : root / given, ec);
  if (ec) return R::Fail(file + ": " + ec.message());
  if (!files.allow_outside_root && !Inside(resolved, root))
    return R::Fail(file + ": resolves outside --root (refused; --allow-outside-root allows it)");
  const Status regular = file_io::CheckRegularFile(resolved.string());
  if (!regular.ok()) return R::Fail(regular.error);
  return R::Ok(resolved.string());
}

Result<Posture2D> PoseReader::Read(const nlohmann::ordered_json& pose) {
  using R = Result<Posture2D>;
  if (!pose.is_object() || !pose.contains("file") || !pose["file"].is_string()) {
    return R::Fail("pose: needs \"file\" (a motion file under --root) and \"frame\"");
  }
  if (!pose.contains("frame") || !pose["frame"].is_number_integer()) {
    return R::Fail("pose: \"frame\" must be an integer (the file's frame index, from 0)");
  }
  for (const auto& [key, value] : pose.items()) {
    if (key != "file" && key != "frame" && key != "azimuth_deg" && key != "elevation_deg") {
      return R::Fail("pose: unknown field \"" + key + "\"");
    }
  }
  const Result<double> azimuth_deg = ReadAngle(pose, "azimuth_deg");
  if (!azimuth_deg.ok()) return R::Fail(azimuth_deg.error);
  const Result<double> elevation_deg = ReadAngle(pose, "elevation_deg");
  if (!elevation_deg.ok()) return R::Fail(elevation_deg.error);
  const double azimuth = *azimuth_deg.value, elevation = *elevation_deg.value;
  const std::string file = pose["file"].get<std::string>();
  const Result<std::string> path = ResolveExampleFile(file, files_);
  if (!path.ok()) {
    return R::Fail("pose: " + path.error);
  }
  if (*path.value != cached_path_) {
    Result<mocap::RawMotion> motion = mocap::ImportMotionFile(*path.value, 0.0);
    if (!motion.ok()) {
      return R::Fail("pose: " + motion.error);
    }
    cached_ = std::move(*motion.value);
    cached_path_ = *path.value;
  }
  const long long frame = pose["frame"].get<long long>();
  const long long first = cached_.source_frame_offset;
  const long long last = first + static_cast<long long>(cached_.frames.size()) - 1;
  if (frame < first || frame > last) {
    return R::Fail("pose: " + file + ": frame " + std::to_string(frame) + " is out of range (" +
                   (first > 0 ? "frame 0 is the file's added reference pose; " : "") + "frames " +
                   std::to_string(first) + " to " + std::to_string(last) + ")");
  }
  const std::size_t i = static_cast<std::size_t>(frame - first);
  if (cached_.bad_frame[i]) {
    return R::Fail("pose: " + file + ": frame " + std::to_string(frame) +
                   " is a capture dropout (root at 0 0 0), not a posture");
  }
  return R::Ok(elevation == 0
                   ? ProjectPose(cached_.frames[i], azimuth * kPi / 180)
                   : ProjectPose(cached_.frames[i], azimuth * kPi / 180, elevation * kPi / 180));
}

}  // namespace sketchmo::query
