// SPDX-License-Identifier: MIT
// The stored search index (core/bundle/FORMAT.md "Search index") on the test bundle: the
// engine searches it without rebuilding and answers exactly as with an index built at open,
// and a stored index that is stale, truncated, damaged, from another version or forged with a
// valid checksum is never trusted: the engine builds its own and says why.
#include <sqlite3.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "core/bundle/bundle.h"
#include "core/bundle/schema.h"
#include "core/projection/projection.h"
#include "core/retrieval/retrieval.h"
#include "tests/support/result_assert.h"

namespace fs = std::filesystem;

namespace sketchmo {
namespace {

class StoredSearchIndex : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("sketchmo_search_index_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A copy of the test bundle (or of `source`) with `sql` run on it.
  std::string Changed(const std::string& sql, const char* source = SKETCHMO_TEST_BUNDLE) {
    const std::string copy = (dir_ / "b").string() + std::to_string(copies_++) + ".sketchmo";
    fs::copy_file(source, copy, fs::copy_options::overwrite_existing);
    sqlite3* db = nullptr;
    EXPECT_EQ(sqlite3_open(copy.c_str(), &db), SQLITE_OK);
    char* msg = nullptr;
    EXPECT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &msg), SQLITE_OK)
        << sql << ": " << (msg ? msg : "");
    sqlite3_free(msg);
    sqlite3_close(db);
    return copy;
  }

  // A copy of the test bundle whose stored index is `search`, with a valid header and checksum.
  std::string WithStoredSearch(const StoredSearch& search, const std::string& content_hash) {
    const std::string copy = Changed("DELETE FROM search_index");
    sqlite3* db = nullptr;
    EXPECT_EQ(sqlite3_open(copy.c_str(), &db), SQLITE_OK);
    sqlite3_stmt* st = nullptr;
    EXPECT_EQ(sqlite3_prepare_v2(db, schema::search_index::kInsert, -1, &st, nullptr), SQLITE_OK);
    const std::vector<SearchIndexPart> parts = EncodeSearchIndex(search, content_hash);
    for (std::size_t i = 0; i < parts.size(); ++i) {
      sqlite3_bind_int64(st, 1, static_cast<sqlite3_int64>(i));
      sqlite3_bind_text(st, 2, parts[i].name.c_str(), -1, SQLITE_TRANSIENT);
      const void* data = parts[i].data.empty() ? "" : static_cast<const void*>(parts[i].data.data());
      sqlite3_bind_blob(st, 3, data, static_cast<int>(parts[i].data.size()), SQLITE_TRANSIENT);
      EXPECT_EQ(sqlite3_step(st), SQLITE_DONE);
      sqlite3_reset(st);
    }
    sqlite3_finalize(st);
    sqlite3_close(db);
    return copy;
  }

  static Bundle Load(const std::string& path) {
    Bundle b;
    const Status r = LoadBundle(path, &b);
    EXPECT_TRUE(r.ok()) << r.error;
    return b;
  }

  // The engine's index origin on the bundle at `path` (which must load).
  static std::string Origin(const std::string& path) {
    const Bundle b = Load(path);
    Engine e;
    EXPECT_TRUE(IsOk(e.Init(&b)));
    return e.index_origin();
  }

  static const Bundle& Test() {
    static const Bundle* b = new Bundle(Load(SKETCHMO_TEST_BUNDLE));
    return *b;
  }

  fs::path dir_;
  int copies_ = 0;
};

