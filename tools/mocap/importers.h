// SPDX-License-Identifier: MIT
// Internal to sketchmo_mocap: the per-format parsers behind ImportMotionFile. Each fills the
// format-specific fields of *out (format, file_fps, source_frame_offset, frames, bad_frame);
// ImportMotionFile fills the rest.
#pragma once

#include <string>
#include <string_view>

#include "tools/mocap/motion.h"

namespace sketchmo::mocap::detail {

// Metres per ASF length unit when the ASF says `:units length L`: CMU's values are in
// inches times 1/L (CMU FAQ: 0.45 gives (1/0.45) * 2.54 / 100 = 0.056444 m).
constexpr double AsfMetresPerUnit(double length_unit) { return 0.0254 / length_unit; }

// Refuses a computed pose with a joint that is not finite or lies farther than kMaxJointMetres
// from the origin on an axis: "frame F: joint NAME ...", at `line` of `path`.
bool CheckPose(const std::string& path, int line, int frame, const Pose3D& pose,
               ImportError* error);

bool ImportAmc(const std::string& amc_path, std::string_view amc_text, const std::string& asf_path,
               std::string_view asf_text, const ImportOptions& options, RawMotion* out,
               ImportError* error);

bool ImportBvh(const std::string& path, std::string_view text, const ImportOptions& options,
               RawMotion* out, ImportError* error);

}  // namespace sketchmo::mocap::detail
