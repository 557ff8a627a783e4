// SPDX-License-Identifier: MIT
// The bundle built from part of the shipped corpus (tests/builder/CMakeLists.txt): what it
// stores is checked against the source files re-imported here, and the engine and the query
// protocol are checked on it.
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <random>
#include <thread>

#include "core/bundle/bundle.h"
#include "core/projection/projection.h"
#include "core/retrieval/retrieval.h"
#include "tests/support/result_assert.h"
#include "tools/builder/build_bundle.h"
#include "tools/builder/titles.h"
#include "tools/mocap/motion.h"
#include "tools/query/query_json.h"

namespace fs = std::filesystem;

namespace sketchmo {
namespace {

const std::string kAssets = std::string(SKETCHMO_SOURCE_DIR) + "/assets/cmu";

const Bundle& TestBundle() {
  static Bundle* bundle = [] {
    auto* b = new Bundle;
    const Status r = LoadBundle(SKETCHMO_TEST_BUNDLE, b);
    EXPECT_TRUE(r.ok()) << r.error;
    return b;
  }();
  return *bundle;
}

fs::path TempDir() {
  const fs::path dir = fs::temp_directory_path() /
                       ("sketchmo_bundle_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

std::string SourcePath(const BundleMotion& m) {
  for (const char* sub : {"/amc/", "/bvh/"}) {
    const std::string p = kAssets + sub + m.source_file;
    if (fs::exists(p)) return p;
  }
  return "";
}

TEST(BuiltBundle, HoldsEveryFormatOfTheInputs) {
  const Bundle& b = TestBundle();
  std::set<std::string> formats;
  for (const BundleMotion& m : b.motions) formats.insert(m.source_format);
  EXPECT_EQ(formats, (std::set<std::string>{"amc", "bvh-3dsmax", "bvh-asfnames", "bvh-daz",
                                            "bvh-motionbuilder"}));
  // The selected 2GPD dims (30 by default), then the 22 joint coordinates in their order.
  const int two_gpd = builder::BuildOptions{}.dims;
  ASSERT_EQ(two_gpd, 30);
  ASSERT_EQ(b.dims, two_gpd + kJointCoordinateDims);
  for (int i = 0; i < kJointCoordinateDims; ++i)
    EXPECT_EQ(b.selected_dims[static_cast<std::size_t>(two_gpd + i)], kJointCoordinateOffset + i);
  for (int i = 0; i < two_gpd; ++i)
    EXPECT_LT(b.selected_dims[static_cast<std::size_t>(i)], kDimensionCount);
  EXPECT_EQ(b.point_count(), b.keyposes.size() * 8);
  EXPECT_EQ(b.selection, "smallest");
}

TEST(BuiltBundle, KeyposesPlaybackAndFeaturesMatchTheSourceFiles) {
  const Bundle& b = TestBundle();
  DescriptorQuantiser q;
  ASSERT_EQ(PrepareQuantiser(b.params, &q), DescriptorStatus::kOk);
  for (const BundleMotion& m : b.motions) {
    SCOPED_TRACE(m.name);
    const std::string path = SourcePath(m);
    ASSERT_FALSE(path.empty()) << m.source_file;
    const auto r = mocap::ImportMotionFile(path, m.source_fps);
    ASSERT_TRUE(r.ok()) << r.error;
    const mocap::RawMotion& raw = *r.value;
    EXPECT_EQ(m.source_frames, static_cast<int>(raw.frames.size()));
    EXPECT_EQ(m.source_frame_offset, raw.source_frame_offset);
    EXPECT_EQ(m.playback_frames,
              static_cast<int>(std::floor((raw.frames.size() - 1) / raw.fps * 30 + 1e-9)) + 1);
    ASSERT_GT(m.keypose_count, 1);
    for (int k = m.first_keypose; k < m.first_keypose + m.keypose_count; ++k) {
      const BundleKeypose& kp = b.keyposes[k];
      const int f = kp.source_frame - raw.source_frame_offset;
      ASSERT_GE(f, 0);
      ASSERT_LT(f, static_cast<int>(raw.frames.size()));
      EXPECT_FALSE(raw.bad_frame[f]);
      EXPECT_NEAR(kp.time_s, f / raw.fps, 1e-9);
      for (int j = 0; j < kJointCount; ++j) {
        EXPECT_NEAR(kp.pose[3 * j], raw.frames[f][j].x, 1e-5);
        EXPECT_NEAR(kp.pose[3 * j + 2], raw.frames[f][j].z, 1e-5);
      }
      // Stored features = the selected dimensions of the descriptor of each view of the
      // stored (float32) key posture, and its joint coordinates.
      for (int v = 1; v <= 8; k == m.first_keypose ? ++v : v += 3) {
        const Posture2D view = ProjectPose(b.KeyposePose(k), ViewAzimuth(v));
        Descriptor d;
        ASSERT_EQ(ComputeDescriptor(view, q, &d), DescriptorStatus::kOk);
        const std::size_t p = static_cast<std::size_t>(k) * 8 + v - 1;
        ASSERT_EQ(b.point_view[p], v);
        for (int i = 0; i < b.dims; ++i) {
          const int dim = b.selected_dims[i];
          float want = 0;
          if (IsJointCoordinateDim(dim)) {
            ASSERT_EQ(JointCoordinate(view, dim, &want), DescriptorStatus::kOk);
          } else {
            want = d[dim];
          }
          ASSERT_EQ(b.features[p * b.dims + i], want) << i;
        }
      }
    }
    // Playback frame 1 (t = 1/30 s) interpolates the source frames around it.
    const double s = raw.fps / 30;
    const int i0 = static_cast<int>(s);
    const Pose3D p1 = b.PlaybackFrame(m, 1);
    if (!raw.bad_frame[i0] && !raw.bad_frame[i0 + 1]) {
      const double t = s - i0;
      EXPECT_NEAR(p1[kHead].y, raw.frames[i0][kHead].y * (1 - t) + raw.frames[i0 + 1][kHead].y * t,
                  1e-5);
    }
  }
}

builder::BuildOptions SmallBuild(const std::string& out) {
  builder::BuildOptions o;
  o.inputs = {kAssets + "/bvh/02_02.bvh.gz", kAssets + "/amc/11_01.amc.gz"};
  o.index_csv = kAssets + "/index.csv";
  o.out = out;
  o.progress = false;
  return o;
}

TEST(BuiltBundle, SameInputsAndFlagsGiveTheSameContentHash) {
  const fs::path dir = TempDir();
  builder::BuildOptions a = SmallBuild((dir / "a.sketchmo").string());
  a.threads = 1;
  builder::BuildOptions b = SmallBuild((dir / "b.sketchmo").string());
  b.threads = 2;
  builder::BuildReport ra, rb, rc;
  ASSERT_TRUE(IsOk(builder::BuildBundle(a, &ra)));
  ASSERT_TRUE(IsOk(builder::BuildBundle(b, &rb)));
  EXPECT_EQ(ra.content_hash, rb.content_hash);
  EXPECT_EQ(ra.content_hash.size(), 16u);
  builder::BuildOptions c = SmallBuild((dir / "c.sketchmo").string());
  c.dims = 40;
  ASSERT_TRUE(IsOk(builder::BuildBundle(c, &rc)));
  EXPECT_NE(ra.content_hash, rc.content_hash);
  Bundle loaded;
  ASSERT_TRUE(LoadBundle(a.out, &loaded).ok());
  EXPECT_EQ(*loaded.Meta("content_hash"), ra.content_hash);
  EXPECT_EQ(loaded.dims, builder::BuildOptions{}.dims + kJointCoordinateDims);
  EXPECT_EQ(static_cast<long long>(loaded.keyposes.size()), ra.keyposes);
  fs::remove_all(dir);
}

TEST(BuiltBundle, MaxCorrelationOneKeepsThePlainRankingAndTheDefaultRecordsItsThreshold) {
  // With the filter off the selection is the first (default dims) of the Laplacian Score ranking, which a
  // build keeping every dimension stores in full; with the default (0.9) it is not, and the
  // bundle says which threshold it used.
  const fs::path dir = TempDir();
  builder::BuildReport report;
  builder::BuildOptions all = SmallBuild((dir / "all.sketchmo").string());
  all.dims = kDimensionCount;
  builder::BuildOptions off = SmallBuild((dir / "off.sketchmo").string());
  off.max_correlation = 1;
  builder::BuildOptions on = SmallBuild((dir / "on.sketchmo").string());
  for (auto* o : {&all, &off, &on}) {
    o->joint_coordinates = false;  // the 2GPD's selection alone
    ASSERT_TRUE(IsOk(builder::BuildBundle(*o, &report)));
  }
  Bundle b_all, b_off, b_on;
  ASSERT_TRUE(LoadBundle(all.out, &b_all).ok());
  ASSERT_TRUE(LoadBundle(off.out, &b_off).ok());
  ASSERT_TRUE(LoadBundle(on.out, &b_on).ok());
  // This small corpus has constant dimensions: their scores are stored as NULL, read as NaN.
  EXPECT_TRUE(std::any_of(b_all.selected_scores.begin(), b_all.selected_scores.end(),
                          [](double v) { return std::isnan(v); }));
  std::vector<int> ranked;
  for (int d = 0; d < kDimensionCount; ++d)
    if (std::isfinite(b_all.selected_scores[d])) ranked.push_back(d);
  std::stable_sort(ranked.begin(), ranked.end(), [&](int a, int b) {
    return b_all.selected_scores[a] < b_all.selected_scores[b];
  });
  ranked.resize(static_cast<std::size_t>(builder::BuildOptions{}.dims));
  std::sort(ranked.begin(), ranked.end());
  EXPECT_EQ(b_off.selected_dims, ranked);
  EXPECT_EQ(*b_off.Meta("max_correlation"), "1");
  EXPECT_EQ(b_on.dims, builder::BuildOptions{}.dims);
  EXPECT_NE(b_on.selected_dims, ranked);
  EXPECT_EQ(*b_on.Meta("max_correlation"), "0.9");
  fs::remove_all(dir);
}

// Starts sketchmo-build on the whole shipped corpus, every frame (a write of ~87,000 points;
// a small selection sample so that it gets there soon, even under sanitizers), kills it with
// `sig` once its temporary file exists, and returns that temporary file's path.
std::string KillBuildMidway(const std::string& out, int sig) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl(SKETCHMO_BUILD_TOOL, SKETCHMO_BUILD_TOOL, kAssets.c_str(), "--every-frame", "-q",
            "--threads", "1", "--ls-samples", "200", "--pair-azimuth", "0", "--pair-proportion",
            "0", "--out", out.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  const std::string tmp = out + ".tmp-" + std::to_string(pid);
  int status = 0;
  bool exited = false;
  for (int i = 0; i < 60000 && !fs::exists(tmp) && !exited; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    exited = ::waitpid(pid, &status, WNOHANG) == pid;
  }
  EXPECT_FALSE(exited) << "the build ended before it started writing";
  EXPECT_TRUE(fs::exists(tmp)) << "the build never started writing";
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  if (!exited) {
    ::kill(pid, sig);
    ::waitpid(pid, &status, 0);
  }
  EXPECT_TRUE(WIFSIGNALED(status)) << "the build finished before it could be interrupted";
  return tmp;
}

TEST(BuiltBundle, AnInterruptedBuildNeverDamagesTheBundleInPlace) {
  const fs::path dir = TempDir();
  const std::string out = (dir / "kept.sketchmo").string();
  builder::BuildReport report;
  ASSERT_TRUE(IsOk(builder::BuildBundle(SmallBuild(out), &report)));
  const auto bytes_before = fs::file_size(out);
  for (int sig : {SIGKILL, SIGTERM}) {
    const std::string tmp = KillBuildMidway(out, sig);
    Bundle b;
    const Status r = LoadBundle(out, &b);
    ASSERT_TRUE(r.ok()) << r.error;
    EXPECT_EQ(*b.Meta("content_hash"), report.content_hash);
    EXPECT_EQ(fs::file_size(out), bytes_before);
    // A catchable signal also removes the temporary file; SIGKILL cannot be caught.
    if (sig == SIGTERM) {
      EXPECT_FALSE(fs::exists(tmp));
    }
  }
  fs::remove_all(dir);
}

TEST(BuiltBundle, TitlesComeFromTheCuratedTable) {
  const Bundle& b = TestBundle();
  EXPECT_EQ(b.format_version, kBundleFormatVersion);
  const Result<std::vector<builder::CuratedTitle>> rows =
      builder::ReadTitlesTable(kAssets + "/titles.tsv");
  ASSERT_TRUE(rows.ok()) << rows.error;
  std::map<std::string, builder::CuratedTitle> by_id;
  for (const auto& t : *rows.value) by_id[t.motion] = t;
  ASSERT_FALSE(b.motions.empty());
  for (const BundleMotion& m : b.motions) {
    ASSERT_TRUE(by_id.count(m.name)) << m.name;
    EXPECT_TRUE(m.curated_title) << m.name;
    EXPECT_EQ(m.title, by_id[m.name].title);
    EXPECT_EQ(m.subtitle, by_id[m.name].subtitle);
  }
}

// A version 1 bundle, as the earlier writer made it: no titles table, content hash without it,
// 2GPD dims only (the joint coordinates came with version 4).
TEST(BuiltBundle, VersionOneWithoutTitlesLoadsWithTitlesFromDescriptions) {
  const fs::path dir = TempDir();
  const fs::path copy = dir / "v1.sketchmo";
  builder::BuildOptions o = SmallBuild(copy.string());
  o.joint_coordinates = false;
  builder::BuildReport report;
  ASSERT_TRUE(IsOk(builder::BuildBundle(o, &report)));
  Bundle built;
  ASSERT_TRUE(IsOk(LoadBundle(copy.string(), &built)));
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(copy.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "DROP TABLE titles; PRAGMA user_version=1", nullptr, nullptr, nullptr),
            SQLITE_OK);
  const Result<std::string> hashed = ComputeBundleContentHash(db);
  ASSERT_TRUE(hashed.ok()) << hashed.error;
  const std::string& hash = *hashed.value;
  // Dropping the table changes the hash: the stored one covered the titles.
  EXPECT_NE(hash, *built.Meta("content_hash"));
  ASSERT_EQ(sqlite3_exec(db, ("UPDATE meta SET value='" + hash + "' WHERE key='content_hash'").c_str(),
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  Bundle b;
  const Status r = LoadBundle(copy.string(), &b);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(b.format_version, 1);
  ASSERT_EQ(b.motions.size(), built.motions.size());
  for (const BundleMotion& m : b.motions) {
    EXPECT_FALSE(m.curated_title) << m.name;
    const MotionTitle t = FallbackTitle(m.description, m.name);
    EXPECT_EQ(m.title, t.title);
    EXPECT_EQ(m.subtitle, t.subtitle);
    EXPECT_FALSE(m.title.empty());
  }
  // 05_13 is "dance - small jetes, pirouette" in CMU's index.
  for (const BundleMotion& m : b.motions)
    if (m.name == "05_13") {
      EXPECT_EQ(m.title, "Dance");
      EXPECT_EQ(m.subtitle, "small jetes, pirouette");
    }
  fs::remove_all(dir);
}

TEST(BuiltBundle, WithoutTheTableEveryTitleComesFromTheDescription) {
  const fs::path dir = TempDir();
  const std::string out = (dir / "untitled.sketchmo").string();
  const std::string cmd = std::string(SKETCHMO_BUILD_TOOL) + " " + kAssets +
                          "/bvh/49_07.bvh.gz --index " + kAssets + "/index.csv --no-titles -q --out " +
                          out + " > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  Bundle b;
  const Status r = LoadBundle(out, &b);
  ASSERT_TRUE(r.ok()) << r.error;
  ASSERT_EQ(b.motions.size(), 1u);
  EXPECT_FALSE(b.motions[0].curated_title);
  EXPECT_EQ(b.motions[0].title, "Cartwheel");  // CMU: "cartwheel"
  EXPECT_EQ(b.motions[0].subtitle, "");
  fs::remove_all(dir);
}

// Copies the test bundle, applies `sql` to the copy and returns LoadBundle's error.
std::string LoadError(const std::string& sql) {
  const fs::path dir = TempDir();
  const fs::path copy = dir / "edited.sketchmo";
  fs::copy_file(SKETCHMO_TEST_BUNDLE, copy, fs::copy_options::overwrite_existing);
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open(copy.c_str(), &db), SQLITE_OK);
  EXPECT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK) << sql;
  sqlite3_close(db);
  Bundle b;
  const Status r = LoadBundle(copy.string(), &b);
  fs::remove_all(dir);
  EXPECT_FALSE(r.ok());
  return r.error;
}

TEST(BuiltBundle, ReaderRefusesMismatchesWithClearMessages) {
  EXPECT_NE(LoadError("PRAGMA user_version=5").find(
                "format version 5, this sketchmo reads versions 1 to 4"),
            std::string::npos);
  EXPECT_NE(LoadError("PRAGMA user_version=0").find(
                "format version 0, this sketchmo reads versions 1 to 4"),
            std::string::npos);
  // Joint coordinates in a bundle that says it is older than version 4.
  EXPECT_NE(LoadError("PRAGMA user_version=3").find("selected_dims rank 30: dimension 783"),
            std::string::npos);
  EXPECT_NE(LoadError("UPDATE meta SET value='806' WHERE key='dims'")
                .find("meta.dims missing or out of range 1..805"),
            std::string::npos);
  EXPECT_NE(LoadError("UPDATE selected_dims SET dim=805, name='invalid(805)' WHERE rank=30")
                .find("selected_dims rank 30: dimension 805"),
            std::string::npos);
  EXPECT_NE(LoadError("DROP TABLE titles").find("no titles table"), std::string::npos);
  EXPECT_NE(LoadError("INSERT INTO titles VALUES (99, 'x', '')")
                .find("titles motion 99: not a motions id"),
            std::string::npos);
  EXPECT_NE(LoadError("UPDATE titles SET title='' WHERE motion=0").find("title is empty"),
            std::string::npos);
  EXPECT_NE(LoadError("UPDATE titles SET subtitle=char(65,9,66) WHERE motion=0")
                .find("subtitle: control character at byte 1"),
            std::string::npos);
  EXPECT_NE(LoadError("UPDATE meta SET value='99' WHERE key='descriptor_version'")
                .find("descriptor version 99, this sketchmo computes version 1"),
            std::string::npos);
  EXPECT_NE(LoadError("UPDATE selected_dims SET name='jj_dist(Head,Head)' WHERE rank=0")
                .find("does not match this sketchmo's descriptor"),
            std::string::npos);
  EXPECT_NE(LoadError("UPDATE points SET features=substr(features,1,8) WHERE id=3")
                .find("points id 3: features blob has 8 bytes, expected 208"),
            std::string::npos);
  EXPECT_NE(LoadError("UPDATE meta SET value='7' WHERE key='direction_sectors'")
                .find("descriptor parameters out of range"),
            std::string::npos);
  Bundle b;
  EXPECT_NE(LoadBundle("/nonexistent/x.sketchmo", &b).error.find("/nonexistent/x.sketchmo: "),
            std::string::npos);
}

// tests/data/cmu_layout: allasfamc.zip's subjects/SS/SS.asf + SS_TT.amc, and a BVH release's
// SS/SS_TT.bvh, each given as a folder; CMU's index beside them gives descriptions and rates.
TEST(CmuLayout, BuildsFromTheFoldersAsTheyUnpackWithTheIndex) {
  Bundle b;
  const Status s = LoadBundle(SKETCHMO_CMU_LAYOUT_BUNDLE, &b);
  ASSERT_TRUE(s.ok()) << s.error;
  ASSERT_EQ(b.motions.size(), 2u);
  // In the order of the files' names below the folders given: 09/... before subjects/...
  const BundleMotion& amc = b.motions[1];
  EXPECT_EQ(amc.name, "02_01");
  EXPECT_EQ(amc.description, "walk");
  EXPECT_EQ(amc.source_file, "subjects/02/02_01.amc");
  EXPECT_EQ(amc.source_format, "amc");
  EXPECT_EQ(amc.source_fps, 120.0);
  EXPECT_EQ(amc.source_frames, 180);
  const BundleMotion& bvh = b.motions[0];
  EXPECT_EQ(bvh.name, "09_10");
  EXPECT_EQ(bvh.description, "run");
  EXPECT_EQ(bvh.source_file, "09/09_10.bvh");
  EXPECT_EQ(bvh.source_format, "bvh-motionbuilder");
  EXPECT_EQ(bvh.source_fps, 120.0);
  EXPECT_GT(amc.keypose_count, 0);
  EXPECT_GT(bvh.keypose_count, 0);
}

class RealEngine : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(IsOk(engine_.Init(&TestBundle()))); }
  int MotionIndex(const std::string& name) const {
    for (std::size_t i = 0; i < TestBundle().motions.size(); ++i)
      if (TestBundle().motions[i].name == name) return static_cast<int>(i);
    return -1;
  }
  Engine engine_;
};

// On the real test bundle, every exact search (the quantised scan, the k-d tree, the float
// brute force) returns the same candidates: points, labellings, and bitwise equal distances,
// with and without distinct motions, ranked by descriptor and re-ranked, for sketches on
// index points and near them.
TEST_F(RealEngine, ScanAndKdTreeEqualBruteForceExactly) {
  const Bundle& b = TestBundle();
  Engine with_tree;
  ASSERT_TRUE(IsOk(with_tree.Init(&b, {.tree = true})));
  ASSERT_TRUE(with_tree.index().has_tree());
  ASSERT_FALSE(engine_.index().has_tree());
  std::mt19937 rng(4);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(b.keyposes.size()) - 1);
  std::uniform_real_distribution<double> azimuth(0, 2 * M_PI), jitter(-0.05, 0.05);
  int compared = 0;
  for (int trial = 0; trial < 60; ++trial) {
    Posture2D sketch = ProjectPose(b.KeyposePose(pick(rng)), trial % 2 ? azimuth(rng)
                                                                        : ViewAzimuth(1 + trial % 8));
    if (trial % 3 == 2)
      for (auto& p : sketch) p = {p.x + jitter(rng), p.y + jitter(rng)};
    SketchQuery q;
    ASSERT_EQ(engine_.PrepareQuery(sketch, &q), QueryStatus::kOk);
    for (bool distinct : {true, false}) {
      for (auto method : {QueryOptions::RankMethod::kDescriptor, QueryOptions::RankMethod::kReranked}) {
        QueryOptions o;
        o.top_k = 8;
        o.distinct_motions = distinct;
        o.method = method;
        o.brute_force = true;
        std::array<Candidate, 8> brute;
        ASSERT_EQ(engine_.QueryPosture(q, o, brute), 8);
        o.brute_force = false;
        for (IndexMethod m : {IndexMethod::kAuto, IndexMethod::kScan, IndexMethod::kTree}) {
          o.index = m;
          std::array<Candidate, 8> got;
          ASSERT_EQ((m == IndexMethod::kTree ? with_tree : engine_).QueryPosture(q, o, got), 8);
          for (int i = 0; i < 8; ++i) {
            EXPECT_EQ(got[i].point, brute[i].point) << trial << " " << i;
            EXPECT_EQ(got[i].distance, brute[i].distance) << trial << " " << i;
            EXPECT_EQ(got[i].labelling, brute[i].labelling) << trial << " " << i;
            EXPECT_EQ(got[i].fine, brute[i].fine) << trial << " " << i;
            ++compared;
          }
        }
      }
    }
  }
  EXPECT_EQ(compared, 60 * 2 * 2 * 3 * 8);
}