TEST_F(StoredSearchIndex, TheBuilderStoresItAndTheEngineSearchesItAsBuilt) {
  const Bundle& stored = Test();
  ASSERT_TRUE(stored.search) << stored.search_problem;
  EXPECT_EQ(stored.search_problem, "");
  Bundle plain = stored;  // the same bundle without its stored index
  plain.search = nullptr;
  Engine from_store, from_points;
  ASSERT_TRUE(IsOk(from_store.Init(&stored)));
  ASSERT_TRUE(IsOk(from_points.Init(&plain)));
  EXPECT_EQ(from_store.index_origin(), "stored");
  EXPECT_EQ(from_points.index_origin(), "built");
  // The stored image is the one Init builds, value for value.
  const std::shared_ptr<const StoredSearch> exported_a = from_store.ExportSearch();
  const std::shared_ptr<const StoredSearch> exported_b = from_points.ExportSearch();
  const StoredSearch& a = *exported_a;  // (the shared pointers keep them alive)
  const StoredSearch& b = *exported_b;
  EXPECT_EQ(a.mean, b.mean);
  EXPECT_EQ(a.basis, b.basis);
  EXPECT_EQ(a.index->order, b.index->order);
  EXPECT_EQ(a.index->rows, b.index->rows);
  for (int t = 0; t < 3; ++t) EXPECT_EQ(a.index->tiers[t], b.index->tiers[t]) << t;
  EXPECT_EQ(a.index->boxes, b.index->boxes);
  EXPECT_EQ(a.index->low, b.index->low);
  EXPECT_EQ(a.index->step, b.index->step);
  // And answers the same, bitwise, in both rankings, and as the brute force does.
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(stored.keyposes.size()) - 1);
  std::uniform_real_distribution<double> azimuth(0, 6.283185307179586), jitter(-0.03, 0.03);
  for (int trial = 0; trial < 300; ++trial) {
    Posture2D sketch = ProjectPose(stored.KeyposePose(pick(rng)), azimuth(rng));
    for (auto& p : sketch) p = {p.x + jitter(rng), p.y + jitter(rng)};
    SketchQuery q1, q2;
    ASSERT_EQ(from_store.PrepareQuery(sketch, &q1), QueryStatus::kOk);
    ASSERT_EQ(from_points.PrepareQuery(sketch, &q2), QueryStatus::kOk);
    using Method = QueryOptions::RankMethod;
    for (const Method method : {Method::kDescriptor, Method::kReranked}) {
      QueryOptions o;
      o.method = method;
      Candidate c1[4], c2[4], c3[4];
      const int n1 = from_store.QueryPosture(q1, o, c1);
      const int n2 = from_points.QueryPosture(q2, o, c2);
      o.brute_force = true;
      const int n3 = from_store.QueryPosture(q1, o, c3);
      ASSERT_EQ(n1, n2);
      ASSERT_EQ(n1, n3);
      for (int i = 0; i < n1; ++i) {
        EXPECT_EQ(c1[i].point, c2[i].point);
        EXPECT_EQ(c1[i].labelling, c2[i].labelling);
        EXPECT_EQ(c1[i].distance, c2[i].distance);
        EXPECT_EQ(c1[i].fine, c2[i].fine);
        EXPECT_EQ(c1[i].point, c3[i].point);
        EXPECT_EQ(c1[i].distance, c3[i].distance);
      }
    }
  }
}

TEST_F(StoredSearchIndex, AStaleIndexIsRebuilt) {
  // Another bundle's index (here: the CMU-layout fixture's) copied in: made for other tables.
  const std::string copy = Changed(
      "ATTACH '" + std::string(SKETCHMO_CMU_LAYOUT_BUNDLE) + "' AS other;"
      "DELETE FROM search_index; INSERT INTO search_index SELECT * FROM other.search_index;");
  const Bundle b = Load(copy);
  EXPECT_EQ(b.search, nullptr);
  EXPECT_NE(b.search_problem.find("(stale)"), std::string::npos) << b.search_problem;
  EXPECT_NE(b.search_problem.find(copy), std::string::npos) << b.search_problem;
  const std::string origin = Origin(copy);
  EXPECT_EQ(origin.rfind("built: ", 0), 0u) << origin;
  EXPECT_NE(origin.find("(stale)"), std::string::npos) << origin;
}

