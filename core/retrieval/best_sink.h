// SPDX-License-Identifier: MIT
// Internal to core/retrieval: the fixed-capacity k-best list that every ranked query fills
// (the k-d tree's sink, the re-ranking stage, provisional candidates).
#pragma once

#include <algorithm>
#include <array>
#include <bit>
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
      : k_(std::clamp(k, 0, N)), key_(key), cap_(cap), point_motion_(point_motion) {}
  void set_labelling(int l) { labelling_ = l; }
  void SetQuery(int query) override { labelling_ = query; }

  static bool Better(const Entry& a, const Entry& b) {
    if (a.d2 != b.d2) return a.d2 < b.d2;
    if (a.point != b.point) return a.point < b.point;
    return a.labelling < b.labelling;
  }

  void Add(float d2, std::uint32_t point) override {
    Offer({d2, point, point_motion_[point], labelling_, 0, d2, ViewFit{}});
  }
  // The four labellings offer the same point up to four times, and a key posture or motion
  // comes in several points: each key is kept once, at its best. Entries stay in their slots;
  // `order_` ranks the slots, and two small hash tables find a key's slot and count a motion's
  // entries, so an offer costs O(1) lookups plus a shift of 2-byte slot numbers (a pool of 256
  // re-scanned its whole list on every offer before).
  void Offer(Entry e) {
    if (k_ == 0) return;
    // Not better than the k-th: it can neither replace its key's entry, nor its motion's
    // worst, nor the k-th itself (all of them are at most the k-th).
    if (count_ == k_ && !Better(e, slot_entry_[order_[k_ - 1]])) return;
    e.key = KeyOf(e.point, e.motion);
    const int held = slot_of_.Find(e.key);
    if (held >= 0) {
      if (!Better(e, slot_entry_[held])) return;  // already there, at least as near
      slot_entry_[held] = e;                      // (same key, so the same motion)
      SiftUp(PositionOf(held));
      return;
    }
    int pos;
    if (cap_ > 0 && motion_count_.Find(e.motion) >= cap_) {
      pos = count_ - 1;  // the motion has cap entries: the new one may replace its worst
      while (slot_entry_[order_[pos]].motion != e.motion) --pos;
      if (!Better(e, slot_entry_[order_[pos]])) return;
      Evict(pos);
    } else if (count_ == k_) {
      pos = k_ - 1;  // evict the worst (known to be worse than e)
      Evict(pos);
    } else {
      pos = count_;
      order_[pos] = static_cast<std::uint16_t>(count_);
      ++count_;
    }
    const int slot = order_[pos];
    slot_entry_[slot] = e;
    slot_of_.Set(e.key, slot);
    if (cap_ > 0) motion_count_.Set(e.motion, std::max(0, motion_count_.Find(e.motion)) + 1);
    SiftUp(pos);
  }
  // The k-th distance (infinite until k entries are held). An entry at exactly that distance
  // may still enter (a lower point number wins the tie), so searches are asked for up to it.
  float KthDistSq() const {
    return count_ < k_ ? std::numeric_limits<float>::infinity() : slot_entry_[order_[k_ - 1]].d2;
  }
  float WorstDistSq() const override {
    return std::nextafter(KthDistSq(), std::numeric_limits<float>::infinity());
  }

  float WorstDistSqFor(std::uint32_t point) const override {
    const int held = slot_of_.Find(KeyOf(point, point_motion_[point]));
    const float worst = WorstDistSq();
    if (held < 0) return worst;
    // An offer at the held distance may still win the tie (a lower point or labelling).
    const float tie = std::nextafter(slot_entry_[held].d2, std::numeric_limits<float>::infinity());
    return std::min(worst, tie);
  }

  int count() const { return count_; }
  const Entry& entry(int i) const { return slot_entry_[order_[i]]; }
  // Whether an entry of `point`'s key (the point, its key posture or its motion) is held.
  bool Holds(std::uint32_t point) const {
    return slot_of_.Find(KeyOf(point, point_motion_[point])) >= 0;
  }

  // An empty sink that keeps what this one keeps (k, key, cap), for the other part of a split
  // search (PostureIndex::SearchManySplit).
  BestSink Empty() const { return BestSink(k_, key_, point_motion_, cap_); }

  // Offers `other`'s entries: after a split search, this sink then holds what one sink
  // searching alone would. Why: the entries that may be kept together (at most k, one per key,
  // at most `cap` per motion; a key lies in one motion) are the independent sets of a laminar
  // matroid, and the sink holds the greedy basis G(S) of the set S offered, in any order (the
  // class comment). Let E be every (point, labelling) at its distance: one sink ends with G(E).
  // Let A and B be what the two parts offered their sinks. (1) An entry of G(E) is offered by
  // its part: a part skips only entries beyond some sink's k-th (its own, or the other's through
  // the shared worst: k entries held are independent, and G(E)'s k-th is no worse than any such
  // set's, by the greedy basis's optimality), or not nearer than its key's held entry (then not
  // in G(E)). (2) An entry of G(E) in A is in G(A): no better entries of E span it, so no better
  // ones of A. Hence G(E) lies in G(A) + G(B), and this sink, holding G(A) and offered G(B),
  // ends with G(A + G(B)): the greedy basis of a part of E that holds G(E), which is G(E).
  void Merge(const BestSink& other) {
    for (int i = 0; i < other.count(); ++i) Offer(other.entry(i));
  }

 private:
  // Open addressing with linear probing and backward-shift deletion, at most N keys in 2N or
  // more cells, so a probe run stays short and the table never fills.
  template <class Key>
  class SmallMap {
   public:
    SmallMap() { used_.fill(false); }
    int Find(Key key) const {
      for (std::size_t i = Home(key); used_[i]; i = (i + 1) & kMask)
        if (key_[i] == key) return value_[i];
      return -1;
    }
    void Set(Key key, int value) {
      std::size_t i = Home(key);
      while (used_[i] && key_[i] != key) i = (i + 1) & kMask;
      used_[i] = true;
      key_[i] = key;
      value_[i] = static_cast<std::int16_t>(value);
    }
    void Erase(Key key) {
      std::size_t i = Home(key);
      while (used_[i] && key_[i] != key) i = (i + 1) & kMask;
      if (!used_[i]) return;
      // Pull later cells of the run back into the hole, unless they already sit at or after
      // their home position on the way to the hole (Knuth's algorithm R).
      for (std::size_t j = (i + 1) & kMask; used_[j]; j = (j + 1) & kMask) {
        const std::size_t home = Home(key_[j]);
        const bool stays = i <= j ? (i < home && home <= j) : (i < home || home <= j);
        if (stays) continue;
        key_[i] = key_[j];
        value_[i] = value_[j];
        i = j;
      }
      used_[i] = false;
    }

   private:
    static constexpr std::size_t kCells = std::bit_ceil(static_cast<std::size_t>(2 * N));
    static constexpr std::size_t kMask = kCells - 1;
    static std::size_t Home(Key key) {
      return static_cast<std::size_t>((static_cast<std::uint64_t>(key) * 0x9E3779B97F4A7C15ull) >>
                                      40) &
             kMask;
    }
    std::array<bool, kCells> used_;
    std::array<Key, kCells> key_;
    std::array<std::int16_t, kCells> value_;
  };
  static_assert(N <= 0x7fff, "slot numbers are 16-bit");

  std::int64_t KeyOf(std::uint32_t point, int motion) const {
    return key_ == SinkKey::kMotion    ? motion
           : key_ == SinkKey::kKeypose ? static_cast<std::int64_t>(point / kViewCount)
                                       : static_cast<std::int64_t>(point);
  }
  int PositionOf(int slot) const {
    int pos = 0;
    while (order_[pos] != slot) ++pos;
    return pos;
  }
  // Frees the entry ranked `pos` (its slot stays at order_[pos] for the caller to refill).
  void Evict(int pos) {
    const Entry& old = slot_entry_[order_[pos]];
    slot_of_.Erase(old.key);
    if (cap_ > 0) {
      const int n = motion_count_.Find(old.motion) - 1;
      if (n > 0) {
        motion_count_.Set(old.motion, n);
      } else {
        motion_count_.Erase(old.motion);
      }
    }
  }
  // The entry ranked `pos` has become better: binary-search its rank among those above it
  // and shift the slot numbers in between down by one.
  void SiftUp(int pos) {
    const std::uint16_t slot = order_[pos];
    const Entry& e = slot_entry_[slot];
    const auto rank = std::upper_bound(order_.begin(), order_.begin() + pos, slot,
                                       [&](std::uint16_t, std::uint16_t other) {
                                         return Better(e, slot_entry_[other]);
                                       });
    std::copy_backward(rank, order_.begin() + pos, order_.begin() + pos + 1);
    *rank = slot;
  }

  int k_;
  SinkKey key_;
  int cap_;
  const std::int32_t* point_motion_;
  int labelling_ = 0;
  int count_ = 0;
  std::array<Entry, N> slot_entry_;
  std::array<std::uint16_t, N> order_;
  SmallMap<std::int64_t> slot_of_;      // key -> slot
  SmallMap<std::int32_t> motion_count_;  // motion -> entries held (only with a cap)
};

}  // namespace sketchmo::detail
