// SPDX-License-Identifier: MIT
// sketchmo-query: JSON Lines queries in, JSON Lines answers out (QUERY.md beside this file).
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "core/bundle/bundle.h"
#include "core/retrieval/retrieval.h"
#include "core/sketch/sketch.h"
#include "formats/file_io/file_io.h"
#include "tools/query/line_reader.h"
#include "tools/query/pose_query.h"
#include "tools/query/query_json.h"

namespace {

// Opens --in for reading: a regular file only. A FIFO or a device would block or never end.
// O_NONBLOCK keeps the open itself from waiting on a FIFO swapped in after the check; fstat on
// the descriptor then re-checks what was opened. The open descriptor, or why not.
sketchmo::Result<int> OpenQueries(const std::string& path) {
  using Fd = sketchmo::Result<int>;
  if (const sketchmo::Status s = sketchmo::file_io::CheckRegularFile(path); !s.ok()) {
    return Fd::Fail(s.error);
  }
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return Fd::Fail(path + ": cannot open: " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    return Fd::Fail(path + ": not a regular file");
  }
  return Fd::Ok(fd);
}

}  // namespace

int main(int argc, char** argv) {
  std::string bundle_path, in_path;
  sketchmo::query::Options options;
  sketchmo::query::Limits& limits = options.limits;
  bool json = false;
  sketchmo::BundleLoadOptions load_options;
  CLI::App app{"sketchmo-query: answers JSON Lines posture and sequence queries"};
  app.add_option("--bundle,-b", bundle_path, "posture bundle")->required();
  app.add_option("--top,-k", options.top_k, "candidates per sketch and motions returned")
      ->check(CLI::Range(1, sketchmo::kMaxTopK))
      ->capture_default_str();
  app.add_option("--in", in_path,
                 "read queries from FILE (a regular file) instead of standard input; - is stdin");
  app.add_flag("--json", json, "JSON Lines output (always on; accepted for scripts)");
  app.add_flag("--several-per-motion", options.several_per_motion,
               "allow several candidates from one motion");
  app.add_flag("--brute-force", options.brute_force, "scan every point (reference search)");
  app.add_option("--found-slack", options.found_slack,
                 "sequences: a sketch is found within this times its 64th nearest distance")
      ->check(CLI::Range(1.0, 10.0));
  app.add_option("--complete-fine", options.complete_fine,
                 "sequences: a sketch a motion lacks is also found where its fine error is at "
                 "most this (0: off)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--scan-found", options.scan_found,
                 "sequences: a sketch is also found at the full-joint scan's N best key postures "
                 "(0: off)")
      ->check(CLI::Range(0, sketchmo::kMaxPool))
      ->capture_default_str();
  bool no_hash_check = false;
  app.add_flag("--no-hash-check", no_hash_check,
               "load without recomputing the content hash (core/bundle/FORMAT.md)");
  app.add_option("--max-line-bytes", limits.max_line_bytes,
                 "longest query line; a longer one is refused and skipped")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 40))
      ->capture_default_str();
  app.add_option("--max-depth", limits.max_depth, "deepest nesting of arrays and objects")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  app.add_option("--max-strokes", limits.max_strokes, "most strokes in one sketch")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  app.add_option("--max-points", limits.max_points,
                 "most points in one stroke (the labeller refuses more anyway)")
      ->check(CLI::Range(1, sketchmo::kMaxStrokeInputPoints))
      ->capture_default_str();
  sketchmo::query::PoseFiles pose_files;
  std::string example_file;
  std::vector<int> example_frames;
  double example_azimuth = 0, example_elevation = 0;
  app.add_option("--root", pose_files.root, "folder that \"pose\" file names are relative to")
      ->default_val(".");
  app.add_flag("--allow-outside-root", pose_files.allow_outside_root,
               "accept absolute \"pose\" files and names resolving outside --root");
  auto* example = app.add_option("--example", example_file,
                                 "answer one sequence query made of frames of this motion file "
                                 "(under --root) instead of reading queries");
  app.add_option("--example-frames", example_frames, "the frames of --example, e.g. 40,120,200")
      ->delimiter(',')->needs(example);
  app.add_option("--example-azimuth-deg", example_azimuth, "view azimuth of --example")
      ->default_val(0.0)->needs(example);
  app.add_option("--example-elevation-deg", example_elevation, "view elevation of --example")
      ->default_val(0.0)->needs(example);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // QUERY.md: 2 on bad flags (CLI11's own codes vary by kind); --help is not an error.
    return app.exit(e) == 0 ? 0 : 2;
  }
  load_options.verify_content_hash = !no_hash_check;
  if (!example_file.empty() && (example_frames.empty() || example_frames.size() > 8)) {
    std::fprintf(stderr, "sketchmo-query: --example needs --example-frames with 1 to 8 frames\n");
    return 2;
  }
  auto pose_reader = std::make_shared<sketchmo::query::PoseReader>(pose_files);
  options.read_pose = [pose_reader](const nlohmann::ordered_json& pose) {
    return pose_reader->Read(pose);
  };

  // Input first: a refused --in is reported without waiting for the bundle to load.
  int fd = STDIN_FILENO;
  if (!in_path.empty() && in_path != "-") {
    const sketchmo::Result<int> opened = OpenQueries(in_path);
    if (!opened.ok()) {
      std::fprintf(stderr, "sketchmo-query: %s\n", opened.error.c_str());
      return 1;
    }
    fd = *opened.value;
  }
  sketchmo::Bundle bundle;
  sketchmo::Engine engine;
  if (const sketchmo::Status s = sketchmo::LoadForSearch(bundle_path, load_options, &bundle, &engine);
      !s.ok()) {
    std::fprintf(stderr, "sketchmo-query: %s\n", s.error.c_str());
    return 1;
  }
  if (!example_file.empty()) {
    nlohmann::ordered_json query = {{"id", "example"}, {"sketches", nlohmann::ordered_json::array()}};
    for (int frame : example_frames)
      query["sketches"].push_back({{"pose", {{"file", example_file},
                                             {"frame", frame},
                                             {"azimuth_deg", example_azimuth},
                                             {"elevation_deg", example_elevation}}}});
    std::cout << sketchmo::query::AnswerLine(engine, query.dump(), 1, options) << '\n';
    return 0;
  }
  sketchmo::query::LineReader reader(fd, limits.max_line_bytes);
  std::string line;
  for (;;) {
    const sketchmo::query::LineReader::Got got = reader.Next(&line);
    if (got == sketchmo::query::LineReader::Got::kEnd) break;
    if (got == sketchmo::query::LineReader::Got::kError) {
      std::fprintf(stderr, "sketchmo-query: %s: read failed after line %llu: %s\n",
                   fd == STDIN_FILENO ? "standard input" : in_path.c_str(),
                   static_cast<unsigned long long>(reader.line_number()),
                   std::strerror(reader.error_number()));
      return 1;
    }
    if (got == sketchmo::query::LineReader::Got::kTooLong) {
      std::cout << sketchmo::query::AnswerOverlongLine(reader.line_number(), options) << '\n'
                << std::flush;
      continue;
    }
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::cout << sketchmo::query::AnswerLine(engine, line, reader.line_number(), options) << '\n'
              << std::flush;
  }
  if (!std::cout) {
    std::fprintf(stderr, "sketchmo-query: writing the answers failed\n");
    return 1;
  }
  return 0;
}