TEST_F(StoredSearchIndex, ATruncatedDamagedOrOtherVersionIndexIsRebuilt) {
  const struct {
    const char* sql;
    const char* why;
  } cases[] = {
      {"UPDATE search_index SET data = substr(data, 1, length(data) - 4) WHERE name = 'rows'",
       "(damaged)"},
      {"UPDATE search_index SET data = substr(data, 1, length(data) - 3) WHERE name = 'order'",
       "partial value"},
      {"DELETE FROM search_index WHERE name = 'boxes'", "missing or out of order"},
      {"UPDATE search_index SET name = 'rows' WHERE name = 'order'", "missing or out of order"},
      {"UPDATE search_index SET data = CAST(replace(CAST(data AS TEXT), 'index 1', 'index 2') AS BLOB)"
       " WHERE part = 0",
       "version 2, this sketchmo reads version 1"},
      {"UPDATE search_index SET data = CAST(replace(CAST(data AS TEXT), 'checksum', 'cheksum') AS BLOB)"
       " WHERE part = 0",
       "header is damaged"},
      // A terminal escape in the hash it names: never quoted to the journal.
      {"UPDATE search_index SET data = CAST(replace(CAST(data AS TEXT), 'content_hash ',"
       " 'content_hash ' || char(27)) AS BLOB) WHERE part = 0",
       "header is damaged"},
      // One byte of a row changed, the checksum not.
      {"UPDATE search_index SET data = CAST(substr(data, 1, 100) || x'7f' || substr(data, 102) AS"
       " BLOB) WHERE name = 'rows'",
       "(damaged)"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.sql);
    const std::string copy = Changed(c.sql);
    const Bundle b = Load(copy);
    EXPECT_EQ(b.search, nullptr);
    EXPECT_NE(b.search_problem.find(c.why), std::string::npos) << b.search_problem;
    EXPECT_EQ(Origin(copy), "built: " + b.search_problem);
  }
}

TEST_F(StoredSearchIndex, AForgedIndexWithAValidChecksumIsRefusedByTheEngine) {
  const Bundle& t = Test();
  ASSERT_TRUE(t.search);
  const std::string hash = *t.Meta(schema::key::kContentHash);
  const std::size_t n = t.point_count();
  const auto forged = [&](auto change) {
    StoredSearch s = *t.search;
    auto image = std::make_shared<IndexImage>(*s.index);
    change(*image, s);
    s.index = image;
    return WithStoredSearch(s, hash);
  };
  // Each reads as sound (sizes, checksum, binding): only the engine's checks find it.
  const struct {
    std::string path;
    const char* why;
  } cases[] = {
      {forged([](IndexImage& im, StoredSearch&) { im.order[1] = im.order[0]; }), "not a permutation"},
      {forged([](IndexImage& im, StoredSearch&) { im.rows[7] = std::nanf(""); }), "not finite"},
      {forged([](IndexImage& im, StoredSearch&) { im.tiers[0][3] |= 1; }), "not a code"},
      {forged([](IndexImage& im, StoredSearch&) { im.boxes[0] -= 1; }), "is not its rows' box"},
      // A code changed to another valid code, in a sampled row (row 0).
      {forged([](IndexImage& im, StoredSearch&) { im.tiers[0][0] ^= 2; }), "codes are not its values'"},
      // Two rows traded (both sampled points), codes and boxes left as they are.
      {forged([n](IndexImage& im, StoredSearch&) {
         const std::size_t stride = n / 64;
         std::size_t ra = 0, rb = 0;
         for (std::size_t i = 0; i < n; ++i) {
           if (im.order[i] == 0) ra = i;
           if (im.order[i] == stride) rb = i;
         }
         std::swap(im.order[ra], im.order[rb]);
       }),
       "is not the bundle's point"},
      {forged([](IndexImage&, StoredSearch& s) { s.mean[0] += 0.25f; }), "is not the bundle's point"},
      {forged([](IndexImage&, StoredSearch& s) { s.basis.back() = 1; }), "zero-padded"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.why);
    const Bundle b = Load(c.path);
    ASSERT_TRUE(b.search) << b.search_problem;  // the reader cannot tell
    Engine e;
    ASSERT_TRUE(IsOk(e.Init(&b)));
    EXPECT_EQ(e.index_origin().rfind("built: stored search index: ", 0), 0u) << e.index_origin();
    EXPECT_NE(e.index_origin().find(c.why), std::string::npos) << e.index_origin();
  }
}

