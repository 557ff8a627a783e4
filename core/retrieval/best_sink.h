// SPDX-License-Identifier: MIT
// Internal to core/retrieval: the fixed-capacity k-best list that every ranked query fills
// (the k-d tree's sink, the re-ranking stage, provisional candidates).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

#include "core/index/posture_index.h"
#include "core/projection/projection.h"
#include "core/retrieval/view_fit.h"

namespace sketchmo::detail {

// What a sink keeps one entry of: each point, each key posture, or each motion.
enum class SinkKey : std::uint8_t { kPoint, kKeypose, kMotion };

// Keeps the k nearest entries offered, sorted, one per key (at its best distance), and with a
// cap, at most `cap` per motion (so that k entries hold at least k / cap motions). Fixed
// capacity N, on the stack. Every entry it could take is nearer than WorstDistSq(), so a search
// that skips the rest stays exact.
//
// Entries are ordered by distance, then point, then labelling (Better), a strict order, so the
// result depends only on which entries are offered, not in which order: the k-d tree, the scan
// (all labellings in one pass) and the brute-force scan (labelling by labelling) agree even on
// ties. (The kept set is a greedy basis of a matroid, k entries with at most `cap` per motion;
// with distinct weights its online update gives the same basis in any order.)
template <int N>
class BestSink final : public ResultSink {
 public:
  struct Entry {
    float d2;  // the ranking distance, squared
    std::uint32_t point;
    int motion;
    int labelling;
    std::int64_t key;
    float descriptor_d2;  // the descriptor distance, squared (== d2 unless re-ranked)
    ViewFit fit;
  };

  BestSink(int k, SinkKey key, const std::int32_t* point_motion, int cap = 0)
      : k_(std::min(k, N)), key_(key), cap_(cap), point_motion_(point_motion) {}
  void set_labelling(int l) { labelling_ = l; }
  void SetQuery(int query) override { labelling_ = query; }

  static bool Better(const Entry& a, const Entry& b) {
    if (a.d2 != b.d2) return a.d2 < b.d2;
    if (a.point != b.point) return a.point < b.point;
    return a.labelling < b.labelling;
  }

  void Add(float d2, std::uint32_t point) override { Add(d2, point, false); }
  void Add(float d2, std::uint32_t point, bool is_new) {
    Offer({d2, point, point_motion_[point], labelling_, 0, d2, ViewFit{}}, is_new);
  }
  // The four labellings offer the same point up to four times, and a key posture or motion
  // comes in several points: each key is kept once, at its best. `is_new`: the caller knows
  // that the key is not held (no cap), which skips the scan for it.
  void Offer(Entry e, bool is_new = false) {
    e.key = key_ == SinkKey::kMotion    ? e.motion
            : key_ == SinkKey::kKeypose ? static_cast<std::int64_t>(e.point / kViewCount)
                                        : static_cast<std::int64_t>(e.point);
    int slot = count_;  // where the new entry would start before sifting up
    int same_motion = 0, motion_worst = -1;
    for (int i = 0; i < count_ && !is_new; ++i) {
      if (entry_[i].motion == e.motion) {
        ++same_motion;
        motion_worst = i;  // entries are sorted: the last one seen is the motion's worst
      }
      if (entry_[i].key != e.key) continue;
      if (!Better(e, entry_[i])) return;  // already there, at least as near
      slot = i;                          // replace it, then move it up
      same_motion = -1;                  // (the motion's count does not change)
      break;
    }
    if (slot == count_ && cap_ > 0 && same_motion >= cap_) {
      if (!Better(e, entry_[motion_worst])) return;  // the motion has cap nearer entries
      slot = motion_worst;
    }
    if (slot == count_) {
      if (count_ == k_) {
        if (!Better(e, entry_[k_ - 1])) return;
        slot = k_ - 1;  // evict the worst
      } else {
        ++count_;
      }
    }
    entry_[slot] = e;
    for (int i = slot; i > 0 && Better(entry_[i], entry_[i - 1]); --i)
      std::swap(entry_[i], entry_[i - 1]);
  }
  // The k-th distance (infinite until k entries are held). An entry at exactly that distance
  // may still enter (a lower point number wins the tie), so searches are asked for up to it.
  float KthDistSq() const {
    return count_ < k_ ? std::numeric_limits<float>::infinity() : entry_[k_ - 1].d2;
  }
  float WorstDistSq() const override {
    return std::nextafter(KthDistSq(), std::numeric_limits<float>::infinity());
  }

  int count() const { return count_; }
  const Entry& entry(int i) const { return entry_[i]; }

 private:
  int k_;
  SinkKey key_;
  int cap_;
  const std::int32_t* point_motion_;
  int labelling_ = 0;
  int count_ = 0;
  std::array<Entry, N> entry_;
};

}  // namespace sketchmo::detail
