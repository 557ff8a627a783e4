// SPDX-License-Identifier: MIT
#include "core/bundle/search_index.h"

#include "core/bundle/huge_pages.h"

#include <sqlite3.h>

#include <algorithm>
#include <bit>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <sstream>

namespace sketchmo {
namespace {

// The parts after the header, in the order they are stored (FORMAT.md "Search index").
enum Part { kMean, kBasis, kCells, kOrder, kRows, kTier0, kTier1, kTier2, kBoxes, kParts };
constexpr const char* kPartNames[kParts] = {"mean",  "basis", "cells", "order", "rows",
                                            "tier0", "tier1", "tier2", "boxes"};
constexpr int kCellFloats = 1 + IndexImage::kCodedDims;  // step, then each coded dim's low

int Padded(int dims) { return (dims + 7) / 8 * 8; }

template <typename T>
std::span<const std::uint8_t> Bytes(const std::vector<T>& v) {
  return {reinterpret_cast<const std::uint8_t*>(v.data()), v.size() * sizeof(T)};
}

std::string Hex64(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, v);
  return buf;
}

// One row of a part: its rowid and its blob's size.
struct Chunk {
  sqlite3_int64 rowid;
  std::size_t bytes;
};

// A part's bytes appended to `out` (empty), chunk by chunk, through a small buffer rather than
// read into a zero-filled vector: each fresh page of a million points' rows is then written
// once (zeroing first was a fifth of a 750k-point bundle's open, perf). False when a chunk
// cannot be read or the bytes are not a whole number of T.
template <typename T>
bool ReadChunks(sqlite3* db, const std::vector<Chunk>& chunks, std::vector<T>* out,
                SearchIndexChecksum* sum) {
  std::size_t total = 0;
  for (const Chunk& c : chunks) total += c.bytes;
  if (total % sizeof(T) != 0) return false;
  ReserveHuge(out, total / sizeof(T));
  constexpr std::size_t kBufferValues = 16384 / sizeof(T);
  T buffer[kBufferValues];
  std::size_t carry = 0;  // bytes of a value split between two chunks, at buffer's start
  for (const Chunk& c : chunks) {
    sqlite3_blob* blob = nullptr;
    if (sqlite3_blob_open(db, "main", "search_index", "data", c.rowid, 0, &blob) != SQLITE_OK) {
      sqlite3_blob_close(blob);
      return false;
    }
    bool ok = static_cast<std::size_t>(sqlite3_blob_bytes(blob)) == c.bytes;
    sum->AddCount(c.bytes);
    auto* bytes = reinterpret_cast<std::uint8_t*>(buffer);
    for (std::size_t at = 0; ok && at < c.bytes;) {
      const std::size_t n = std::min(sizeof buffer - carry, c.bytes - at);
      ok = sqlite3_blob_read(blob, bytes + carry, static_cast<int>(n), static_cast<int>(at)) ==
           SQLITE_OK;
      if (!ok) break;
      sum->AddBytes({bytes + carry, n});
      at += n;
      const std::size_t whole = (carry + n) / sizeof(T);
      out->insert(out->end(), buffer, buffer + whole);
      carry = (carry + n) % sizeof(T);
      std::memmove(bytes, bytes + whole * sizeof(T), carry);
    }
    sqlite3_blob_close(blob);
    if (!ok) return false;
  }
  return carry == 0;
}

}  // namespace

std::vector<SearchIndexPart> EncodeSearchIndex(const StoredSearch& search,
                                               const std::string& content_hash) {
  const IndexImage& im = *search.index;
  // The cells are the one part not stored as an array: made here, so the part owns them.
  std::vector<float> cells(kCellFloats);
  cells[0] = im.step;
  std::copy(im.low.begin(), im.low.end(), cells.begin() + 1);
  const std::span<const std::uint8_t> cell_bytes = Bytes(cells);
  const std::span<const std::uint8_t> arrays[kParts] = {
      Bytes(search.mean), Bytes(search.basis), {},                Bytes(im.order),
      Bytes(im.rows),     Bytes(im.tiers[0]),  Bytes(im.tiers[1]), Bytes(im.tiers[2]),
      Bytes(im.boxes)};
  std::vector<SearchIndexPart> parts(1);
  SearchIndexChecksum sum;
  for (int p = 0; p < kParts; ++p) {
    if (p == kCells) {
      parts.push_back({kPartNames[p], {}, {cell_bytes.begin(), cell_bytes.end()}});
      parts.back().data = parts.back().text;
      sum.Add(parts.back().data);
      continue;
    }
    const std::span<const std::uint8_t> a = arrays[p];
    std::size_t at = 0;
    do {  // at least one row per part, empty or not
      const std::size_t n = std::min(kSearchIndexChunkBytes, a.size() - at);
      parts.push_back({kPartNames[p], a.subspan(at, n), {}});
      sum.Add(parts.back().data);
      at += n;
    } while (at < a.size());
  }
  std::ostringstream header;
  header << kSearchIndexMagic << ' ' << IndexImage::kVersion << '\n'
         << "points " << im.points << '\n'
         << "dims " << im.dims << '\n'
         << "content_hash " << content_hash << '\n'
         << "checksum " << Hex64(sum.Value()) << '\n';
  const std::string text = header.str();
  parts[0] = {"header", {}, std::vector<std::uint8_t>(text.begin(), text.end())};
  parts[0].data = parts[0].text;
  return parts;
}

