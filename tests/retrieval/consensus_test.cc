// SPDX-License-Identifier: MIT
// The consensus order (core/retrieval/consensus.h): its 3D distance against a numerical search
// over the turn, its choices against a plain second implementation, and a depth-ambiguity case
// worked by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "core/retrieval/consensus.h"
#include "core/sketch/sketch.h"
#include "tests/retrieval/synthetic_bundle.h"

namespace sketchmo {
namespace {

// Turns `p` by `angle` about the vertical axis through (cx, cz), then moves it by `shift`.
Pose3D Turned(const Pose3D& p, double angle, double cx, double cz, Point3 shift) {
  Pose3D out = p;
  const double c = std::cos(angle), s = std::sin(angle);
  for (auto& q : out) {
    const double x = q.x - cx, z = q.z - cz;
    q = {cx + c * x - s * z + shift.x, q.y + shift.y, cz + s * x + c * z + shift.z};
  }
  return out;
}

Pose3D Relabelled(const Pose3D& p, int labelling) {
  Pose3D out;
  for (int j = 0; j < kJointCount; ++j) out[j] = p[kLabellingJoint[labelling][j]];
  return out;
}

double Height(const Pose3D& p) {
  auto d = [&](int a, int b) {
    return std::sqrt((p[a].x - p[b].x) * (p[a].x - p[b].x) + (p[a].y - p[b].y) * (p[a].y - p[b].y) +
                     (p[a].z - p[b].z) * (p[a].z - p[b].z));
  };
  return d(kHead, kNeck) + d(kNeck, kSpine) + d(kSpine, kPelvis) +
         0.5 * (d(kPelvis, kLKnee) + d(kLKnee, kLFoot) + d(kPelvis, kRKnee) + d(kRKnee, kRFoot));
}

// The reference distance: both poses centred on their means, b turned step by step over the
// circle (then the best step refined by golden section), every labelling, mean squared joint
// distance over the mean height squared.
double ReferenceDistanceSq(const Pose3D& a, const Pose3D& b) {
  auto centred = [](const Pose3D& p) {
    Point3 m{0, 0, 0};
    for (const auto& q : p)
      m = {m.x + q.x / kJointCount, m.y + q.y / kJointCount, m.z + q.z / kJointCount};
    Pose3D out = p;
    for (auto& q : out) q = {q.x - m.x, q.y - m.y, q.z - m.z};
    return out;
  };
  const Pose3D ca = centred(a);
  double best = 1e300;
  for (int l = 0; l < 4; ++l) {
    const Pose3D cb = Relabelled(centred(b), l);
    auto cost = [&](double t) {
      const Pose3D r = Turned(cb, t, 0, 0, {0, 0, 0});
      double sum = 0;
      for (int j = 0; j < kJointCount; ++j)
        sum += (r[j].x - ca[j].x) * (r[j].x - ca[j].x) + (r[j].y - ca[j].y) * (r[j].y - ca[j].y) +
               (r[j].z - ca[j].z) * (r[j].z - ca[j].z);
      return sum;
    };
    constexpr int kSteps = 36;  // the cost is a sinusoid of the angle: one minimum
    const double step = 2 * 3.14159265358979323846 / kSteps;
    int at = 0;
    for (int s = 1; s < kSteps; ++s)
      if (cost(s * step) < cost(at * step)) at = s;
    double lo = (at - 1) * step, hi = (at + 1) * step;
    for (int it = 0; it < 60; ++it) {
      const double m1 = lo + (hi - lo) * 0.381966, m2 = hi - (hi - lo) * 0.381966;
      (cost(m1) < cost(m2) ? hi : lo) = cost(m1) < cost(m2) ? m2 : m1;
    }
    best = std::min(best, cost(0.5 * (lo + hi)));
  }
  const double h = 0.5 * (Height(a) + Height(b));
  return best / kJointCount / (h * h);
}

PoseShape Shape(const Pose3D& p) {
  PoseShape s;
  PreparePoseShape(p, &s);
  return s;
}

TEST(PoseDistance, IsZeroForTheSamePoseTurnedMovedAndRelabelled) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 20; ++trial) {
    const Pose3D p = testing::RandomPose(rng);
    const Pose3D q = Relabelled(Turned(p, 0.3 * trial, 0.2, -0.4, {1.5, 0.25, -3}), trial % 4);
    EXPECT_NEAR(PoseDistanceSq(Shape(p), Shape(q)), 0, 1e-12) << trial;
  }
}

TEST(PoseDistance, EqualsANumericalSearchOverTheTurn) {
  std::mt19937 rng(2);
  for (int trial = 0; trial < 40; ++trial) {
    const Pose3D a = testing::RandomPose(rng), b = testing::RandomPose(rng);
    const double ref = ReferenceDistanceSq(a, b);
    const double got = PoseDistanceSq(Shape(a), Shape(b));
    EXPECT_GT(ref, 1e-4);
    EXPECT_NEAR(got, ref, 1e-9 * ref + 1e-15) << trial;
    EXPECT_NEAR(PoseDistanceSq(Shape(b), Shape(a)), got, 1e-12 * got) << "symmetric";
  }
}

