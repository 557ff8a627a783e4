// SPDX-License-Identifier: MIT
#include "firmware_app/app/engine_retriever.h"

#include <algorithm>

namespace sketchmo::kiosk {

QueryStatus EngineRetriever::Prepare(const Posture2D& sketch, SketchQuery* out) {
  return engine_->PrepareQuery(sketch, out);
}

int EngineRetriever::Candidates(const SketchQuery& query, std::span<Candidate> out) {
  QueryOptions options;
  options.top_k = static_cast<int>(std::min<std::size_t>(out.size(), kMaxTopK));
  return engine_->QueryPosture(query, options, out);
}

int EngineRetriever::Sequence(std::span<const SketchQuery> sketches, std::span<const Pick> picks,
                              std::span<SequenceMatch> out, QueryStatus* status) {
  SequenceOptions options;
  options.top_k = static_cast<int>(std::min<std::size_t>(out.size(), kMaxTopK));
  return engine_->QuerySequence(sketches, picks, options, scratch_, out, status);
}

int EngineRetriever::Provisional(const Posture2D& sketch, std::uint16_t known_joints,
                                 std::span<Candidate> out) {
  return partial_ ? partial_->Query(sketch, known_joints, out) : 0;
}

}  // namespace sketchmo::kiosk