TEST_F(StoredSearchIndex, BundlesWithoutOneAreSearchedAsBefore) {
  // Built with --no-search-index: an empty table.
  const std::string none = Changed("DELETE FROM search_index");
  EXPECT_EQ(Load(none).search_problem, "");
  EXPECT_EQ(Origin(none), "built");
  // A format 2 bundle: no table at all, and its content hash FNV-1a's (FORMAT.md), over the
  // same bytes: another value. (2GPD dims only: joint coordinates came with format 4.)
  const std::string v2 =
      Changed("DROP TABLE search_index; PRAGMA user_version=2;", SKETCHMO_PAPER_TEST_BUNDLE);
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(v2.c_str(), &db), SQLITE_OK);
    const Result<std::string> hashed = ComputeBundleContentHash(db);
    ASSERT_TRUE(hashed.ok()) << hashed.error;
    const std::string& fnv = *hashed.value;
    EXPECT_NE(fnv, *Load(SKETCHMO_PAPER_TEST_BUNDLE).Meta(schema::key::kContentHash));
    const std::string sql = "UPDATE meta SET value='" + fnv + "' WHERE key='content_hash'";
    ASSERT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(db);
  }
  const Bundle b = Load(v2);
  EXPECT_EQ(b.format_version, 2);
  EXPECT_EQ(b.search, nullptr);
  EXPECT_EQ(Origin(v2), "built");
  // A format 3 bundle that lost the table: rebuilt, and said.
  const std::string lost = Changed("DROP TABLE search_index");
  EXPECT_NE(Load(lost).search_problem.find("no such table"), std::string::npos);
}

// The kiosk's load (BundleLoadOptions::all_features false): with a stored index the reader
// accepts, only the spot-check points' features are kept, and the engine answers as on the
// bundle loaded in full.
TEST_F(StoredSearchIndex, ALoadWithoutAllFeaturesKeepsTheSpotChecksAndAnswersTheSame) {
  const Bundle& full = Test();
  Bundle lean;
  ASSERT_TRUE(IsOk(LoadBundle(SKETCHMO_TEST_BUNDLE, &lean, {.all_features = false})));
  ASSERT_TRUE(lean.search);
  EXPECT_FALSE(lean.all_features);
  const std::size_t n = full.point_count(), d = static_cast<std::size_t>(full.dims);
  ASSERT_EQ(lean.point_count(), n);
  const std::size_t stride = SpotCheckStride(n);
  ASSERT_GT(stride, 1u);  // else the test bundle keeps every row and tests nothing
  EXPECT_EQ(lean.features.size(), (n + stride - 1) / stride * d);
  for (std::size_t p = 0; p < n; ++p) {
    const float* row = lean.PointFeatures(p);
    if (p % stride != 0) {
      EXPECT_EQ(row, nullptr) << p;
      continue;
    }
    ASSERT_NE(row, nullptr) << p;
    EXPECT_EQ(std::vector<float>(row, row + d),
              std::vector<float>(&full.features[p * d], &full.features[(p + 1) * d]))
        << p;
  }
  EXPECT_EQ(full.PointFeatures(n), nullptr);
  // Everything else as loaded in full.
  EXPECT_EQ(lean.playback, full.playback);
  EXPECT_EQ(lean.point_keypose, full.point_keypose);
  EXPECT_EQ(lean.point_view, full.point_view);
  Engine e_lean, e_full;
  ASSERT_TRUE(IsOk(e_lean.Init(&lean)));
  ASSERT_TRUE(IsOk(e_full.Init(&full)));
  EXPECT_EQ(e_lean.index_origin(), "stored");
  std::mt19937 rng(9);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(full.keyposes.size()) - 1);
  std::uniform_real_distribution<double> azimuth(0, 6.283185307179586);
  for (int trial = 0; trial < 100; ++trial) {
    const Posture2D sketch = ProjectPose(full.KeyposePose(pick(rng)), azimuth(rng));
    SketchQuery q1, q2;
    ASSERT_EQ(e_lean.PrepareQuery(sketch, &q1), QueryStatus::kOk);
    ASSERT_EQ(e_full.PrepareQuery(sketch, &q2), QueryStatus::kOk);
    Candidate c1[4], c2[4];
    const int n1 = e_lean.QueryPosture(q1, {}, c1), n2 = e_full.QueryPosture(q2, {}, c2);
    ASSERT_EQ(n1, n2);
    for (int i = 0; i < n1; ++i) {
      EXPECT_EQ(c1[i].point, c2[i].point);
      EXPECT_EQ(c1[i].fine, c2[i].fine);
    }
  }
  // A k-d tree is built from the features, which this bundle does not hold: refused, saying so.
  Engine tree;
  const Status refused = tree.Init(&lean, {.tree = true});
  EXPECT_FALSE(refused.ok());
  EXPECT_NE(refused.error.find("without its points' features"), std::string::npos) << refused.error;
}