TEST_F(RealEngine, AKeyPostureInOneOfTheViewsFindsItsMotionFirst) {
  const Bundle& b = TestBundle();
  for (const BundleMotion& m : b.motions) {
    const int k = m.first_keypose + m.keypose_count / 2;
    for (int v : {1, 4, 7}) {
      SketchQuery q;
      ASSERT_EQ(engine_.PrepareQuery(ProjectPose(b.KeyposePose(k), ViewAzimuth(v)), &q),
                QueryStatus::kOk);
      std::array<Candidate, 4> c;
      ASSERT_EQ(engine_.QueryPosture(q, QueryOptions{}, c), 4);
      EXPECT_EQ(b.motions[c[0].motion].name, m.name) << "view " << v;
      EXPECT_FLOAT_EQ(c[0].distance, 0.0f);
    }
  }
}

TEST_F(RealEngine, ThreePosturesInOrderFindTheirMotionAndReversedDoNot) {
  const Bundle& b = TestBundle();
  const int m = MotionIndex("11_01");  // a single soccer kick: no repeated cycle
  ASSERT_GE(m, 0);
  const BundleMotion& motion = b.motions[m];
  std::vector<SketchQuery> seq(3);
  for (int i = 0; i < 3; ++i) {
    const int k = motion.first_keypose + motion.keypose_count * (i + 1) / 4;
    ASSERT_EQ(engine_.PrepareQuery(ProjectPose(b.KeyposePose(k), ViewAzimuth(2)), &seq[i]),
              QueryStatus::kOk);
  }
  std::array<SequenceMatch, 4> out;
  QueryStatus status;
  QueryScratch scratch = engine_.MakeScratch();
  ASSERT_GE(engine_.QuerySequence(seq, {}, SequenceOptions{}, scratch, out, &status), 1);
  EXPECT_EQ(out[0].motion, m);
  EXPECT_EQ(out[0].matched, 3);
  EXPECT_LT(b.keyposes[out[0].keypose[0]].time_s, b.keyposes[out[0].keypose[2]].time_s);
  std::reverse(seq.begin(), seq.end());
  const int n = engine_.QuerySequence(seq, {}, SequenceOptions{}, scratch, out, &status);
  ASSERT_EQ(status, QueryStatus::kOk);
  EXPECT_FALSE(n > 0 && out[0].motion == m && out[0].matched == 3);
}