std::shared_ptr<const StoredSearch> ReadSearchIndex(sqlite3* db, std::size_t points, int dims,
                                                    const std::string& content_hash,
                                                    std::string* problem) {
  problem->clear();
  auto fail = [problem](const std::string& why) {
    *problem = "stored search index: " + why;
    return nullptr;
  };
  if constexpr (std::endian::native != std::endian::little)
    return fail("stored little-endian, this machine is not");
  // Where each part's chunks are (length() reads no blob), then the header's text.
  sqlite3_stmt* st = nullptr;
  if (sqlite3_prepare_v2(db, "SELECT part, name, length(data) FROM search_index ORDER BY part",
                         -1, &st, nullptr) != SQLITE_OK) {
    sqlite3_finalize(st);
    return fail(std::string("unreadable: ") + sqlite3_errmsg(db));
  }
  std::vector<Chunk> header_row, chunks[kParts];
  int part = -1;  // the part the last row belonged to
  bool order_ok = true;
  while (sqlite3_step(st) == SQLITE_ROW) {
    const unsigned char* raw = sqlite3_column_text(st, 1);
    const std::string name = raw ? reinterpret_cast<const char*>(raw) : "";
    const sqlite3_int64 rowid = sqlite3_column_int64(st, 0), bytes = sqlite3_column_int64(st, 2);
    if (header_row.empty()) {
      header_row.push_back({rowid, static_cast<std::size_t>(std::max<sqlite3_int64>(bytes, 0))});
      order_ok = name == "header" && bytes >= 0 && bytes <= 4096;
      if (!order_ok) break;
      continue;
    }
    // The same part again (its next chunk), else the next part.
    const int next = part >= 0 && name == kPartNames[part] ? part
                     : part + 1 < kParts && name == kPartNames[part + 1] ? part + 1 : -1;
    if (next < 0 || bytes < 0) {
      order_ok = false;
      break;
    }
    part = next;
    chunks[part].push_back({rowid, static_cast<std::size_t>(bytes)});
  }
  sqlite3_finalize(st);
  if (header_row.empty()) return nullptr;  // no stored index (the builder's --no-search-index)
  if (!order_ok || part != kParts - 1) return fail("its parts are missing or out of order");
  std::vector<char> header_bytes;
  SearchIndexChecksum unused;
  if (!ReadChunks(db, header_row, &header_bytes, &unused)) return fail("header unreadable");
  const std::string header(header_bytes.begin(), header_bytes.end());

  std::istringstream in(header);
  std::string magic, key, stored_hash, checksum;
  std::uint32_t version = 0;
  std::size_t stored_points = 0;
  int stored_dims = 0;
  in >> magic >> version;
  if (magic != kSearchIndexMagic) return fail("header is not a search index header");
  if (version != IndexImage::kVersion)
    return fail("version " + std::to_string(version) + ", this sketchmo reads version " +
                std::to_string(IndexImage::kVersion));
  if (!(in >> key) || key != "points" || !(in >> stored_points) || !(in >> key) ||
      key != "dims" || !(in >> stored_dims) || !(in >> key) || key != "content_hash" ||
      !(in >> stored_hash) || !(in >> key) || key != "checksum" || !(in >> checksum))
    return fail("header is damaged");
  // Both are quoted in messages that reach the journal: 16 hex digits or nothing of them.
  const auto hex16 = [](const std::string& v) {
    return v.size() == 16 && v.find_first_not_of("0123456789abcdef") == std::string::npos;
  };
  if (!hex16(stored_hash) || !hex16(checksum)) return fail("header is damaged");
  if (stored_hash != content_hash)
    return fail("made for content hash " + stored_hash + ", this bundle's is " + content_hash +
                " (stale)");
  if (stored_points != points || stored_dims != dims)
    return fail("made for " + std::to_string(stored_points) + " points of " +
                std::to_string(stored_dims) + " dims, the bundle has " + std::to_string(points) +
                " of " + std::to_string(dims));

  auto search = std::make_shared<StoredSearch>();
  auto image = std::make_shared<IndexImage>();
  image->points = points;
  image->dims = dims;
  std::vector<float> cells;
  SearchIndexChecksum sum;
  const bool read = ReadChunks(db, chunks[kMean], &search->mean, &sum) &&
                    ReadChunks(db, chunks[kBasis], &search->basis, &sum) &&
                    ReadChunks(db, chunks[kCells], &cells, &sum) &&
                    ReadChunks(db, chunks[kOrder], &image->order, &sum) &&
                    ReadChunks(db, chunks[kRows], &image->rows, &sum) &&
                    ReadChunks(db, chunks[kTier0], &image->tiers[0], &sum) &&
                    ReadChunks(db, chunks[kTier1], &image->tiers[1], &sum) &&
                    ReadChunks(db, chunks[kTier2], &image->tiers[2], &sum) &&
                    ReadChunks(db, chunks[kBoxes], &image->boxes, &sum);
  if (!read) return fail("a part cannot be read or has a partial value");
  if (Hex64(sum.Value()) != checksum)
    return fail("checksum " + Hex64(sum.Value()) + " differs from the header's " + checksum +
                " (damaged)");
  const std::size_t d = static_cast<std::size_t>(dims);
  if (search->mean.size() != d || search->basis.size() != d * Padded(dims) ||
      cells.size() != kCellFloats)
    return fail("axes or cells have the wrong size");
  image->step = cells[0];
  std::copy(cells.begin() + 1, cells.end(), image->low.begin());
  search->index = std::move(image);
  return search;
}

}  // namespace sketchmo
