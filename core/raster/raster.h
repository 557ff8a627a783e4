// SPDX-License-Identifier: MIT
// Software rasterisation into a caller-owned RGBA buffer: clear, anti-aliased filled
// rectangles, thick round-capped lines, discs, rings and variable-width polylines, blended with
// straight alpha. SDL only presents the buffer. Nothing here allocates, reads a clock or keeps
// state between calls; RASTER.md beside this file specifies the pixel format, the coverage rule
// and the blend.
//
// Coordinates are float pixels, x right and y down; pixel (x, y) covers [x, x+1) x [y, y+1) and
// is sampled at its centre (x + 0.5, y + 0.5). Every call clips to the canvas and touches only
// pixels near the primitive.
#pragma once

#include <cstdint>
#include <span>

namespace sketchmo::raster {

// A view of the caller's pixels: 4 bytes per pixel in memory order R, G, B, A (SDL's
// SDL_PIXELFORMAT_RGBA32), rows `stride_bytes` apart, top row first. Not owned.
struct Canvas {
  std::uint8_t* pixels = nullptr;
  int width = 0;
  int height = 0;
  int stride_bytes = 0;
};

// Straight (not premultiplied) colour; a = 255 is opaque.
struct Rgba {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
};

struct Vec2 {
  float x = 0, y = 0;
};

// One point of a pen stroke: position and the full stroke width there, in pixels.
struct StrokePoint {
  float x = 0, y = 0, width = 0;
};

// A filled shape: the convex hull of the disc of radius ra at a and the disc of radius rb at b
// (a round-capped segment; a tapered one when ra != rb; a disc when a == b).
struct Capsule {
  Vec2 a, b;
  float ra = 0, rb = 0;
};

// Axis-aligned rectangles: float for AA fills, int for pixel regions.
struct RectF {
  float x = 0, y = 0, w = 0, h = 0;
};
struct RectI {
  int x = 0, y = 0, w = 0, h = 0;
};

inline constexpr int kMaxCanvasSide = 16384;
// Radii (half line widths) above this, and more shapes or points per call, are rejected
// (kBadSize).
inline constexpr float kMaxShapeSize = 65536.0f;
inline constexpr int kMaxShapes = 1 << 24;

enum class RasterStatus : std::uint8_t {
  kOk = 0,
  kBadCanvas,       // null pixels, a side outside [1, kMaxCanvasSide] or stride < 4 * width
  kNonFiniteInput,  // a coordinate is NaN or infinite; nothing was drawn
  kBadSize,         // a width or radius is negative, not finite or too large; too many shapes
  kTargetTooSmall,  // the target rectangle cannot hold the figure (stick_figure.h)
};

// What went wrong and where: `index` is the first offending point/shape/joint, or -1.
struct RasterResult {
  RasterStatus status = RasterStatus::kOk;
  int index = -1;
  bool ok() const { return status == RasterStatus::kOk; }
};

// A readable message for a status ("ok", "coordinate is not finite", ...).
const char* RasterStatusMessage(RasterStatus status);

// kOk when `canvas` can be drawn into (see kBadCanvas).
RasterResult ValidateCanvas(const Canvas& canvas);

// The view of the part of `rect` that lies on `canvas` (pixel (0, 0) of the view is canvas pixel
// (max(rect.x, 0), max(rect.y, 0))). Draw into it to clip to a region; shift coordinates by that
// origin. An empty intersection gives a canvas with width or height 0, which draw calls reject
// with kBadCanvas.
Canvas Crop(const Canvas& canvas, const RectI& rect);

// Every pixel set to `colour` (no blending).
RasterResult Clear(const Canvas& canvas, Rgba colour);

// Filled rectangle; a pixel's coverage is the area of it inside `rect` (exact AA for fractional
// edges). w or h <= 0 draws nothing.
RasterResult FillRect(const Canvas& canvas, const RectF& rect, Rgba colour);

// Thick line from a to b with round caps; coverage falls linearly from 1 to 0 over the pixel
// that straddles the edge (RASTER.md). A zero-length line is a disc of diameter `width`.
RasterResult DrawLine(const Canvas& canvas, Vec2 a, Vec2 b, float width, Rgba colour);

RasterResult FillDisc(const Canvas& canvas, Vec2 centre, float radius, Rgba colour);

// A ring whose outer edge has radius `radius` and whose band is `thickness` wide (inwards).
RasterResult DrawRing(const Canvas& canvas, Vec2 centre, float radius, float thickness,
                      Rgba colour);

// The union of the shapes in one colour: each pixel takes the largest coverage of any shape and
// is blended once, so overlaps and joins of translucent shapes show no darker seams.
RasterResult FillCapsules(const Canvas& canvas, std::span<const Capsule> shapes, Rgba colour);

// A pen stroke: round-capped segments between consecutive points whose width varies linearly
// from one point's width to the next; drawn as one union (see FillCapsules). One point draws a
// disc; none draws nothing. Cost: the pixels near each segment, plus for every 64x64 tile of the
// stroke's bounding box one box test per chunk of 32 points (and per point of chunks that hit).
RasterResult DrawPolyline(const Canvas& canvas, std::span<const StrokePoint> points, Rgba colour);
// The same with one width for every point.
RasterResult DrawPolyline(const Canvas& canvas, std::span<const Vec2> points, float width,
                          Rgba colour);

// Every pixel of the canvas blended with `colour` at its alpha, as FillRect over the whole
// canvas would, but without per-pixel coverage: a uniform veil (a screen fading in). Pixels
// that are opaque take a fast path.
RasterResult Veil(const Canvas& canvas, Rgba colour);

// An axis-aligned ellipse with a soft edge (a shadow on the floor): coverage is
// clamp((1 - q) / soft, 0, 1) with q = |((x - cx) / rx, (y - cy) / ry)| at the pixel centre and
// soft = max(softness, 1 / min(rx, ry)), so softness 0 still has a one-pixel AA edge and
// softness 1 fades linearly from the centre to the rim. rx or ry <= 0 draws nothing; softness
// outside [0, 1] is kBadSize.
RasterResult FillSoftEllipse(const Canvas& canvas, Vec2 centre, float rx, float ry, float softness,
                             Rgba colour);

// A falloff that scales coverage by clamp(1 - q, 0, 1), q as above for the ellipse (centre,
// rx, ry): 1 at the centre, 0 on the rim and beyond.
struct Falloff {
  Vec2 centre;
  float rx = 0, ry = 0;
};

// The union of `shapes` (as FillCapsules), each pixel's coverage scaled by `falloff` before
// the one blend: lines that fade out towards the rim with no seam where they cross (the floor
// grid). Pixels on or outside the rim are not touched. rx or ry <= 0 draws nothing.
RasterResult FillCapsulesFaded(const Canvas& canvas, std::span<const Capsule> shapes, Rgba colour,
                               const Falloff& falloff);

}  // namespace sketchmo::raster
