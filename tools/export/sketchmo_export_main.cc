// SPDX-License-Identifier: MIT
// sketchmo-export: writes a found clip as BVH (EXPORT.md beside this file).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/bundle/bundle.h"
#include "formats/file_io/file_io.h"
#include "tools/export/amc_to_bvh.h"
#include "tools/export/clip_export.h"

namespace {

namespace ex = sketchmo::exporter;

int Fail(const std::string& why) {
  std::fprintf(stderr, "sketchmo-export: %s\n", why.c_str());
  return 1;
}

// The first non-blank line of `path` ("-": standard input), bounded like a query line.
sketchmo::Result<std::string> FirstAnswerLine(const std::string& path) {
  std::ifstream file;
  if (path != "-") {
    const sketchmo::Status regular = sketchmo::file_io::CheckRegularFile(path);
    if (!regular.ok()) return sketchmo::Result<std::string>::Fail(regular.error);
    file.open(path);
    if (!file) return sketchmo::Result<std::string>::Fail(path + ": cannot open");
  }
  std::istream& in = path == "-" ? std::cin : file;
  std::string line;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos)
      return sketchmo::Result<std::string>::Ok(line);
  return sketchmo::Result<std::string>::Fail((path == "-" ? "standard input" : path) +
                                             std::string(": no answer line"));
}

}  // namespace

int main(int argc, char** argv) {
  std::string bundle_path, motion_id, answer_path, out_path, skeleton = "source", source_dir = ".";
  std::optional<double> from_s, to_s;
  std::vector<double> at_s;
  double handles = 0, handle_before = -1, handle_after = -1;
  int rank = 1;
  CLI::App app{"sketchmo-export: writes a found clip as BVH (source or stick skeleton)"};
  app.add_option("--bundle,-b", bundle_path, "posture bundle the motion ids refer to")->required();
  auto* motion_opt = app.add_option("--motion,-m", motion_id, "motion id, e.g. 49_02");
  app.add_option("--answer", answer_path,
                 "a sketchmo-query answer (first line; '-' = standard input) naming the clip")
      ->excludes(motion_opt);
  app.add_option("--rank", rank, "which entry of the answer (1 = best)")
      ->default_val(1)->check(CLI::PositiveNumber);
  app.add_option("--from", from_s, "clip start, seconds from the motion's first frame");
  app.add_option("--to", to_s, "clip end, seconds");
  app.add_option("--at", at_s, "key posture times (s): the clip spans them")->delimiter(',');
  app.add_option("--handles", handles, "seconds added before and after the clip")
      ->default_val(0.0)->check(CLI::NonNegativeNumber);
  app.add_option("--handle-before", handle_before, "seconds before (overrides --handles)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--handle-after", handle_after, "seconds after (overrides --handles)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--skeleton", skeleton, "source: the source file's own skeleton; stick: 12 joints")
      ->default_val("source")->check(CLI::IsMember({"source", "stick"}));
  app.add_option("--source-dir", source_dir,
                 "folder the bundle's source_file names are relative to (also tried: amc/, bvh/)")
      ->default_val(".");
  app.add_option("--out,-o", out_path, "BVH file to write")->required();
  CLI11_PARSE(app, argc, argv);
  if (motion_id.empty() && answer_path.empty()) return Fail("give --motion ID or --answer FILE");

  sketchmo::Bundle bundle;
  const sketchmo::Status load = sketchmo::LoadBundle(bundle_path, &bundle);
  if (!load.ok()) return Fail(load.error);

  if (!answer_path.empty()) {
    const auto line = FirstAnswerLine(answer_path);
    if (!line.ok()) return Fail(line.error);
    nlohmann::json answer = nlohmann::json::parse(*line.value, nullptr, false);
    if (answer.is_discarded()) return Fail("the answer line is not valid JSON");
    const auto found = ex::FoundInAnswer(answer, rank);
    if (!found.ok()) return Fail(found.error);
    motion_id = found.value->motion;
    if (at_s.empty() && !from_s && !to_s) at_s = found.value->times_s;
  }
  int motion = -1;
  for (std::size_t i = 0; i < bundle.motions.size(); ++i)
    if (bundle.motions[i].name == motion_id) motion = static_cast<int>(i);
  if (motion < 0) return Fail(bundle_path + ": no motion " + motion_id);
  const sketchmo::BundleMotion& m = bundle.motions[static_cast<std::size_t>(motion)];

  // The span: --from/--to, else around the key posture times, else the whole motion.
  const double duration = m.source_frames > 0 ? (m.source_frames - 1) / m.source_fps : 0;
  ex::Span span{0, duration};
  if (!at_s.empty()) {
    span = {*std::min_element(at_s.begin(), at_s.end()), *std::max_element(at_s.begin(), at_s.end())};
  }
  if (from_s) span.from_s = *from_s;
  if (to_s) span.to_s = *to_s;
  span.from_s -= handle_before >= 0 ? handle_before : handles;
  span.to_s += handle_after >= 0 ? handle_after : handles;

  std::string bvh;
  if (skeleton == "stick") {
    const auto range = ex::FramesOfSpan(span, m.playback_fps, m.playback_frames);
    if (!range.ok()) return Fail("motion " + m.name + ": " + range.error);
    bvh = ex::StickBvh(ex::PlaybackFrames(bundle, motion, *range.value), m.playback_fps);
  } else {
    const auto range = ex::FramesOfSpan(span, m.source_fps, m.source_frames);
    if (!range.ok()) return Fail("motion " + m.name + ": " + range.error);
    const auto path = ex::FindSourceFile(source_dir, m);
    if (!path.ok()) return Fail(path.error);
    const auto text = ex::ReadMotionText(*path.value);
    if (!text.ok()) return Fail(text.error);
    if (m.source_format == "amc") {
      const auto asf_path = ex::FindAsfFor(*path.value);
      if (!asf_path.ok()) return Fail(asf_path.error);
      const auto asf = ex::ReadMotionText(*asf_path.value);
      if (!asf.ok()) return Fail(asf.error);
      auto cut = ex::AmcToBvh(*asf.value, *asf_path.value, *text.value, *path.value, *range.value,
                              m.source_fps);
      if (!cut.ok()) return Fail(cut.error);
      bvh = std::move(*cut.value);
    } else {
      auto cut = ex::CutBvhText(*text.value, *path.value, m.source_frame_offset, *range.value);
      if (!cut.ok()) return Fail(cut.error);
      bvh = std::move(*cut.value);
    }
  }
  const sketchmo::Status written = sketchmo::file_io::WriteFileAtomically(out_path, bvh, sketchmo::file_io::kModeShared);
  if (!written.ok()) return Fail(written.error);
  return 0;
}
