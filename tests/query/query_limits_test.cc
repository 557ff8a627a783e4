// SPDX-License-Identifier: MIT
// Hostile query lines (issue 16): each gets one refusal naming the line or the field, never an
// exception, a crash or an answer built from a wrapped number; limits are enforced as QUERY.md
// states them.
#include <gtest/gtest.h>
#include <unistd.h>

#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "core/projection/projection.h"
#include "tests/retrieval/synthetic_bundle.h"
#include "tests/support/result_assert.h"
#include "tools/query/line_reader.h"
#include "tools/query/query_json.h"

namespace sketchmo {
namespace {

using json = nlohmann::ordered_json;

class QueryLimits : public ::testing::Test {
 protected:
  void SetUp() override {
    bundle_ = testing::MakeSyntheticBundle(6, 5);
    ASSERT_TRUE(IsOk(engine_.Init(&bundle_)));
  }

  // A joints sketch of key posture `keypose` seen from view 3, in screen pixels.
  json JointsSketch(int keypose) const {
    const Posture2D p = ProjectPose(bundle_.KeyposePose(keypose), ViewAzimuth(3));
    json joints;
    for (int j = 0; j < kJointCount; ++j)
      joints[std::string(kJointNames[j])] = {400 + 200 * p[j].x, 500 - 200 * p[j].y};
    return {{"joints", joints}};
  }

  std::string Answer(const std::string& line, std::uint64_t line_number = 1) {
    return query::AnswerLine(engine_, line, line_number, options_);
  }

  // The error of a refusal; the answer must be strict UTF-8 JSON (parse throws otherwise).
  std::string Error(const std::string& line) {
    const json a = json::parse(Answer(line));
    EXPECT_FALSE(a.at("ok").get<bool>()) << line.substr(0, 200);
    return a.contains("error") ? a["error"].get<std::string>() : "(no error)";
  }

  // A two-sketch query with one pick whose `field` is replaced by the literal `value`.
  std::string PickQuery(const std::string& field, const std::string& value) {
    json pick = {{"sketch", 0}, {"motion", "1"}, {"frame", 10}, {"view", 3}};
    pick[field] = "@";
    json q = {{"id", 9},
              {"sketches", json::array({JointsSketch(6), JointsSketch(8)})},
              {"picks", json::array({pick})}};
    std::string line = q.dump();
    const std::size_t at = line.find("\"@\"");
    return line.replace(at, 3, value);
  }

  Bundle bundle_;
  Engine engine_;
  query::Options options_;
};

TEST_F(QueryLimits, NumberBeyondDoubleIsOneRefusalNotAnAbort) {
  EXPECT_EQ(Answer(R"({"id": 1, "sketches": [{"joints": {"Head": [1e400, 2]}}]})", 3),
            R"({"id":null,"ok":false,"error":"line 3: invalid JSON: )"
            R"([json.exception.out_of_range.406] number overflow parsing '1e400'"})");
}

TEST_F(QueryLimits, NonUtf8ByteIsReplacedInTheAnswer) {
  const std::string error = Error("{\"id\":\"caf\xe9\",\"sketches\":[]}");
  EXPECT_EQ(error.rfind("line 1: invalid JSON: ", 0), 0u) << error;
  // The parser quotes what it read; the invalid byte comes back as U+FFFD.
  EXPECT_NE(error.find("caf\xEF\xBF\xBD"), std::string::npos) << error;
  EXPECT_EQ(error.find('\xe9'), std::string::npos);
}

TEST_F(QueryLimits, DeepNestingIsRefusedBeforeParsing) {
  const std::string deep = "{\"id\":" + std::string(70000, '[') + std::string(70000, ']') +
                           ",\"sketches\":[]}";
  EXPECT_EQ(Answer(deep, 5),
            R"j({"id":null,"ok":false,"error":"line 5: nesting deeper than 64 levels (--max-depth)"})j");
  // Exactly at the limit is answered: query, sketches, sketch, joints, point = 5 levels, the id
  // adds its own inside the query object.
  options_.limits.max_depth = 8;
  const json sketches = json::array({JointsSketch(3)});
  auto nested_id = [&](int levels) {
    return "{\"id\":" + std::string(levels, '[') + "7" + std::string(levels, ']') +
           ",\"sketches\":" + sketches.dump() + "}";
  };
  const json ok = json::parse(Answer(nested_id(7)));
  EXPECT_TRUE(ok["ok"].get<bool>()) << ok.dump();
  EXPECT_EQ(ok["id"].dump(), "[[[[[[[7]]]]]]]");
  EXPECT_EQ(Error(nested_id(8)), "line 1: nesting deeper than 8 levels (--max-depth)");
}

