// SPDX-License-Identifier: MIT
// The bundle's stored search index (FORMAT.md "Search index", format version 3 on): the
// engine's search state as the builder made it (Engine::Rotate's axes and the index's image),
// so that opening a bundle computes nothing but what it checks. Derived data, outside the
// content hash: it names the content hash it was made for and carries its own checksum, and
// whatever does not fit is rebuilt from the points, never trusted.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/bundle/lane_hash.h"
#include "core/index/posture_index.h"

struct sqlite3;

namespace sketchmo {

struct StoredSearch {
  std::vector<float> mean;   // dims: the sampled points' mean
  std::vector<float> basis;  // dims rows of padded dims (a multiple of 8, zeros past dims)
  std::shared_ptr<const IndexImage> index;
};

// The header's first line, then "key value" lines (FORMAT.md).
inline constexpr const char* kSearchIndexMagic = "sketchmo-search-index";
// Parts longer than this are split into several rows of the same name (SQLite's blob limit
// is 1e9 bytes by default).
inline constexpr std::size_t kSearchIndexChunkBytes = std::size_t{64} << 20;

struct SearchIndexPart {
  std::string name;
  std::span<const std::uint8_t> data;  // into `search`, or into `text` for the header
  std::vector<std::uint8_t> text;
};

// The search_index table's rows for `search`, header first, made for the bundle whose
// meta.content_hash is `content_hash`. The parts point into `search` (no copy of a million
// points' arrays): keep it alive while they are used.
std::vector<SearchIndexPart> EncodeSearchIndex(const StoredSearch& search,
                                               const std::string& content_hash);

// Reads the search_index table of an open bundle whose points are `points` x `dims` and whose
// meta.content_hash is `content_hash`. Null with *problem when there is one that cannot be
// used (another version, another bundle's, damaged), null with *problem empty when there is
// none. Never fails the load: the engine then builds its own.
std::shared_ptr<const StoredSearch> ReadSearchIndex(sqlite3* db, std::size_t points, int dims,
                                                    const std::string& content_hash,
                                                    std::string* problem);

// The checksum the header carries: lane_hash.h's hash over each part after the header, in
// order, as its byte count (8 bytes, little-endian) then its bytes.
class SearchIndexChecksum {
 public:
  void Add(std::span<const std::uint8_t> part) {
    AddCount(part.size());
    AddBytes(part);
  }
  // The same in pieces: a part's count, then its bytes in any number of calls.
  void AddCount(std::uint64_t n) { hash_.Add(&n, sizeof n); }
  void AddBytes(std::span<const std::uint8_t> bytes) { hash_.Add(bytes.data(), bytes.size()); }
  std::uint64_t Value() const { return hash_.Value(); }

 private:
  LaneHash64 hash_;
};

}  // namespace sketchmo
