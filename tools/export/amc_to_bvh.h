// SPDX-License-Identifier: MIT
// An ASF/AMC clip written as BVH on the ASF's own skeleton (EXPORT.md, "ASF/AMC sources"): one
// BVH joint per ASF bone, named as the bone, so tools/mocap reads it back as `bvh-asfnames`.
#pragma once

#include <string>
#include <string_view>

#include "core/result/result.h"
#include "tools/export/clip_export.h"

namespace sketchmo::exporter {

// The ASF for an AMC path, found as the importer finds it (mocap::FindAsfForAmc,
// tools/mocap/FORMATS.md "Files and names").
Result<std::string> FindAsfFor(const std::string& amc_path);

// AMC frames range.first .. range.last (0-based, file order) on the ASF's skeleton, at `fps`.
Result<std::string> AmcToBvh(std::string_view asf_text, const std::string& asf_name,
                             std::string_view amc_text, const std::string& amc_name,
                             const FrameRange& range, double fps);

}  // namespace sketchmo::exporter
