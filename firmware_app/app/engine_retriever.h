// SPDX-License-Identifier: MIT
// The kiosk's Retriever (firmware_app/flow/flow.h): the flow's searches answered by an Engine
// over the loaded bundle, with the kiosk's query options.
#pragma once

#include "core/retrieval/partial.h"
#include "core/retrieval/retrieval.h"
#include "firmware_app/flow/flow.h"

namespace sketchmo::kiosk {

class EngineRetriever final : public Retriever {
 public:
  // `engine` must be initialised: its scratch is made here, once. `partial` (may be null:
  // no provisional candidates) must be initialised too.
  EngineRetriever(const Engine* engine, const PartialMatcher* partial)
      : engine_(engine), partial_(partial), scratch_(engine->MakeScratch()) {}
  QueryStatus Prepare(const Posture2D& sketch, SketchQuery* out) override;
  int Candidates(const SketchQuery& query, std::span<Candidate> out) override;
  int Sequence(std::span<const SketchQuery> sketches, std::span<const Pick> picks,
               std::span<SequenceMatch> out, QueryStatus* status) override;
  int Provisional(const Posture2D& sketch, std::uint16_t known_joints,
                  std::span<Candidate> out) override;

 private:
  const Engine* engine_;
  const PartialMatcher* partial_;
  QueryScratch scratch_;
};

}  // namespace sketchmo::kiosk
