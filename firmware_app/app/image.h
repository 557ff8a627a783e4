// SPDX-License-Identifier: MIT
// Frame files and fingerprints: a PNG writer (8-bit RGBA, zlib), and a coarse luma thumbnail
// that expectations compare with a tolerance (so a font or rounding change that moves a few
// pixels does not fail a session test, while a wrong screen does).
#pragma once

#include <cstdint>
#include <string>

#include "core/raster/raster.h"
#include "core/result/result.h"

namespace sketchmo::kiosk {

// Writes `canvas` as a PNG file, mode 0644, through a temporary file and a rename (file_io.h).
// Fails with "PATH: why"; an existing file at `path` is then untouched.
Status WritePng(const raster::Canvas& canvas, const std::string& path);

inline constexpr int kThumbWidth = 32;
inline constexpr int kThumbHeight = 18;
// Mean luma of each cell of a 32 x 18 grid, as 2 hex digits per cell, row by row.
std::string LumaThumbnail(const raster::Canvas& canvas);
// Mean absolute difference (0..255) between two thumbnails; -1 when they are malformed.
double ThumbnailDistance(const std::string& a, const std::string& b);
// FNV-1a 64 over the pixels, as 16 hex digits (exact identity).
std::string PixelHash(const raster::Canvas& canvas);

}  // namespace sketchmo::kiosk
