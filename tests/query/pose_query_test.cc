// SPDX-License-Identifier: MIT
// Query by example on the test bundle (tests/builder): a key posture's own frame, read from its
// source file and projected at a database view's azimuth, comes back first at distance ~0;
// paths outside --root, missing files and frames out of range are refused with clear words.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <tuple>

#include "core/bundle/bundle.h"
#include "core/projection/projection.h"
#include "core/retrieval/retrieval.h"
#include "tests/support/result_assert.h"
#include "tools/query/pose_query.h"
#include "tools/query/query_json.h"

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace sketchmo {
namespace {

const std::string kAssets = std::string(SKETCHMO_SOURCE_DIR) + "/assets/cmu";

struct Fixture {
  Bundle bundle;
  Engine engine;
  Fixture() {
    const Status r = LoadBundle(SKETCHMO_TEST_BUNDLE, &bundle);
    EXPECT_TRUE(r.ok()) << r.error;
    EXPECT_TRUE(IsOk(engine.Init(&bundle)));
  }
};

Fixture& Shared() {
  static Fixture* f = new Fixture;
  return *f;
}

query::Options WithRoot(const std::string& root, bool allow_outside = false) {
  query::Options o;
  auto reader = std::make_shared<query::PoseReader>(query::PoseFiles{root, allow_outside});
  o.read_pose = [reader](const json& pose) { return reader->Read(pose); };
  return o;
}

json Ask(const std::string& line, const query::Options& o) {
  return json::parse(query::AnswerLine(Shared().engine, line, 1, o));
}

std::string PoseLine(const std::string& file, int frame, double azimuth_deg) {
  return json{{"id", 1}, {"pose", {{"file", file}, {"frame", frame}, {"azimuth_deg", azimuth_deg}}}}
      .dump();
}

// For a key posture of a BVH motion and one of an AMC motion, at two views each.
TEST(QueryByExample, AKeyPostureComesBackFirstAtDistanceZero) {
  const Bundle& b = Shared().bundle;
  int checked = 0;
  for (const BundleMotion& m : b.motions) {
    if (m.name != "49_02" && m.name != "02_01") continue;
    const BundleKeypose& k = b.keyposes[static_cast<std::size_t>(m.first_keypose + m.keypose_count / 2)];
    const std::string file = (m.source_format == "amc" ? "amc/" : "bvh/") + m.source_file;
    for (int view : {1, 3}) {
      const double azimuth_deg = ViewAzimuth(view) * 180 / 3.14159265358979323846;
      const json a = Ask(PoseLine(file, k.source_frame, azimuth_deg), WithRoot(kAssets));
      ASSERT_TRUE(a["ok"].get<bool>()) << a.dump();
      const json& best = a["candidates"][0][0];
      EXPECT_EQ(best["motion"], m.name);
      EXPECT_EQ(best["frame"], k.source_frame);
      EXPECT_EQ(best["view"], view);
      EXPECT_LT(best["distance"].get<double>(), 1e-3) << a.dump();
      ++checked;
    }
  }
  EXPECT_EQ(checked, 4);
}

// "pose" also works inside "sketches", mixed with drawn sketches' places in a sequence.
TEST(QueryByExample, PosesInASequence) {
  const json line = {{"id", "seq"},
                     {"sketches", {{{"pose", {{"file", "bvh/49_02.bvh.gz"}, {"frame", 200}}}},
                                   {{"pose", {{"file", "bvh/49_02.bvh.gz"}, {"frame", 400}}}}}}};
  const json a = Ask(line.dump(), WithRoot(kAssets));
  ASSERT_TRUE(a["ok"].get<bool>()) << a.dump();
  EXPECT_EQ(a["motions"][0]["motion"], "49_02");
  EXPECT_EQ(a["motions"][0]["matched"], 2);
}

// --found-slack, --complete-fine and --scan-found reach the sequence search: the answer's motions are the
// engine's under the same options, and a wider radius or completion changes them for three
// postures of different motions.
TEST(QueryOptions, TheSequenceSearchTakesTheFoundSlackCompletionAndScan) {
  const json line = {{"id", "mixed"},
                     {"sketches", {{{"pose", {{"file", "bvh/49_02.bvh.gz"}, {"frame", 200}}}},
                                   {{"pose", {{"file", "bvh/02_02.bvh.gz"}, {"frame", 100}}}},
                                   {{"pose", {{"file", "bvh/01_02.bvh.gz"}, {"frame", 300}}}}}}};
  Engine& engine = Shared().engine;
  std::vector<SketchQuery> prepared(3);
  for (std::size_t i = 0; i < prepared.size(); ++i) {
    const Result<Posture2D> p = WithRoot(kAssets).read_pose(line["sketches"][i]["pose"]);
    ASSERT_TRUE(p.ok()) << p.error;
    ASSERT_EQ(engine.PrepareQuery(*p.value, &prepared[i]), QueryStatus::kOk);
  }
  std::vector<std::vector<std::string>> answers;
  for (const auto& [slack, complete, scan] : std::vector<std::tuple<double, float, int>>{
           {1.0, 0.0f, 0}, {10.0, 0.0f, 0}, {1.0, 1.0f, 0}, {1.0, 0.0f, 256}}) {
    query::Options o = WithRoot(kAssets);
    o.found_slack = slack;
    o.complete_fine = complete;
    o.scan_found = scan;
    const json a = Ask(line.dump(), o);
    ASSERT_TRUE(a["ok"].get<bool>()) << a.dump();
    SequenceOptions so;
    so.found_slack = slack;
    so.complete_fine = complete;
    so.scan_found = scan;
    QueryScratch scratch = engine.MakeScratch();
    std::array<SequenceMatch, 4> want;
    QueryStatus status;
    const int n = engine.QuerySequence(prepared, {}, so, scratch, want, &status);
    ASSERT_EQ(status, QueryStatus::kOk);
    ASSERT_EQ(a["motions"].size(), static_cast<std::size_t>(n));
    std::vector<std::string> got;
    for (int i = 0; i < n; ++i) {
      const json& m = a["motions"][static_cast<std::size_t>(i)];
      EXPECT_EQ(m["motion"], Shared().bundle.motions[static_cast<std::size_t>(want[i].motion)].name);
      EXPECT_EQ(m["matched"], want[i].matched);
      EXPECT_NEAR(m["cost"].get<double>(), want[i].cost, 1e-4);
      got.push_back(m.dump());
    }
    answers.push_back(got);
  }
  // At slack 1 without the scan some motions hold only two of the three; a wider radius,
  // completion and the scan's key postures each make them full matches (so the answers
  // differ, and the flags are not ignored).
  EXPECT_NE(answers[0], answers[1]);
  EXPECT_NE(answers[0], answers[2]);
  EXPECT_NE(answers[0], answers[3]);
}

std::string ErrorOf(const json& a) {
  EXPECT_FALSE(a["ok"].get<bool>()) << a.dump();
  return a.value("error", std::string());
}

TEST(QueryByExample, RefusesEscapesFromTheRoot) {
  const std::string tmp = std::string(SKETCHMO_TEST_TMP) + "/root";
  fs::remove_all(tmp);
  fs::create_directories(tmp + "/inner");
  fs::create_symlink(kAssets + "/bvh/49_02.bvh.gz", tmp + "/inner/49_02.bvh.gz");
  fs::create_symlink(kAssets + "/bvh", tmp + "/inner/bvh");
  const query::Options o = WithRoot(tmp + "/inner");
  EXPECT_EQ(ErrorOf(Ask(PoseLine("../../../../bvh/49_02.bvh.gz", 10, 0), o)),
            "sketch 1: pose: ../../../../bvh/49_02.bvh.gz: resolves outside --root (refused; "
            "--allow-outside-root allows it)");
  const std::string absolute = kAssets + "/bvh/49_02.bvh.gz";
  EXPECT_EQ(ErrorOf(Ask(PoseLine(absolute, 10, 0), o)),
            "sketch 1: pose: " + absolute +
                ": absolute paths are refused (names are relative to --root; "
                "--allow-outside-root allows them)");
  // Symlinks are resolved first: a link inside the root to a file outside is an escape.
  EXPECT_EQ(ErrorOf(Ask(PoseLine("49_02.bvh.gz", 10, 0), o)),
            "sketch 1: pose: 49_02.bvh.gz: resolves outside --root (refused; "
            "--allow-outside-root allows it)");
  EXPECT_EQ(ErrorOf(Ask(PoseLine("bvh/49_02.bvh.gz", 10, 0), o)),
            "sketch 1: pose: bvh/49_02.bvh.gz: resolves outside --root (refused; "
            "--allow-outside-root allows it)");
  // Allowed, all three are read.
  const query::Options allowed = WithRoot(tmp + "/inner", true);
  EXPECT_TRUE(Ask(PoseLine(absolute, 10, 0), allowed)["ok"].get<bool>());
  EXPECT_TRUE(Ask(PoseLine("49_02.bvh.gz", 10, 0), allowed)["ok"].get<bool>());
  EXPECT_EQ(ErrorOf(Ask(PoseLine("../bvh/49_02.bvh.gz", 10, 0), WithRoot(kAssets + "/amc"))),
            "sketch 1: pose: ../bvh/49_02.bvh.gz: resolves outside --root (refused; "
            "--allow-outside-root allows it)");
  EXPECT_TRUE(
      Ask(PoseLine("../bvh/49_02.bvh.gz", 10, 0), WithRoot(kAssets + "/amc", true))["ok"].get<bool>());
  // Inside the root, ".." that stays inside is fine.
  EXPECT_TRUE(Ask(PoseLine("amc/../bvh/49_02.bvh.gz", 10, 0), WithRoot(kAssets))["ok"].get<bool>());
}

TEST(QueryByExample, MissingFileAndFrameOutOfRange) {
  const query::Options o = WithRoot(kAssets);
  const std::string missing = ErrorOf(Ask(PoseLine("bvh/no_such.bvh", 10, 0), o));
  EXPECT_EQ(missing.rfind("sketch 1: pose: ", 0), 0u) << missing;
  EXPECT_NE(missing.find("bvh/no_such.bvh: cannot open"), std::string::npos) << missing;
  Result<mocap::RawMotion> m = mocap::ImportMotionFile(kAssets + "/bvh/49_02.bvh.gz", 0.0);
  ASSERT_TRUE(m.ok());
  const int last = static_cast<int>(m.value->frames.size());  // T-pose frame 0 + frames
  EXPECT_EQ(ErrorOf(Ask(PoseLine("bvh/49_02.bvh.gz", last + 1, 0), o)),
            "sketch 1: pose: bvh/49_02.bvh.gz: frame " + std::to_string(last + 1) +
                " is out of range (frame 0 is the file's added reference pose; frames 1 to " +
                std::to_string(last) + ")");
  EXPECT_EQ(ErrorOf(Ask(PoseLine("bvh/49_02.bvh.gz", 0, 0), o)),
            "sketch 1: pose: bvh/49_02.bvh.gz: frame 0 is out of range (frame 0 is the file's "
            "added reference pose; frames 1 to " + std::to_string(last) + ")");
  EXPECT_EQ(ErrorOf(Ask(R"({"pose": {"file": "bvh/49_02.bvh.gz", "frame": "ten"}})", o)),
            "sketch 1: pose: \"frame\" must be an integer (the file's frame index, from 0)");
  EXPECT_EQ(ErrorOf(Ask(R"({"pose": {"file": "bvh/49_02.bvh.gz", "frame": 3, "azimuth": 1}})", o)),
            "sketch 1: pose: unknown field \"azimuth\"");
  // Without a reader (the kiosk's use of the protocol), "pose" is refused.
  EXPECT_EQ(ErrorOf(Ask(PoseLine("bvh/49_02.bvh.gz", 10, 0), query::Options{})),
            "sketch 1: \"pose\" is not available here");
}

}  // namespace
}  // namespace sketchmo