TEST_F(QueryLimits, NestingDepthSkipsStringsAndEscapes) {
  EXPECT_EQ(query::NestingDepth(R"({"a": "[[[{\"]]"})"), 1u);
  EXPECT_EQ(query::NestingDepth(R"(["\\", [1, {"b": []}]])"), 4u);
  EXPECT_EQ(query::NestingDepth("]]]] not json"), 0u);
  EXPECT_EQ(query::NestingDepth(""), 0u);
}

TEST_F(QueryLimits, InvalidJsonThenAValidQueryAreBothAnswered) {
  EXPECT_EQ(Error("{\"id\": 4, \"sketches\": [").rfind("line 1: invalid JSON: ", 0), 0u);
  const json ok = json::parse(Answer(json{{"id", 4}, {"sketches", json::array({JointsSketch(2)})}}.dump()));
  EXPECT_TRUE(ok["ok"].get<bool>()) << ok.dump();
}

TEST_F(QueryLimits, OverlongLineIsRefused) {
  options_.limits.max_line_bytes = 10;
  EXPECT_EQ(Answer(R"({"id": 12345678})", 2),
            R"j({"id":null,"ok":false,"error":"line 2: longer than 10 bytes (--max-line-bytes); skipped"})j");
  EXPECT_EQ(query::AnswerOverlongLine(7, options_),
            R"j({"id":null,"ok":false,"error":"line 7: longer than 10 bytes (--max-line-bytes); skipped"})j");
}

TEST_F(QueryLimits, StrokeAndPointCountsAreBounded) {
  options_.limits.max_strokes = 3;
  options_.limits.max_points = 5;
  EXPECT_EQ(Error(R"({"sketches": [{"strokes": [[[0, 0], [0, 100]], [[0, 0]], [[1, 1]], [[2, 2]]]}]})"),
            "sketch 1: \"strokes\" has 4 strokes, over the limit of 3 (--max-strokes)");
  const json long_stroke =
      json::parse(R"({"strokes": [[[0, 0]], [[0, 0], [1, 1], [2, 2], [3, 3], [4, 4], [5, 5]]]})");
  EXPECT_EQ(Error(json{{"sketches", json::array({JointsSketch(1), long_stroke})}}.dump()),
            "sketch 2: stroke 2 has 6 points, over the limit of 5 (--max-points)");
  // The default is the labeller's own bound.
  EXPECT_EQ(query::Limits{}.max_points, kMaxStrokeInputPoints);
  EXPECT_EQ(query::Limits{}.max_line_bytes, std::size_t{4} << 20);
  EXPECT_EQ(query::Limits{}.max_depth, 64);
  EXPECT_EQ(query::Limits{}.max_strokes, 64);
}

TEST_F(QueryLimits, AbsurdJointCoordinatesAreRefused) {
  // Before: a pelvis at x = 1e308 (finite) was answered ok, with ordinary-looking candidates.
  for (const char* value : {"1e308", "-1000001"}) {
    json sketch = JointsSketch(4);
    std::string line = json{{"sketches", json::array({sketch})}}.dump();
    const std::string pelvis = "\"Pelvis\":[";
    line.replace(line.find(pelvis) + pelvis.size(), line.find(',', line.find(pelvis)) -
                                                        line.find(pelvis) - pelvis.size(),
                 value);
    EXPECT_EQ(Error(line),
              "sketch 1: joint Pelvis must be [x, y] with finite numbers within +-1000000 pixels")
        << line;
  }
}

TEST_F(QueryLimits, PickIntegersOutOfRangeAreRefusedByName) {
  const json ok = json::parse(Answer(PickQuery("frame", "10")));
  ASSERT_TRUE(ok["ok"].get<bool>()) << ok.dump();
  // Before: get<int>() wrapped 2^32 to 0, 2^63 to 0 and 2^32 + 3 to 3, and answered ok.
  EXPECT_EQ(Error(PickQuery("sketch", "4294967296")),
            "pick 1: \"sketch\" must be an integer in 0..1");
  EXPECT_EQ(Error(PickQuery("frame", "9223372036854775808")),
            "pick 1: \"frame\" must be an integer in 0..2147483647");
  EXPECT_EQ(Error(PickQuery("frame", "4294967306")),
            "pick 1: \"frame\" must be an integer in 0..2147483647");
  EXPECT_EQ(Error(PickQuery("view", "4294967299")), "pick 1: \"view\" must be an integer in 1..8");
  EXPECT_EQ(Error(PickQuery("frame", "-10")),
            "pick 1: \"frame\" must be an integer in 0..2147483647");
  EXPECT_EQ(Error(PickQuery("frame", "1e12")),
            "pick 1: \"frame\" must be an integer in 0..2147483647");
  EXPECT_EQ(Error(PickQuery("frame", "10.0")),
            "pick 1: \"frame\" must be an integer in 0..2147483647");
  EXPECT_EQ(Error(PickQuery("view", "0")), "pick 1: \"view\" must be an integer in 1..8");
  EXPECT_EQ(Error(PickQuery("sketch", "\"0\"")), "pick 1: \"sketch\" must be an integer in 0..1");
  EXPECT_EQ(Error(PickQuery("motion", "7")),
            "a pick is {\"sketch\": i, \"motion\": id, \"frame\": f, \"view\": v}");
}

TEST_F(QueryLimits, MoreThanEightPicksAreRefused) {
  const json pick = {{"sketch", 0}, {"motion", "1"}, {"frame", 10}, {"view", 3}};
  json eight = json::array(), many = json::array();
  for (int i = 0; i < 8; ++i) eight.push_back(pick);
  for (int i = 0; i < 513; ++i) many.push_back(pick);
  const json two = json::array({JointsSketch(6), JointsSketch(8)});
  const json ok = json::parse(Answer(json{{"sketches", two}, {"picks", eight}}.dump()));
  EXPECT_TRUE(ok["ok"].get<bool>()) << ok.dump();
  EXPECT_EQ(Error(json{{"sketches", two}, {"picks", many}}.dump()),
            "\"picks\" has 513: a sequence has at most 8 picks");
  // One sketch used to ignore its picks and answer ok, however many there were.
  EXPECT_EQ(Error(json{{"sketches", json::array({JointsSketch(6)})}, {"picks", many}}.dump()),
            "\"picks\" has 513: a sequence has at most 8 picks");
}

// Feeds `input` through a pipe from another thread, as standard input would arrive.
class PipeFeeder {
 public:
  explicit PipeFeeder(std::string input) : input_(std::move(input)) {
    EXPECT_EQ(::pipe(fds_), 0);
    writer_ = std::thread([this] {
      std::size_t done = 0;
      while (done < input_.size()) {
        const ssize_t n = ::write(fds_[1], input_.data() + done, input_.size() - done);
        if (n <= 0) break;
        done += static_cast<std::size_t>(n);
      }
      ::close(fds_[1]);
    });
  }
  ~PipeFeeder() {
    writer_.join();
    ::close(fds_[0]);
  }
  int fd() const { return fds_[0]; }

 private:
  std::string input_;
  int fds_[2] = {-1, -1};
  std::thread writer_;
};

TEST(LineReader, SkipsAnOverlongLineWithoutStoringIt) {
  using Got = query::LineReader::Got;
  PipeFeeder feed(std::string(3 << 20, 'x') + "\n{}\n\nabcd\nabcde\nlast");
  query::LineReader reader(feed.fd(), 4);
  std::string line = "stale";
  ASSERT_EQ(reader.Next(&line), Got::kTooLong);
  EXPECT_EQ(reader.line_number(), 1u);
  EXPECT_EQ(line, "");
  ASSERT_EQ(reader.Next(&line), Got::kLine);
  EXPECT_EQ(line, "{}");
  EXPECT_EQ(reader.line_number(), 2u);
  ASSERT_EQ(reader.Next(&line), Got::kLine);
  EXPECT_EQ(line, "");
  ASSERT_EQ(reader.Next(&line), Got::kLine);
  EXPECT_EQ(line, "abcd");  // exactly the bound
  ASSERT_EQ(reader.Next(&line), Got::kTooLong);
  EXPECT_EQ(reader.line_number(), 5u);
  ASSERT_EQ(reader.Next(&line), Got::kLine);  // a last line without '\n'
  EXPECT_EQ(line, "last");
  EXPECT_EQ(reader.line_number(), 6u);
  EXPECT_EQ(reader.Next(&line), Got::kEnd);
  EXPECT_EQ(reader.Next(&line), Got::kEnd);
}

TEST(LineReader, AnOverlongLastLineEndsTheInput) {
  using Got = query::LineReader::Got;
  PipeFeeder feed("ok\n" + std::string(200000, '['));
  query::LineReader reader(feed.fd(), 1000);
  std::string line;
  ASSERT_EQ(reader.Next(&line), Got::kLine);
  EXPECT_EQ(line, "ok");
  ASSERT_EQ(reader.Next(&line), Got::kTooLong);
  EXPECT_LE(line.capacity(), 1000u + 64 * 1024);
  EXPECT_EQ(reader.Next(&line), Got::kEnd);
}

TEST(LineReader, ReportsAReadError) {
  query::LineReader reader(-1, 100);
  std::string line;
  EXPECT_EQ(reader.Next(&line), query::LineReader::Got::kError);
  EXPECT_EQ(reader.error_number(), EBADF);
}

}  // namespace
}  // namespace sketchmo
