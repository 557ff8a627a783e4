// SPDX-License-Identifier: MIT
// A canvas inside a larger buffer: guard pixels all round (and padding at the end of each row),
// filled with a pattern, so a test can prove that drawing never writes outside the canvas.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "core/raster/raster.h"

namespace sketchmo::raster::testing {

class GuardedCanvas {
 public:
  static constexpr int kGuard = 8;  // pixels of guard on every side
  static constexpr std::uint8_t kPattern = 0xA5;

  GuardedCanvas(int width, int height, Rgba background = {0, 0, 0, 0})
      : width_(width),
        height_(height),
        stride_(4 * (width + 2 * kGuard) + 12),  // 12: row padding that is not a pixel
        bytes_(static_cast<std::size_t>(stride_) * (height + 2 * kGuard), kPattern) {
    Clear(canvas(), background);
  }

  Canvas canvas() {
    return {bytes_.data() + kGuard * stride_ + 4 * kGuard, width_, height_, stride_};
  }
  int width() const { return width_; }
  int height() const { return height_; }

  const std::uint8_t* At(int x, int y) const {
    return bytes_.data() + (y + kGuard) * stride_ + 4 * (x + kGuard);
  }
  std::uint8_t R(int x, int y) const { return At(x, y)[0]; }
  std::uint8_t A(int x, int y) const { return At(x, y)[3]; }

  // True when every byte outside the canvas still holds the pattern.
  bool GuardsIntact() const {
    for (int y = -kGuard; y < height_ + kGuard; ++y) {
      const std::uint8_t* row = bytes_.data() + (y + kGuard) * stride_;
      for (int b = 0; b < stride_; ++b) {
        const int x = b / 4 - kGuard;
        const bool inside = y >= 0 && y < height_ && x >= 0 && x < width_;
        if (!inside && row[b] != kPattern) return false;
      }
    }
    return true;
  }

  // Sum over the canvas of channel `ch`, divided by 255.
  double Sum(int ch) const {
    double s = 0;
    for (int y = 0; y < height_; ++y)
      for (int x = 0; x < width_; ++x) s += At(x, y)[ch];
    return s / 255.0;
  }

  const std::vector<std::uint8_t>& bytes() const { return bytes_; }

  // For looking at a result by eye: a binary PPM of the RGB channels.
  void WritePpm(const std::string& path) const {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return;
    std::fprintf(f, "P6\n%d %d\n255\n", width_, height_);
    for (int y = 0; y < height_; ++y)
      for (int x = 0; x < width_; ++x) std::fwrite(At(x, y), 1, 3, f);
    std::fclose(f);
  }

 private:
  int width_, height_, stride_;
  std::vector<std::uint8_t> bytes_;
};

}  // namespace sketchmo::raster::testing