TEST_F(RealEngine, QueryProtocolAnswersAndRefuses) {
  const Bundle& b = TestBundle();
  const int m = MotionIndex("02_01");
  ASSERT_GE(m, 0);
  const Posture2D p = ProjectPose(b.KeyposePose(b.motions[m].first_keypose + 3), ViewAzimuth(3));
  nlohmann::ordered_json joints;
  for (int j = 0; j < kJointCount; ++j)
    joints[std::string(kJointNames[j])] = {400 + 200 * p[j].x, 500 - 200 * p[j].y};
  const nlohmann::ordered_json query = {{"id", "q1"}, {"sketches", {{{"joints", joints}}}}};
  query::Options options;
  const auto answer = nlohmann::json::parse(query::AnswerLine(engine_, query.dump(), 1, options));
  ASSERT_TRUE(answer["ok"].get<bool>()) << answer.dump();
  EXPECT_EQ(answer["id"], "q1");
  ASSERT_EQ(answer["candidates"].size(), 1u);
  ASSERT_EQ(answer["candidates"][0].size(), 4u);
  EXPECT_EQ(answer["candidates"][0][0]["motion"], "02_01");
  EXPECT_EQ(answer["candidates"][0][0]["distance"], 0.0);
  EXPECT_FALSE(answer.contains("motions"));

  auto refusal = [&](const std::string& line) {
    const auto a = nlohmann::json::parse(query::AnswerLine(engine_, line, 7, options));
    EXPECT_FALSE(a["ok"].get<bool>()) << line;
    return a["error"].get<std::string>();
  };
  EXPECT_NE(refusal("{oops").find("line 7: invalid JSON"), std::string::npos);
  EXPECT_NE(refusal(R"({"id": 1})").find("\"sketches\" must be a non-empty array"),
            std::string::npos);
  EXPECT_NE(refusal(R"({"id": 1, "sketches": [{"joints": {"Head": [1, 2]}}]})")
                .find("sketch 1: joint Pelvis is missing"),
            std::string::npos);
  EXPECT_NE(refusal(R"({"id": 1, "sketches": [{"strokes": [[[0,0],[0,100]]]}]})")
                .find("sketch 1: "),
            std::string::npos);
  EXPECT_NE(refusal(R"({"id": 1, "sketches": [{"pen": 3}]})").find("needs \"strokes\" or \"joints\""),
            std::string::npos);
}

}  // namespace
}  // namespace sketchmo
