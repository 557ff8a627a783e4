// SPDX-License-Identifier: MIT
// A 64-bit hash of a byte stream in four independent lanes, for the content hash of format 3
// bundles (FORMAT.md "Content hash") and the stored search index's checksum. FNV-1a's one
// multiply per byte is a serial chain (0.6-0.9 us per index point at load); four lanes of one
// multiply per 8-byte word are about 8 times faster. A check against accidents and stale
// files, not an authentication.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace sketchmo {

inline constexpr std::uint64_t kLaneMix = 0x9e3779b97f4a7c15ull;  // 2^64 / golden ratio, odd
inline constexpr std::uint64_t kLaneSeeds[4] = {0x243f6a8885a308d3ull, 0x13198a2e03707344ull,
                                                0xa4093822299f31d0ull, 0x082efa98ec4e6c89ull};

// One lane's step for one little-endian 8-byte word.
inline std::uint64_t LaneStep(std::uint64_t lane, std::uint64_t word) {
  lane = (lane ^ word) * kLaneMix;
  return lane ^ (lane >> 29);
}

// The value of four lanes after `bytes` bytes.
inline std::uint64_t LaneFinish(const std::uint64_t (&lane)[4], std::uint64_t bytes) {
  std::uint64_t h = bytes * kLaneMix;
  for (const std::uint64_t l : lane) {
    h = (h ^ l) * kLaneMix;
    h ^= h >> 31;
  }
  return h;
}

// The stream form: bytes in 32-byte blocks, word i of a block into lane i; the last partial
// block zero-padded, then lane 0 takes the byte count. Any split of the same bytes into Add()
// calls gives the same value.
class LaneHash64 {
 public:
  void Add(const void* data, std::size_t size) {
    if (size == 0) return;  // data may then be null (an empty blob), which memcpy must not get
    const auto* p = static_cast<const std::uint8_t*>(data);
    bytes_ += size;
    if (buffered_ > 0) {
      const std::size_t take = size < 32 - buffered_ ? size : 32 - buffered_;
      std::memcpy(buffer_ + buffered_, p, take);
      buffered_ += take;
      p += take;
      size -= take;
      if (buffered_ < 32) return;
      Block(buffer_);
      buffered_ = 0;
    }
    for (; size >= 32; p += 32, size -= 32) Block(p);
    std::memcpy(buffer_, p, size);
    buffered_ = size;
  }
  std::uint64_t Value() const {
    std::uint64_t lane[4] = {lane_[0], lane_[1], lane_[2], lane_[3]};
    if (buffered_ > 0) {
      std::uint8_t last[32] = {};
      std::memcpy(last, buffer_, buffered_);
      std::uint64_t w[4];
      std::memcpy(w, last, 32);
      for (int k = 0; k < 4; ++k) lane[k] = LaneStep(lane[k], w[k]);
    }
    lane[0] = LaneStep(lane[0], bytes_);
    return LaneFinish(lane, bytes_);
  }

 private:
  void Block(const std::uint8_t* p) {
    std::uint64_t w[4];
    std::memcpy(w, p, 32);
    for (int k = 0; k < 4; ++k) lane_[k] = LaneStep(lane_[k], w[k]);
  }

  std::uint64_t lane_[4] = {kLaneSeeds[0], kLaneSeeds[1], kLaneSeeds[2], kLaneSeeds[3]};
  std::uint8_t buffer_[32] = {};
  std::size_t buffered_ = 0;
  std::uint64_t bytes_ = 0;
};

}  // namespace sketchmo