TEST_F(StoredSearchIndex, ALoadWithoutAllFeaturesStillChecksAndHashesEveryRow) {
  // A feature value out of range, and one changed within range, in rows that are not kept.
  const std::size_t stride = SpotCheckStride(Test().point_count());
  const std::string id = std::to_string(stride + 1);
  const std::string nan_row = Changed(
      "UPDATE points SET features = x'0000c07f' || substr(features, 5) WHERE id = " + id);
  Bundle b;
  Status r = LoadBundle(nan_row, &b, {.all_features = false});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error.find("points id " + id + ": features[0]"), std::string::npos) << r.error;
  const std::string changed = Changed(
      "UPDATE points SET features = x'0000003f' || substr(features, 5) WHERE id = " + id);
  r = LoadBundle(changed, &b, {.all_features = false});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error.find("differs from meta.content_hash"), std::string::npos) << r.error;
}

// LoadForSearch, the kiosk's open: lean when the stored index fits, read again in full when the
// engine refuses it, and in full from the start when the reader does.
TEST_F(StoredSearchIndex, LoadForSearchReadsTheBundleAgainWhenTheEngineRefusesTheIndex) {
  Bundle b;
  Engine e;
  ASSERT_TRUE(IsOk(LoadForSearch(SKETCHMO_TEST_BUNDLE, {}, &b, &e)));
  EXPECT_FALSE(b.all_features);
  EXPECT_EQ(e.index_origin(), "stored");

  const Bundle& t = Test();
  StoredSearch s = *t.search;
  auto image = std::make_shared<IndexImage>(*s.index);
  image->order[1] = image->order[0];  // passes the reader, not the engine
  s.index = image;
  const std::string forged = WithStoredSearch(s, *t.Meta(schema::key::kContentHash));
  Bundle fb;
  Engine fe;
  ASSERT_TRUE(IsOk(LoadForSearch(forged, {}, &fb, &fe)));
  EXPECT_TRUE(fb.all_features);
  EXPECT_EQ(fb.features, t.features);
  EXPECT_EQ(fe.index_origin().rfind("built: stored search index: ", 0), 0u) << fe.index_origin();
  EXPECT_NE(fe.index_origin().find("not a permutation"), std::string::npos) << fe.index_origin();
  // It answers as the engine on the sound bundle.
  const Posture2D sketch = ProjectPose(t.KeyposePose(3), 0.7);
  SketchQuery q1, q2;
  ASSERT_EQ(e.PrepareQuery(sketch, &q1), QueryStatus::kOk);
  ASSERT_EQ(fe.PrepareQuery(sketch, &q2), QueryStatus::kOk);
  Candidate c1[4], c2[4];
  const int n1 = e.QueryPosture(q1, {}, c1);
  ASSERT_EQ(fe.QueryPosture(q2, {}, c2), n1);
  for (int i = 0; i < n1; ++i) EXPECT_EQ(c1[i].point, c2[i].point);

  const std::string none = Changed("DELETE FROM search_index");
  Bundle nb;
  Engine ne;
  ASSERT_TRUE(IsOk(LoadForSearch(none, {}, &nb, &ne)));
  EXPECT_TRUE(nb.all_features);
  EXPECT_EQ(ne.index_origin(), "built");
  // A file that does not load is named, as LoadBundle names it.
  const Status missing = LoadForSearch((dir_ / "missing.sketchmo").string(), {}, &nb, &ne);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error.rfind((dir_ / "missing.sketchmo").string() + ": ", 0), 0u) << missing.error;
}

