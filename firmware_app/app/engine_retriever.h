// SPDX-License-Identifier: MIT
// The kiosk's Retriever (firmware_app/flow/flow.h): the flow's searches answered by an Engine
// over the loaded bundle, with the kiosk's query options.
#pragma once

#include "core/retrieval/retrieval.h"
#include "firmware_app/flow/flow.h"

namespace sketchmo::kiosk {

class EngineRetriever final : public Retriever {
 public:
  explicit EngineRetriever(Engine* engine) : engine_(engine) {}
  QueryStatus Prepare(const Posture2D& sketch, SketchQuery* out) override;
  int Candidates(const SketchQuery& query, std::span<Candidate> out) override;
  int Sequence(std::span<const SketchQuery> sketches, std::span<const Pick> picks,
               std::span<SequenceMatch> out, QueryStatus* status) override;

 private:
  Engine* engine_;
};

}  // namespace sketchmo::kiosk
