// SPDX-License-Identifier: MIT
// Choosing among candidates that fit a sketch about equally well (RETRIEVAL.md, "Consensus").
//
// A drawing shows no depth, and a visitor's lines are off by a few percent of the body. So
// several key postures of the re-ranked pool often fit the sketch within that noise while
// differing in 3D (an arm reaching forward or back). Ordering them by fit alone picks one of
// them by chance. The consensus order picks first the candidate with the least expected
// squared 3D error to the posture drawn, each plausible candidate weighted by how likely its
// fit makes it (a Gaussian model of the fit's noise), then, greedily, the candidates that best
// cover what the ones already chosen leave out. Fixed-size and allocation-free.
#pragma once

#include <cstdint>
#include <span>

#include "core/retrieval/view_fit.h"

namespace sketchmo {

inline constexpr int kMaxConsensus = 64;  // plausible candidates compared pairwise, at most

struct ConsensusParams {
  // The fit's noise, in the fine measure's units (FitPosture: RMS joint distance plus half the
  // across-bone error, over body height). A candidate with fit f weighs
  // exp(-(f^2 - f0^2) / (2 sigma^2)) against the best fit f0. 0 turns the consensus off (the
  // order is the fit's). 0.015 since the bone term (0.0125 for the joint error alone); 0.02
  // ranked more sketches first but put a key posture 0.11 body heights from the one drawn
  // ahead of it in the clean demo session (RETRIEVAL.md, "Stage 2: across-bone error").
  double sigma = 0.015;
  // ... but never above this times the best fit: the best fit's residual bounds the drawing's
  // noise, so a sketch that some candidate fits exactly (a key posture queried by example) is
  // precise, and its exact match stays first.
  double sigma_per_fit = 0.5;
  // Candidates weighing less than this are not plausible: they neither vote nor get chosen by
  // the consensus (they may still fill the list after it, in fit order).
  double min_weight = 1e-3;
  // Each motion votes once: its plausible items share the weight of its best one.
  bool one_vote_per_motion = true;
};

// Mean squared 3D joint distance between two key postures over the square of their mean body
// height: each centred on its mean, `b` turned about the vertical axis and relabelled left /
// right (four labellings) to fit `a` best. Symmetric up to rounding.
double PoseDistanceSq(const PoseShape& a, const PoseShape& b);

// One candidate as the consensus sees it.
struct ConsensusItem {
  float fine;  // its fit to the sketch (ViewFit::error)
  int motion;
  const PoseShape* shape;
};

// `items` sorted by fit, best first (ties already broken by the caller). Writes to `order` the
// indices of at most `k` items, the consensus choices first, then the best-fitting of the
// rest; with `distinct_motions`, at most one item per motion. Returns how many were written.
// With sigma 0, or a single plausible item, the order is the fit's order.
int ConsensusOrder(std::span<const ConsensusItem> items, int k, bool distinct_motions,
                   const ConsensusParams& params, std::span<int> order);

// The noise assumed when the best fit is `best`: min(sigma, sigma_per_fit * best).
double ConsensusSigma(float best, const ConsensusParams& params);

// The weight ceiling's fit: items with fine above this (for the best fit `best`) weigh less
// than params.min_weight, so the caller need not fit them exactly. It grows with `best`.
float ConsensusFitBound(float best, const ConsensusParams& params);

}  // namespace sketchmo