// A part split into chunks at any byte (a value across two chunks) reads as one array.
TEST_F(StoredSearchIndex, APartSplitWithinAValueReadsWhole) {
  const Bundle& t = Test();
  const std::string hash = *t.Meta(schema::key::kContentHash);
  std::vector<SearchIndexPart> parts = EncodeSearchIndex(*t.search, hash);
  // The rows part, in three chunks cut inside values.
  std::vector<SearchIndexPart> split;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (parts[i].name != "rows") {
      split.push_back(parts[i]);
      continue;
    }
    const std::span<const std::uint8_t> all = parts[i].data;
    ASSERT_GT(all.size(), 100u);
    const std::size_t cuts[] = {0, 42, all.size() / 2 + 1, all.size()};
    for (int c = 0; c < 3; ++c)
      split.push_back({"rows", all.subspan(cuts[c], cuts[c + 1] - cuts[c]), {}});
  }
  SearchIndexChecksum sum;
  for (std::size_t i = 1; i < split.size(); ++i) sum.Add(split[i].data);
  char checksum[17];
  std::snprintf(checksum, sizeof checksum, "%016llx", static_cast<unsigned long long>(sum.Value()));
  std::string header(split[0].data.begin(), split[0].data.end());
  header = header.substr(0, header.find("checksum ")) + "checksum " + checksum + "\n";
  const std::string copy = Changed("DELETE FROM search_index");
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(copy.c_str(), &db), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, schema::search_index::kInsert, -1, &st, nullptr), SQLITE_OK);
  for (std::size_t i = 0; i < split.size(); ++i) {
    sqlite3_bind_int64(st, 1, static_cast<sqlite3_int64>(i));
    sqlite3_bind_text(st, 2, split[i].name.c_str(), -1, SQLITE_TRANSIENT);
    if (i == 0)
      sqlite3_bind_blob(st, 3, header.data(), static_cast<int>(header.size()), SQLITE_TRANSIENT);
    else
      sqlite3_bind_blob(st, 3, split[i].data.empty() ? "" : static_cast<const void*>(split[i].data.data()),
                        static_cast<int>(split[i].data.size()), SQLITE_TRANSIENT);
    EXPECT_EQ(sqlite3_step(st), SQLITE_DONE);
    sqlite3_reset(st);
  }
  sqlite3_finalize(st);
  sqlite3_close(db);
  const Bundle b = Load(copy);
  ASSERT_TRUE(b.search) << b.search_problem;
  EXPECT_EQ(b.search->index->rows, t.search->index->rows);
  EXPECT_EQ(Origin(copy), "stored");
}

// The content hash's stream form: any split of the same bytes gives the same value, and a
// changed byte, an added zero byte or a swapped pair of words another.
TEST(LaneHash, SplitInvariantAndSensitive) {
  std::vector<std::uint8_t> bytes(1000);
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<std::uint8_t>(i * 37 + 11);
  LaneHash64 whole;
  whole.Add(bytes.data(), bytes.size());
  for (std::size_t step : {1u, 3u, 8u, 31u, 32u, 33u, 100u}) {
    LaneHash64 pieces;
    for (std::size_t at = 0; at < bytes.size(); at += step)
      pieces.Add(bytes.data() + at, std::min(step, bytes.size() - at));
    EXPECT_EQ(pieces.Value(), whole.Value()) << step;
  }
  std::vector<std::uint8_t> changed = bytes;
  changed[517] ^= 1;
  std::vector<std::uint8_t> longer = bytes;
  longer.push_back(0);
  std::vector<std::uint8_t> swapped = bytes;
  std::swap_ranges(swapped.begin(), swapped.begin() + 8, swapped.begin() + 8);
  for (const auto* other : {&changed, &longer, &swapped}) {
    LaneHash64 h;
    h.Add(other->data(), other->size());
    EXPECT_NE(h.Value(), whole.Value());
  }
  // Lanes of a 0- and a 1-byte stream differ from the seeds' own value.
  LaneHash64 empty, one;
  const std::uint8_t zero = 0;
  one.Add(&zero, 1);
  EXPECT_NE(empty.Value(), one.Value());
}

}  // namespace
}  // namespace sketchmo
