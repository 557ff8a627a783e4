// SPDX-License-Identifier: MIT
// sketchmo-query's line protocol: any bytes as one query line. The answer is always one line of
// valid JSON (UTF-8) with "ok", whatever the line holds. The engine is the builder's test
// bundle (SKETCHMO_FUZZ_BUNDLE overrides the path).
#include <cstdlib>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "core/bundle/bundle.h"
#include "core/retrieval/retrieval.h"
#include "tests/fuzz/fuzz_target.h"
#include "tools/query/query_json.h"

namespace {

struct Loaded {
  sketchmo::Bundle bundle;
  sketchmo::Engine engine;
};

Loaded* Load() {
  const char* env = std::getenv("SKETCHMO_FUZZ_BUNDLE");
  const std::string path = env ? env : SKETCHMO_FUZZ_DEFAULT_BUNDLE;
  auto loaded = std::make_unique<Loaded>();
  const sketchmo::Status s = sketchmo::LoadBundle(path, &loaded->bundle);
  if (!s.ok()) {
    std::fprintf(stderr, "fuzz_query_line: %s\n", s.error.c_str());
    sketchmo::fuzz::Die("no bundle (build the test bundle or set SKETCHMO_FUZZ_BUNDLE)");
  }
  if (!loaded->engine.Init(&loaded->bundle).ok()) sketchmo::fuzz::Die("engine init failed");
  return loaded.release();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Loaded* loaded = Load();
  const std::string line(reinterpret_cast<const char*>(data), size);
  const std::string answer =
      sketchmo::query::AnswerLine(loaded->engine, line, 1, sketchmo::query::Options{});
  if (answer.find('\n') != std::string::npos) sketchmo::fuzz::Die("answer spans lines");
  // Strict parse: throws on invalid UTF-8 as well as on bad JSON.
  const nlohmann::json parsed = nlohmann::json::parse(answer, nullptr, false);
  if (parsed.is_discarded() || !parsed.is_object() || !parsed.contains("ok")) {
    sketchmo::fuzz::Die("answer is not a JSON object with ok");
  }
  return 0;
}
