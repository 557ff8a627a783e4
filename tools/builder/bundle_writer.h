// SPDX-License-Identifier: MIT
// Writes a posture bundle (core/bundle/FORMAT.md, schema in core/bundle/schema.h) atomically:
// to BundleTempPath(path), then renamed. The writer takes the reader's own type, so the two
// cannot drift apart.
#pragma once

#include <string>

#include "core/bundle/bundle.h"
#include "core/result/result.h"

namespace sketchmo::builder {

// Where WriteBundle writes before the rename: PATH.tmp-PID, in the same folder (so the rename
// is atomic). A program that wants to remove it from a signal handler computes it up front.
std::string BundleTempPath(const std::string& path);

// Writes `bundle` to `path` at kBundleFormatVersion: every field the reader fills except the
// derived ones (BundleMotion::first_playback_frame / first_keypose / keypose_count, the
// fallback titles of motions without curated_title, and the meta row content_hash, which is
// computed here and also returned). `bundle.meta` must not hold content_hash. On failure the
// temporary file is removed and `path` is untouched.
Result<std::string> WriteBundle(const std::string& path, const Bundle& bundle);

}  // namespace sketchmo::builder