// A plain second implementation of ConsensusOrder: weights written out, the risk of each
// choice recomputed from the whole chosen set.
// `dist` holds ReferenceDistanceSq of every pair.
std::vector<int> ReferenceOrder(const std::vector<float>& fine, const std::vector<int>& motion,
                                const std::vector<std::vector<double>>& dist, int k,
                                bool distinct, double sigma, double min_weight,
                                bool one_vote_per_motion) {
  const int n = static_cast<int>(fine.size());
  std::vector<int> plausible;
  std::vector<double> w(static_cast<std::size_t>(n), 0);
  for (int j = 0; j < n && j < kMaxConsensus; ++j) {
    w[j] = std::exp(-(double(fine[j]) * fine[j] - double(fine[0]) * fine[0]) / (2 * sigma * sigma));
    if (w[j] >= min_weight) plausible.push_back(j);
  }
  if (one_vote_per_motion) {
    // Each motion's plausible items share its best item's weight, in proportion to their own.
    std::vector<double> shared(w.size(), 0);
    for (int j : plausible) {
      double sum = 0, best = 0;
      for (int i : plausible)
        if (motion[i] == motion[j]) sum += w[i], best = std::max(best, w[i]);
      shared[j] = w[j] / sum * best;
    }
    w = shared;
  }
  std::vector<int> chosen;
  auto allowed = [&](int c) {
    for (int x : chosen)
      if (x == c || (distinct && motion[x] == motion[c])) return false;
    return true;
  };
  while (plausible.size() > 1 && static_cast<int>(chosen.size()) < k) {
    int best = -1;
    double best_risk = 1e300;
    for (int c : plausible) {
      if (!allowed(c)) continue;
      double risk = 0;
      for (int j : plausible) {
        double nearest = dist[c][j];
        for (int s : chosen) nearest = std::min(nearest, dist[s][j]);
        risk += w[j] * nearest;
      }
      if (risk < best_risk) best_risk = risk, best = c;
    }
    if (best < 0) break;
    chosen.push_back(best);
  }
  for (int i = 0; i < n && static_cast<int>(chosen.size()) < k; ++i)
    if (allowed(i)) chosen.push_back(i);
  return chosen;
}

TEST(ConsensusOrder, EqualsThePlainReference) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> spread(0, 0.04f);
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 3 + trial % 20;
    std::vector<Pose3D> poses;
    std::vector<float> fine;
    std::vector<int> motion;
    float f = trial % 4 == 1 ? 0.005f : 0.03f;  // some best fits cap the noise (sigma_per_fit)
    // A few base poses, each with near copies, so that plausible items cluster in 3D.
    std::vector<Pose3D> bases = {testing::RandomPose(rng), testing::RandomPose(rng),
                                 testing::RandomPose(rng)};
    std::uniform_real_distribution<double> wiggle(-0.03, 0.03);
    for (int i = 0; i < n; ++i) {
      Pose3D p = bases[static_cast<std::size_t>(rng() % 3)];
      for (auto& q : p) q = {q.x + wiggle(rng), q.y + wiggle(rng), q.z + wiggle(rng)};
      poses.push_back(p);
      f += spread(rng) * (trial % 3 == 0 ? 0.3f : 1.0f);
      fine.push_back(f);
      motion.push_back(static_cast<int>(rng() % 5));
    }
    std::vector<PoseShape> shapes;
    for (const auto& p : poses) shapes.push_back(Shape(p));
    std::vector<std::vector<double>> dist(static_cast<std::size_t>(n), std::vector<double>(n));
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) dist[i][j] = i == j ? 0 : ReferenceDistanceSq(poses[i], poses[j]);
    std::vector<ConsensusItem> items;
    for (int i = 0; i < n; ++i) items.push_back({fine[i], motion[i], &shapes[i]});
    for (bool distinct : {true, false}) {
      for (double sigma : {0.0, 0.01, 0.015, 0.04}) {
        ConsensusParams params;
        params.sigma = sigma;
        params.one_vote_per_motion = trial % 2 == 0;
        const int k = 1 + trial % 6;
        std::vector<int> order(static_cast<std::size_t>(k), -1);
        const int got = ConsensusOrder(items, k, distinct, params, order);
        order.resize(static_cast<std::size_t>(got));
        std::vector<int> want =
            sigma > 0 ? ReferenceOrder(fine, motion, dist, k, distinct,
                                       std::min(sigma, params.sigma_per_fit * fine[0]),
                                       params.min_weight, params.one_vote_per_motion)
                      : ReferenceOrder(fine, motion, dist, k, distinct, 1e-9, 0.5, false);
        EXPECT_EQ(order, want) << "trial " << trial << " sigma " << sigma
                               << " distinct " << distinct;
      }
    }
  }
}

