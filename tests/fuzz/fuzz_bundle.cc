// SPDX-License-Identifier: MIT
// The bundle loader on mutated SQLite files, its content hash check off. A bundle the loader accepts must then be safe to
// use the way the kiosk uses it: index built, every motion's first and last playback frame and
// every key posture read, one query answered with finite distances.
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/bundle/bundle.h"
#include "core/retrieval/retrieval.h"
#include "tests/fuzz/fuzz_target.h"

namespace {

void CheckPose(const sketchmo::Pose3D& pose) {
  for (const auto& j : pose) {
    if (!std::isfinite(j.x) || !std::isfinite(j.y) || !std::isfinite(j.z)) {
      sketchmo::fuzz::Die("accepted bundle gives a non-finite joint");
    }
  }
}

// A plain standing figure (y up, body height about 170 units).
sketchmo::Posture2D Standing() {
  using namespace sketchmo;
  Posture2D p{};
  p[kPelvis] = {0, 90};
  p[kSpine] = {0, 120};
  p[kNeck] = {0, 150};
  p[kHead] = {0, 170};
  p[kLElbow] = {20, 125};
  p[kLHand] = {30, 100};
  p[kRElbow] = {-20, 125};
  p[kRHand] = {-30, 100};
  p[kLKnee] = {12, 45};
  p[kLFoot] = {14, 0};
  p[kRKnee] = {-12, 45};
  p[kRFoot] = {-14, 0};
  return p;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sketchmo;
  static const std::string path =
      "/tmp/sketchmo-fuzz-bundle-" + std::to_string(::getpid()) + ".sketchmo";
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) fuzz::Die("cannot write the temporary file");
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  Bundle bundle;
  // Without the content hash: almost every mutation would fail it, and the value checks
  // behind it (what a bundle with a recomputed hash could still hold) would go unfuzzed.
  BundleLoadOptions options;
  options.verify_content_hash = false;
  // As the kiosk opens it: without all features when the stored index fits, again in full
  // when the engine refuses that index.
  Engine engine;
  const Status loaded = LoadForSearch(path, options, &bundle, &engine);
  if (!loaded.ok()) return 0;
  for (const BundleMotion& m : bundle.motions) {
    if (m.playback_frames <= 0) fuzz::Die("accepted motion without playback frames");
    CheckPose(bundle.PlaybackFrame(m, 0));
    CheckPose(bundle.PlaybackFrame(m, m.playback_frames - 1));
  }
  for (std::size_t k = 0; k < bundle.keyposes.size(); ++k) {
    CheckPose(bundle.KeyposePose(static_cast<int>(k)));
  }
  static SketchQuery query;
  if (engine.PrepareQuery(Standing(), &query) != QueryStatus::kOk) return 0;
  std::array<Candidate, 4> found;
  const int n = engine.QueryPosture(query, QueryOptions{}, found);
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(found[i].distance)) fuzz::Die("non-finite candidate distance");
    if (found[i].motion < 0 || found[i].motion >= static_cast<int>(bundle.motions.size())) {
      fuzz::Die("candidate motion out of range");
    }
  }
  return 0;
}
