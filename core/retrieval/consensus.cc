// SPDX-License-Identifier: MIT
#include "core/retrieval/consensus.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "core/sketch/sketch.h"

namespace sketchmo {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool Holds(std::span<const int> written, int value) {
  return std::find(written.begin(), written.end(), value) != written.end();
}

bool MotionTaken(std::span<const ConsensusItem> items, std::span<const int> written, int motion) {
  for (int i : written)
    if (items[static_cast<std::size_t>(i)].motion == motion) return true;
  return false;
}

}  // namespace

double PoseDistanceSq(const PoseShape& a, const PoseShape& b) {
  const double norms = a.xx + a.yy + a.zz + b.xx + b.yy + b.zz;
  double best = kInf;
  for (int l = 0; l < kFitLabellings; ++l) {
    // The turn about Y that maps b onto a best: with c = sum (bx ax + bz az) and
    // s = sum (bx az - bz ax), the largest sum of dot products over the angle is |(c, s)|.
    double c = 0, s = 0, yy = 0;
    for (int j = 0; j < kJointCount; ++j) {
      const double* pa = &a.p[static_cast<std::size_t>(3 * j)];
      const double* pb = &b.p[static_cast<std::size_t>(3 * kLabellingJoint[l][j])];
      c += pb[0] * pa[0] + pb[2] * pa[2];
      s += pb[0] * pa[2] - pb[2] * pa[0];
      yy += pb[1] * pa[1];
    }
    best = std::min(best, norms - 2 * (std::sqrt(c * c + s * s) + yy));
  }
  const double h = 0.5 * (a.height + b.height);
  if (!(h > 0)) return kInf;
  return std::max(0.0, best) / kJointCount / (h * h);
}

double ConsensusSigma(float best, const ConsensusParams& params) {
  const double sigma = std::min(params.sigma, params.sigma_per_fit * static_cast<double>(best));
  return sigma > 0 ? sigma : 0;
}

float ConsensusFitBound(float best, const ConsensusParams& params) {
  const double sigma = ConsensusSigma(best, params);
  if (!(sigma > 0) || !(params.min_weight > 0 && params.min_weight < 1)) return best;
  const double b = static_cast<double>(best);
  return static_cast<float>(
      std::sqrt(b * b + 2 * sigma * sigma * std::log(1 / params.min_weight)));
}

int ConsensusOrder(std::span<const ConsensusItem> items, int k, bool distinct_motions,
                   const ConsensusParams& params, std::span<int> order) {
  const int n = static_cast<int>(items.size());
  k = std::min({k, n, static_cast<int>(order.size())});
  if (k <= 0) return 0;
  int written = 0;
  auto taken = [&](int i) {
    const std::span<const int> so_far(order.data(), static_cast<std::size_t>(written));
    const int motion = items[static_cast<std::size_t>(i)].motion;
    return Holds(so_far, i) || (distinct_motions && MotionTaken(items, so_far, motion));
  };

  // The plausible items: a prefix, since the items are sorted by fit.
  int m = 0;
  const double sigma = ConsensusSigma(items[0].fine, params);
  if (sigma > 0) {
    const float bound = ConsensusFitBound(items[0].fine, params);
    while (m < std::min(n, kMaxConsensus) && items[static_cast<std::size_t>(m)].fine <= bound) ++m;
  }
  if (m > 1) {
    std::array<double, kMaxConsensus> weight, cover, raw;
    std::array<std::array<float, kMaxConsensus>, kMaxConsensus> dist;
    const double f0 = items[0].fine, two_var = 2 * sigma * sigma;
    for (int j = 0; j < m; ++j) {
      const double f = items[static_cast<std::size_t>(j)].fine;
      weight[j] = raw[j] = std::exp(-(f * f - f0 * f0) / two_var);
      cover[j] = kInf;
      dist[j][j] = 0;
      for (int i = 0; i < j; ++i)
        dist[i][j] = dist[j][i] = static_cast<float>(PoseDistanceSq(
            *items[static_cast<std::size_t>(i)].shape, *items[static_cast<std::size_t>(j)].shape));
    }
    if (params.one_vote_per_motion) {
      // A motion's items share the weight of its best one, so that a motion that repeats a
      // posture (a walk's cycles) does not outvote a motion that holds it once.
      for (int j = 0; j < m; ++j) {
        const int motion = items[static_cast<std::size_t>(j)].motion;
        double sum = 0, top = 0;
        for (int i = 0; i < m; ++i) {
          if (items[static_cast<std::size_t>(i)].motion != motion) continue;
          sum += raw[i];
          top = std::max(top, raw[i]);
        }
        weight[j] = raw[j] * top / sum;
      }
    }
    // Greedy: each step takes the item that most lowers the expected squared error of the
    // nearest chosen item; the first step is the least expected error itself. Ties go to the
    // better fit (the lower index).
    while (written < k) {
      int best = -1;
      double best_risk = kInf;
      for (int c = 0; c < m; ++c) {
        if (taken(c)) continue;
        double risk = 0;
        for (int j = 0; j < m; ++j) risk += weight[j] * std::min<double>(cover[j], dist[c][j]);
        if (risk < best_risk) {
          best_risk = risk;
          best = c;
        }
      }
      if (best < 0) break;
      order[static_cast<std::size_t>(written++)] = best;
      for (int j = 0; j < m; ++j) cover[j] = std::min<double>(cover[j], dist[best][j]);
    }
  }
  // The rest in fit order.
  for (int i = 0; i < n && written < k; ++i)
    if (!taken(i)) order[static_cast<std::size_t>(written++)] = i;
  return written;
}

}  // namespace sketchmo
