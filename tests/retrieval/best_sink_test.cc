// SPDX-License-Identifier: MIT
// BestSink (core/retrieval/best_sink.h) against a plain reference: sort every offer by the
// sink's strict order, then walk it greedily, keeping an offer when its key is new and its
// motion has fewer than `cap` entries, until k are kept. The sink must keep the same entries
// in the same order, whatever order the offers come in, for every key kind, with and without
// a cap, with ties, duplicates and evictions.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>
#include <vector>

#include "core/retrieval/best_sink.h"

namespace sketchmo {
namespace {

using Sink = detail::BestSink<256>;
using detail::SinkKey;

struct Offer {
  float d2;
  std::uint32_t point;
  int labelling;
};

std::int64_t KeyOf(SinkKey key, std::uint32_t point, const std::vector<std::int32_t>& motion) {
  if (key == SinkKey::kMotion) return motion[point];
  if (key == SinkKey::kKeypose) return point / kViewCount;
  return point;
}

std::vector<Offer> Reference(std::vector<Offer> offers, int k, SinkKey key, int cap,
                             const std::vector<std::int32_t>& motion) {
  std::sort(offers.begin(), offers.end(), [](const Offer& a, const Offer& b) {
    if (a.d2 != b.d2) return a.d2 < b.d2;
    if (a.point != b.point) return a.point < b.point;
    return a.labelling < b.labelling;
  });
  std::set<std::int64_t> keys;
  std::map<int, int> per_motion;
  std::vector<Offer> kept;
  for (const Offer& o : offers) {
    if (static_cast<int>(kept.size()) == k) break;
    if (keys.count(KeyOf(key, o.point, motion))) continue;
    if (cap > 0 && per_motion[motion[o.point]] >= cap) continue;
    keys.insert(KeyOf(key, o.point, motion));
    ++per_motion[motion[o.point]];
    kept.push_back(o);
  }
  return kept;
}

// One trial's sink and offers: up to 3000 points in motions that own runs of key postures, as
// in a bundle; the key kind by trial number, a cap on odd trials; few distinct distances, so
// ties are common, and every point offered up to 4 times.
struct Trial {
  std::vector<std::int32_t> motion;
  SinkKey key;
  int k, cap;
  std::vector<Offer> offers;
};
Trial RandomTrial(std::mt19937& rng, int trial) {
  Trial t;
  const int points = std::uniform_int_distribution<int>(1, 3000)(rng);
  const int motions = std::uniform_int_distribution<int>(1, 40)(rng);
  t.motion.resize(static_cast<std::size_t>(points));
  for (int p = 0; p < points; ++p)
    t.motion[static_cast<std::size_t>(p)] = (p / kViewCount) % motions;
  t.key = static_cast<SinkKey>(trial % 3);
  t.k = std::uniform_int_distribution<int>(1, 256)(rng);
  t.cap = trial % 2 ? std::uniform_int_distribution<int>(1, 8)(rng) : 0;
  const int levels = std::uniform_int_distribution<int>(1, 50)(rng);
  const int count = std::uniform_int_distribution<int>(0, 2000)(rng);
  for (int i = 0; i < count; ++i) {
    t.offers.push_back(
        {static_cast<float>(std::uniform_int_distribution<int>(0, levels)(rng)),
         static_cast<std::uint32_t>(std::uniform_int_distribution<int>(0, points - 1)(rng)),
         std::uniform_int_distribution<int>(0, 3)(rng)});
  }
  return t;
}

TEST(BestSink, KeepsWhatTheGreedyReferenceKeepsInAnyOrder) {
  std::mt19937 rng(5);
  int checked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Trial t = RandomTrial(rng, trial);
    const std::vector<std::int32_t>& motion = t.motion;
    const SinkKey key = t.key;
    const int k = t.k, cap = t.cap;
    std::vector<Offer>& offers = t.offers;
    const std::vector<Offer> want = Reference(offers, k, key, cap, motion);
    for (int shuffle = 0; shuffle < 2; ++shuffle) {
      std::shuffle(offers.begin(), offers.end(), rng);
      Sink sink(k, key, motion.data(), cap);
      for (const Offer& o : offers) {
        // WorstDistSqFor never refuses what the sink would keep.
        const bool may_enter = o.d2 < sink.WorstDistSqFor(o.point);
        std::vector<Offer> before;
        for (int i = 0; i < sink.count() && !may_enter; ++i)
          before.push_back({sink.entry(i).d2, sink.entry(i).point, sink.entry(i).labelling});
        sink.set_labelling(o.labelling);
        sink.Add(o.d2, o.point);
        if (!may_enter) {  // refused: nothing changed
          ASSERT_EQ(sink.count(), static_cast<int>(before.size()));
          for (int i = 0; i < sink.count(); ++i) {
            ASSERT_EQ(sink.entry(i).point, before[i].point);
            ASSERT_EQ(sink.entry(i).labelling, before[i].labelling);
          }
        }
      }
      ASSERT_EQ(sink.count(), static_cast<int>(want.size())) << "trial " << trial;
      for (int i = 0; i < sink.count(); ++i) {
        ASSERT_EQ(sink.entry(i).d2, want[i].d2) << "trial " << trial << " rank " << i;
        ASSERT_EQ(sink.entry(i).point, want[i].point) << "trial " << trial << " rank " << i;
        ASSERT_EQ(sink.entry(i).labelling, want[i].labelling) << "trial " << trial;
        ASSERT_EQ(sink.entry(i).motion, motion[want[i].point]);
      }
      if (!want.empty()) {
        const float kth = static_cast<int>(want.size()) == k
                              ? want.back().d2
                              : std::numeric_limits<float>::infinity();
        EXPECT_EQ(sink.KthDistSq(), kth);
      }
      ++checked;
    }
  }
  EXPECT_EQ(checked, 600);
}

TEST(BestSink, TwoSinksMergedKeepWhatOneKeeps) {
  // A split search's two parts (PostureIndex::SearchManySplit): each offer goes to one sink or
  // the other (some to both), an Empty() copy of the first; the merge keeps the reference's.
  std::mt19937 rng(6);
  for (int trial = 0; trial < 300; ++trial) {
    const Trial t = RandomTrial(rng, trial);
    const std::vector<Offer> want = Reference(t.offers, t.k, t.key, t.cap, t.motion);
    Sink first(t.k, t.key, t.motion.data(), t.cap);
    Sink second = first.Empty();
    for (const Offer& o : t.offers) {
      const int to = std::uniform_int_distribution<int>(0, 9)(rng);  // 0: both
      for (Sink* s : {&first, &second}) {
        if (to == 0 || (to % 2 == 1) == (s == &first)) {
          s->set_labelling(o.labelling);
          s->Add(o.d2, o.point);
        }
      }
    }
    first.Merge(second);
    ASSERT_EQ(first.count(), static_cast<int>(want.size())) << "trial " << trial;
    for (int i = 0; i < first.count(); ++i) {
      ASSERT_EQ(first.entry(i).d2, want[i].d2) << "trial " << trial << " rank " << i;
      ASSERT_EQ(first.entry(i).point, want[i].point) << "trial " << trial << " rank " << i;
      ASSERT_EQ(first.entry(i).labelling, want[i].labelling) << "trial " << trial;
    }
  }
}

}  // namespace
}  // namespace sketchmo
