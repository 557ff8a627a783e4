// SPDX-License-Identifier: MIT
// sketchmo-query: JSON Lines queries in, JSON Lines answers out (QUERY.md beside this file).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/bundle/bundle.h"
#include "core/retrieval/retrieval.h"
#include "core/sketch/sketch.h"
#include "tools/query/query_json.h"

int main(int argc, char** argv) {
  std::string bundle_path, in_path;
  sketchmo::query::Options options;
  bool json = false;
  sketchmo::BundleLoadOptions load_options;
  CLI::App app{"sketchmo-query: answers JSON Lines posture and sequence queries"};
  app.add_option("--bundle,-b", bundle_path, "posture bundle")->required();
  app.add_option("--top,-k", options.top_k, "candidates per sketch and motions returned")
      ->check(CLI::Range(1, sketchmo::kMaxTopK));
  app.add_option("--in", in_path, "read queries from FILE instead of standard input");
  app.add_flag("--json", json, "JSON Lines output (always on; accepted for scripts)");
  app.add_flag("--several-per-motion", options.several_per_motion,
               "allow several candidates from one motion");
  app.add_flag("--brute-force", options.brute_force, "scan every point (reference search)");
  bool no_hash_check = false;
  app.add_flag("--no-hash-check", no_hash_check,
               "load without recomputing the content hash (core/bundle/FORMAT.md)");
  CLI11_PARSE(app, argc, argv);
  load_options.verify_content_hash = !no_hash_check;

  sketchmo::Bundle bundle;
  const sketchmo::Status load = sketchmo::LoadBundle(bundle_path, &bundle, load_options);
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
