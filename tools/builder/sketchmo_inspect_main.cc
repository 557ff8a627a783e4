// SPDX-License-Identifier: MIT
// sketchmo-inspect BUNDLE: the bundle's summary, its selected dimensions, and SQLite's
// integrity check plus our content hash check. Exit 1 when any check fails.
// sketchmo-inspect --motions BUNDLE: the summary and the motion library, one line a motion.
#include <sqlite3.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>

#include "core/bundle/bundle.h"
#include "core/retrieval/retrieval.h"

int main(int argc, char** argv) {
  std::string path;
  bool motions = false;
  CLI::App app{"sketchmo-inspect: summary and checks of a posture bundle"};
  app.add_option("bundle", path, "bundle file")->required();
  app.add_flag("--motions", motions,
               "list the motions (id, seconds, key postures, source format, description) "
               "instead of the selected dimensions and the checks; the reader's own checks "
               "still apply");
  CLI11_PARSE(app, argc, argv);

  sketchmo::Bundle b;
  // The hash is checked below and reported either way, so a changed file still gets its
  // summary and the integrity check; every other check of the reader applies.
  sketchmo::BundleLoadOptions options;
  options.verify_content_hash = false;
  const sketchmo::Status load = sketchmo::LoadBundle(path, &b, options);
  if (!load.ok()) {
    std::fprintf(stderr, "sketchmo-inspect: %s\n", load.error.c_str());
    return 1;
  }
  std::printf("bundle %s (format version %d)\n", path.c_str(), b.format_version);
  for (const auto& [k, v] : b.meta) std::printf("  %-20s %s\n", k.c_str(), v.c_str());
  std::printf("motions %zu, key postures %zu, index points %zu, dims %d\n", b.motions.size(),
              b.keyposes.size(), b.point_count(), b.dims);
  // What the engine would search: the stored index after its checks, or one it builds.
  sketchmo::Engine engine;
  if (const sketchmo::Status s = engine.Init(&b); s.ok())
    std::printf("search index: %s\n", engine.index_origin().c_str());
  else
    std::printf("search index: the engine refuses the bundle: %s\n", s.error.c_str());
  if (motions) {
    // Seconds are the frames kept from the source at the source's rate (FORMAT.md).
    std::printf("%-12s %9s %12s  %-18s %s\n", "id", "seconds", "key_postures", "format",
                "description");
    for (const sketchmo::BundleMotion& m : b.motions) {
      std::printf("%-12s %9.2f %12d  %-18s %s\n", m.name.c_str(), m.source_frames / m.source_fps,
                  m.keypose_count, m.source_format.c_str(),
                  m.description.empty() ? "-" : m.description.c_str());
    }
    return 0;
  }
  std::printf("motion titles (* curated, otherwise from the description):\n");
  for (const auto& m : b.motions)
    std::printf("  %-8s %c %s / %s\n", m.name.c_str(), m.curated_title ? '*' : ' ',
                m.title.c_str(), m.subtitle.c_str());
  std::printf("selected dimensions (rank, dim, name, Laplacian Score):\n");
  for (int i = 0; i < b.dims; ++i) {
    // The joint coordinates, and constant dims of a 783 build, have no score.
    char score[32] = "not scored";
    if (!std::isnan(b.selected_scores[i]))
      std::snprintf(score, sizeof score, "%.6g", b.selected_scores[i]);
    std::printf("  %3d %4d %-44s %s\n", i, b.selected_dims[i], b.selected_names[i].c_str(), score);
  }

  sqlite3* db = nullptr;
  int failures = 0;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_stmt* st = nullptr;
    sqlite3_prepare_v2(db, "PRAGMA integrity_check", -1, &st, nullptr);
    while (sqlite3_step(st) == SQLITE_ROW) {
      const char* row = reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
      std::printf("integrity_check: %s\n", row);
      failures += std::string(row) != "ok";
    }
    sqlite3_finalize(st);
    // A table that cannot be read gives no hash, and so a mismatch.
    const std::string hash = sketchmo::ComputeBundleContentHash(db).value.value_or("");
    const std::string* stored = b.Meta("content_hash");
    const bool match = stored && *stored == hash;
    std::printf("content_hash: %s (%s)\n", hash.c_str(), match ? "matches" : "MISMATCH");
    failures += !match;
  } else {
    ++failures;
  }
  sqlite3_close(db);
  return failures ? 1 : 0;
}
