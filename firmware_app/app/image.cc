// SPDX-License-Identifier: MIT
#include "firmware_app/app/image.h"

#include <zlib.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string_view>
#include <vector>

#include "formats/file_io/file_io.h"

namespace sketchmo::kiosk {
namespace {

void Put32(std::vector<std::uint8_t>* out, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out->push_back(static_cast<std::uint8_t>(v >> s));
}

void Chunk(std::vector<std::uint8_t>* out, const char* type,
           const std::vector<std::uint8_t>& data) {
  Put32(out, static_cast<std::uint32_t>(data.size()));
  const std::size_t start = out->size();
  out->insert(out->end(), type, type + 4);
  out->insert(out->end(), data.begin(), data.end());
  const uLong crc = crc32(0L, out->data() + start, static_cast<uInt>(out->size() - start));
  Put32(out, static_cast<std::uint32_t>(crc));
}

int HexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

}  // namespace

Status WritePng(const raster::Canvas& canvas, const std::string& path) {
  if (!raster::ValidateCanvas(canvas).ok()) return Status::Fail(path + ": no frame to write");
  // Each row: filter byte 0 (none), then the RGBA bytes.
  std::vector<std::uint8_t> raw;
  raw.reserve(static_cast<std::size_t>(canvas.height) * (canvas.width * 4 + 1));
  for (int y = 0; y < canvas.height; ++y) {
    raw.push_back(0);
    const std::uint8_t* row = canvas.pixels + static_cast<std::ptrdiff_t>(y) * canvas.stride_bytes;
    raw.insert(raw.end(), row, row + canvas.width * 4);
  }
  uLongf packed_size = compressBound(static_cast<uLong>(raw.size()));
  std::vector<std::uint8_t> packed(packed_size);
  if (compress2(packed.data(), &packed_size, raw.data(), static_cast<uLong>(raw.size()), 6) !=
      Z_OK) {
    return Status::Fail(path + ": zlib could not compress the frame");
  }
  packed.resize(packed_size);
  std::vector<std::uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  std::vector<std::uint8_t> ihdr;
  Put32(&ihdr, static_cast<std::uint32_t>(canvas.width));
  Put32(&ihdr, static_cast<std::uint32_t>(canvas.height));
  ihdr.insert(ihdr.end(), {8, 6, 0, 0, 0});  // 8 bits, RGBA, deflate, no filter, no interlace
  Chunk(&png, "IHDR", ihdr);
  Chunk(&png, "IDAT", packed);
  Chunk(&png, "IEND", {});
  // A unique temporary file renamed into place: nothing planted at the path is followed, and
  // an existing screenshot survives a failure.
  return file_io::WriteFileAtomically(
      path, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()),
      file_io::kModeShared);
}

std::string LumaThumbnail(const raster::Canvas& canvas) {
  if (!raster::ValidateCanvas(canvas).ok()) return "";
  static const char* kHex = "0123456789abcdef";
  std::string out;
  out.reserve(kThumbWidth * kThumbHeight * 2);
  for (int ty = 0; ty < kThumbHeight; ++ty) {
    const int y0 = ty * canvas.height / kThumbHeight, y1 = (ty + 1) * canvas.height / kThumbHeight;
    for (int tx = 0; tx < kThumbWidth; ++tx) {
      const int x0 = tx * canvas.width / kThumbWidth, x1 = (tx + 1) * canvas.width / kThumbWidth;
      double sum = 0;
      int n = 0;
      for (int y = y0; y < y1; ++y) {
        const std::uint8_t* p =
            canvas.pixels + static_cast<std::ptrdiff_t>(y) * canvas.stride_bytes;
        for (int x = x0; x < x1; ++x, ++n) {
          sum += 0.299 * p[4 * x] + 0.587 * p[4 * x + 1] + 0.114 * p[4 * x + 2];
        }
      }
      const int v = n ? static_cast<int>(std::lround(sum / n)) : 0;
      out.push_back(kHex[(v >> 4) & 15]);
      out.push_back(kHex[v & 15]);
    }
  }
  return out;
}

double ThumbnailDistance(const std::string& a, const std::string& b) {
  const std::size_t n = kThumbWidth * kThumbHeight * 2;
  if (a.size() != n || b.size() != n) return -1;
  double sum = 0;
  for (std::size_t i = 0; i < n; i += 2) {
    const int a0 = HexDigit(a[i]), a1 = HexDigit(a[i + 1]);
    const int b0 = HexDigit(b[i]), b1 = HexDigit(b[i + 1]);
    if (a0 < 0 || a1 < 0 || b0 < 0 || b1 < 0) return -1;
    sum += std::abs((a0 * 16 + a1) - (b0 * 16 + b1));
  }
  return sum / (n / 2);
}

std::string PixelHash(const raster::Canvas& canvas) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (int y = 0; y < canvas.height; ++y) {
    const std::uint8_t* p = canvas.pixels + static_cast<std::ptrdiff_t>(y) * canvas.stride_bytes;
    for (int i = 0; i < canvas.width * 4; ++i) {
      h ^= p[i];
      h *= 0x100000001b3ull;
    }
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace sketchmo::kiosk