TEST(ConsensusOrder, PicksTheInterpretationMostCandidatesAgreeOn) {
  // Worked by hand: A fits best, but B and C fit almost as well and are nearly the same 3D
  // posture, far from A (say, the arm forward, not back). The consensus puts B first (C is a
  // near copy of it, so B's expected error is least), then A, which covers what B leaves out;
  // C adds nothing and comes last. By fit alone the order is A, B, C.
  std::mt19937 rng(4);
  const Pose3D a = testing::RandomPose(rng), b = testing::RandomPose(rng);
  Pose3D c = b;
  c[kLHand].x += 0.01;
  ASSERT_GT(PoseDistanceSq(Shape(a), Shape(b)), 0.005);
  const std::vector<PoseShape> shapes = {Shape(a), Shape(b), Shape(c)};
  // At sigma 0.0125 B and C weigh exp(-(f^2 - 0.05^2) / (2 sigma^2)) = 0.85 and 0.72 against
  // A's 1: A's expected error is (0.85 + 0.72) d(A, B)^2, B's about 1 x d(A, B)^2.
  const std::vector<ConsensusItem> items = {
      {0.050f, 0, &shapes[0]}, {0.0505f, 1, &shapes[1]}, {0.051f, 2, &shapes[2]}};
  std::array<int, 3> order{};
  ConsensusParams on;
  ASSERT_EQ(ConsensusOrder(items, 3, true, on, order), 3);
  EXPECT_EQ(order, (std::array<int, 3>{1, 0, 2}));
  ConsensusParams off;
  off.sigma = 0;
  ASSERT_EQ(ConsensusOrder(items, 3, true, off, order), 3);
  EXPECT_EQ(order, (std::array<int, 3>{0, 1, 2}));
  // A far better fit is not outvoted: B and C weigh exp(-(0.09^2 - 0.05^2) / (2 * 0.0125^2))
  // ~ 2e-8 each, below min_weight, so they are not plausible.
  const std::vector<ConsensusItem> clear = {
      {0.050f, 0, &shapes[0]}, {0.090f, 1, &shapes[1]}, {0.091f, 2, &shapes[2]}};
  ASSERT_EQ(ConsensusOrder(clear, 3, true, on, order), 3);
  EXPECT_EQ(order, (std::array<int, 3>{0, 1, 2}));
}

TEST(ConsensusOrder, AnExactFitStaysFirst) {
  // A sketch that one candidate fits exactly is precise (the noise is capped at
  // sigma_per_fit x the best fit), so near candidates do not outvote it.
  std::mt19937 rng(6);
  const Pose3D a = testing::RandomPose(rng), b = testing::RandomPose(rng);
  Pose3D c = b;
  c[kLHand].x += 0.01;
  const std::vector<PoseShape> shapes = {Shape(a), Shape(b), Shape(c)};
  std::array<int, 3> order{};
  for (float best : {0.0f, 0.001f}) {
    const std::vector<ConsensusItem> items = {
        {best, 0, &shapes[0]}, {0.004f, 1, &shapes[1]}, {0.005f, 2, &shapes[2]}};
    ASSERT_EQ(ConsensusOrder(items, 3, true, ConsensusParams{}, order), 3);
    EXPECT_EQ(order, (std::array<int, 3>{0, 1, 2})) << best;
  }
  EXPECT_EQ(ConsensusSigma(0.0f, ConsensusParams{}), 0.0);
  EXPECT_DOUBLE_EQ(ConsensusSigma(0.01f, ConsensusParams{}), 0.5 * double(0.01f));
  EXPECT_DOUBLE_EQ(ConsensusSigma(0.2f, ConsensusParams{}), ConsensusParams{}.sigma);
}

TEST(ConsensusOrder, KeepsOneItemPerMotionAndStopsAtTheItems) {
  std::mt19937 rng(5);
  std::vector<PoseShape> shapes;
  for (int i = 0; i < 4; ++i) shapes.push_back(Shape(testing::RandomPose(rng)));
  const std::vector<ConsensusItem> items = {
      {0.05f, 7, &shapes[0]},
      {0.051f, 7, &shapes[1]},
      {0.052f, 3, &shapes[2]},
      {0.2f, 7, &shapes[3]}};
  std::array<int, 8> order{};
  const int n = ConsensusOrder(items, 8, true, ConsensusParams{}, order);
  ASSERT_EQ(n, 2);
  EXPECT_NE(items[order[0]].motion, items[order[1]].motion);
  EXPECT_EQ(ConsensusOrder(items, 8, false, ConsensusParams{}, order), 4);
  EXPECT_EQ(ConsensusOrder({}, 4, true, ConsensusParams{}, order), 0);
}

}  // namespace
}  // namespace sketchmo
