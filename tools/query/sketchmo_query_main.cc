// SPDX-License-Identifier: MIT
// sketchmo-query: JSON Lines queries in, JSON Lines answers out (QUERY.md beside this file).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/bundle/bundle.h"
#include "core/retrieval/retrieval.h"
#include "core/sketch/sketch.h"
#include "tools/query/pose_query.h"
#include "tools/query/query_json.h"

int main(int argc, char** argv) {
  std::string bundle_path, in_path;
  sketchmo::query::Options options;
  bool json = false;
  CLI::App app{"sketchmo-query: answers JSON Lines posture and sequence queries"};
  app.add_option("--bundle,-b", bundle_path, "posture bundle")->required();
  app.add_option("--top,-k", options.top_k, "candidates per sketch and motions returned")
      ->check(CLI::Range(1, sketchmo::kMaxTopK));
  app.add_option("--in", in_path, "read queries from FILE instead of standard input");
  app.add_flag("--json", json, "JSON Lines output (always on; accepted for scripts)");
  app.add_flag("--several-per-motion", options.several_per_motion,
               "allow several candidates from one motion");
  app.add_flag("--brute-force", options.brute_force, "scan every point (reference search)");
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
  CLI11_PARSE(app, argc, argv);
  if (!example_file.empty() && (example_frames.empty() || example_frames.size() > 8)) {
    std::fprintf(stderr, "sketchmo-query: --example needs --example-frames with 1 to 8 frames\n");
    return 2;
  }
  auto reader = std::make_shared<sketchmo::query::PoseReader>(pose_files);
  options.read_pose = [reader](const nlohmann::ordered_json& pose, sketchmo::Posture2D* out,
                               std::string* error) { return reader->Read(pose, out, error); };

  sketchmo::Bundle bundle;
  const sketchmo::Status load = sketchmo::LoadBundle(bundle_path, &bundle);
  if (!load.ok()) {
    std::fprintf(stderr, "sketchmo-query: %s\n", load.error.c_str());
    return 1;
  }
  sketchmo::Engine engine;
  std::string error;
  if (!engine.Init(&bundle, &error)) {
    std::fprintf(stderr, "sketchmo-query: %s: %s\n", bundle_path.c_str(), error.c_str());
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
  std::ifstream file;
  if (!in_path.empty()) {
    file.open(in_path);
    if (!file) {
      std::fprintf(stderr, "sketchmo-query: %s: cannot open\n", in_path.c_str());
      return 1;
    }
  }
  std::istream& in = in_path.empty() ? std::cin : file;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::cout << sketchmo::query::AnswerLine(engine, line, n, options) << '\n' << std::flush;
  }
  return 0;
}
