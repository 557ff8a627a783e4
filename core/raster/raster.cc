// SPDX-License-Identifier: MIT
#include "core/raster/raster.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>

namespace sketchmo::raster {
namespace {

static_assert(sizeof(Rgba) == 4, "Rgba must be exactly one pixel");

// Shapes are rasterised into 64x64 coverage tiles (4 KiB on the stack), merged with max, then
// blended once per pixel.
constexpr int kTile = 64;
// Beyond this, float loses sub-pixel precision, so segments are first clipped in double.
constexpr float kSafeCoord = 65536.0f;
constexpr float kInf = std::numeric_limits<float>::infinity();

// round(x / 255) for x in [0, 65535].
inline std::uint32_t Div255(std::uint32_t x) {
  x += 128;
  return (x + (x >> 8)) >> 8;
}

inline std::uint8_t* PixelAt(const Canvas& c, int x, int y) {
  return c.pixels + static_cast<std::ptrdiff_t>(y) * c.stride_bytes + std::ptrdiff_t{4} * x;
}

// Straight-alpha "over" of `colour` at coverage cov[i] onto n pixels (RASTER.md §Blending).
// Runs over an opaque destination (the screen) take a branch-free loop that vectorises; others
// divide by the new alpha.
void BlendSpan(std::uint8_t* px, const std::uint8_t* cov, int n, Rgba colour) {
  const std::uint32_t src[3] = {colour.r, colour.g, colour.b};
  unsigned alpha_and = 255;
  for (int i = 0; i < n; ++i) alpha_and &= px[4 * i + 3];
  if (alpha_and == 255) {
    for (int i = 0; i < n; ++i) {
      const std::uint32_t a = Div255(cov[i] * std::uint32_t{colour.a});
      const std::uint32_t inv = 255 - a;
      std::uint8_t* p = px + 4 * i;
      for (int ch = 0; ch < 3; ++ch) {
        p[ch] = static_cast<std::uint8_t>(Div255(src[ch] * a + p[ch] * inv));
      }
    }
    return;
  }
  for (int i = 0; i < n; ++i, px += 4) {
    const std::uint32_t a = Div255(cov[i] * std::uint32_t{colour.a});
    if (a == 0) continue;
    const std::uint32_t inv = 255 - a;
    // 255 * new alpha, kept exact so the colour division does not round twice.
    const std::uint32_t dst_weight = px[3] * inv;
    const std::uint32_t den = a * 255 + dst_weight;
    for (int ch = 0; ch < 3; ++ch) {
      px[ch] = static_cast<std::uint8_t>((src[ch] * a * 255 + px[ch] * dst_weight + den / 2) / den);
    }
    px[3] = static_cast<std::uint8_t>(Div255(den));
  }
}

inline std::uint8_t ToCoverage(float c) {
  return static_cast<std::uint8_t>(std::clamp(c, 0.0f, 1.0f) * 255.0f + 0.5f);
}

bool Finite(float v) { return std::isfinite(v); }
bool GoodSize(float v) { return std::isfinite(v) && v >= 0.0f && v <= kMaxShapeSize; }

// floor() for v >= -65536 without a libm call: truncation of a positive double. Exact for
// every float in range.
inline int FloorSmall(float v) { return static_cast<int>(double{v} + 65536.0) - 65536; }

// First pixel index whose centre is >= v, and one past the last whose centre is <= v, with v
// clamped to [lo, hi] first (lo >= -1) so the conversion is cheap and cannot overflow.
int FirstCentreAtOrAfter(float v, int lo, int hi) {
  v = std::clamp(v, static_cast<float>(lo), static_cast<float>(hi));
  return -FloorSmall(0.5f - v);
}
int PastLastCentreAtOrBefore(float v, int lo, int hi) {
  v = std::clamp(v, static_cast<float>(lo), static_cast<float>(hi));
  return FloorSmall(v - 0.5f) + 1;
}

// ---------------------------------------------------------------------------------------------
// Coverage tiles.

struct Box {
  float x0 = kInf, y0 = kInf, x1 = -kInf, y1 = -kInf;
  void Add(const Box& b) {
    x0 = std::min(x0, b.x0), y0 = std::min(y0, b.y0);
    x1 = std::max(x1, b.x1), y1 = std::max(y1, b.y1);
  }
};

struct Tile {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // canvas pixels [x0, x1) x [y0, y1)
  std::int16_t lo[kTile], hi[kTile];   // touched columns of each row, relative to x0
  std::uint8_t cov[kTile * kTile];

  std::uint8_t* At(int x, int y) { return cov + (y - y0) * kTile + (x - x0); }
  void Touch(int y, int xs, int xe) {
    const int r = y - y0;
    lo[r] = static_cast<std::int16_t>(std::min<int>(lo[r], xs - x0));
    hi[r] = static_cast<std::int16_t>(std::max<int>(hi[r], xe - x0));
  }
  bool Overlaps(const Box& b) const { return b.x0 < x1 && b.x1 > x0 && b.y0 < y1 && b.y1 > y0; }
};

// Shapes are culled per tile in chunks of consecutive shapes (a stroke's neighbouring segments
// lie close together), with at most kMaxChunks chunk boxes on the stack.
constexpr int kMaxChunks = 256;
constexpr int kMinChunk = 32;

// Walks `box` in tiles; every shape of `source` that overlaps a tile is rasterised into it, then
// the tile is blended into the canvas. Source: Count(), Bounds(i) -> Box, Rasterise(i, tile*).
// No change to the coverage before it is blended.
struct NoShade {
  void operator()(int, int, std::uint8_t*, int) const {}
};

// `shade(x, y, cov, n)` may scale the coverage of pixels [x, x + n) of row y before the blend.
template <class Source, class Shade = NoShade>
void FillTiles(const Canvas& canvas, const RectI& box, const Source& source, Rgba colour,
               const Shade& shade = Shade{}) {
  const int n = source.Count();
  const int chunk = std::max(kMinChunk, n / kMaxChunks + 1);
  const int chunks = n / chunk + (n % chunk != 0);  // <= kMaxChunks
  Box chunk_box[kMaxChunks];
  for (int i = 0; i < n; ++i) chunk_box[i / chunk].Add(source.Bounds(i));

  Tile tile;
  std::memset(tile.cov, 0, sizeof(tile.cov));
  for (int ty = box.y; ty < box.y + box.h; ty += kTile) {
    for (int tx = box.x; tx < box.x + box.w; tx += kTile) {
      tile.x0 = tx;
      tile.y0 = ty;
      tile.x1 = std::min(tx + kTile, box.x + box.w);
      tile.y1 = std::min(ty + kTile, box.y + box.h);
      std::fill(std::begin(tile.lo), std::end(tile.lo), std::int16_t{kTile});
      std::fill(std::begin(tile.hi), std::end(tile.hi), std::int16_t{0});
      for (int c = 0; c < chunks; ++c) {
        if (!tile.Overlaps(chunk_box[c])) continue;
        for (int i = c * chunk; i < std::min(n, (c + 1) * chunk); ++i) {
          if (tile.Overlaps(source.Bounds(i))) source.Rasterise(i, &tile);
        }
      }
      for (int r = 0; r < tile.y1 - tile.y0; ++r) {
        if (tile.lo[r] >= tile.hi[r]) continue;
        std::uint8_t* cov = tile.cov + r * kTile + tile.lo[r];
        const int len = tile.hi[r] - tile.lo[r];
        shade(tile.x0 + tile.lo[r], tile.y0 + r, cov, len);
        BlendSpan(PixelAt(canvas, tile.x0 + tile.lo[r], tile.y0 + r), cov, len, colour);
        std::memset(cov, 0, static_cast<std::size_t>(len));
      }
    }
  }
}

// The canvas pixels that a float box can touch; false when none.
bool PixelBox(const Canvas& c, const Box& b, RectI* out) {
  const int ix0 = static_cast<int>(std::floor(std::clamp(b.x0, 0.0f, float(c.width))));
  const int iy0 = static_cast<int>(std::floor(std::clamp(b.y0, 0.0f, float(c.height))));
  const int ix1 = static_cast<int>(std::ceil(std::clamp(b.x1, 0.0f, float(c.width))));
  const int iy1 = static_cast<int>(std::ceil(std::clamp(b.y1, 0.0f, float(c.height))));
  *out = {ix0, iy0, ix1 - ix0, iy1 - iy0};
  return out->w > 0 && out->h > 0;
}

// ---------------------------------------------------------------------------------------------
// Capsules (tapered, round-capped segments). In the frame of the axis a -> b, a point is
// (s, t): s along the axis, t >= 0 its distance from it. The hull's straight sides touch the end
// discs along the outward normal N = (k, c) with k = (ra - rb) / len, c = sqrt(1 - k^2); the
// signed distance is that of disc a, of the side, or of disc b depending on where the point
// projects along the side's direction (c, -k): before 0, within [0, len c], or beyond.

struct CapsuleGeom {
  float ax = 0, ay = 0, ux = 1, uy = 0, len = 0;
  float ra = 0, rb = 0, k = 0, c = 1, reach = 0;
  float r_out = 0;  // a uniform capsule radius holding every pixel with coverage > 0
  float r_in = 0;   // one inside which every pixel centre has coverage 1 (may be <= 0)
};

void PrepareCapsule(float ax, float ay, float bx, float by, float ra, float rb, CapsuleGeom* g) {
  const float dx = bx - ax, dy = by - ay;
  const float len = std::sqrt(dx * dx + dy * dy);
  if (len <= std::fabs(ra - rb)) {
    // One end disc holds the other: the shape is that disc.
    const bool a_big = ra >= rb;
    *g = CapsuleGeom{};
    g->ax = a_big ? ax : bx;
    g->ay = a_big ? ay : by;
    g->ra = g->rb = std::max(ra, rb);
  } else {
    g->ax = ax;
    g->ay = ay;
    g->ux = dx / len;
    g->uy = dy / len;
    g->len = len;
    g->ra = ra;
    g->rb = rb;
    g->k = (ra - rb) / len;
    g->c = std::sqrt(std::max(0.0f, 1.0f - g->k * g->k));
    g->reach = len * g->c;
  }
  g->r_out = std::max(g->ra, g->rb) + 0.5f;
  g->r_in = std::min(g->ra, g->rb) - 0.5f;
}

// Clips the axis of a capsule to the canvas grown by its radius (in double, so that far-away
// endpoints keep the visible part exact); false when nothing of it can reach the canvas.
bool ClipCapsule(const Canvas& canvas, const Capsule& in, Capsule* out) {
  *out = in;
  if (std::fabs(in.a.x) <= kSafeCoord && std::fabs(in.a.y) <= kSafeCoord &&
      std::fabs(in.b.x) <= kSafeCoord && std::fabs(in.b.y) <= kSafeCoord) {
    return true;
  }
  const double grow = std::max(in.ra, in.rb) + 1.0;
  const double lo[2] = {-grow, -grow};
  const double hi[2] = {canvas.width + grow, canvas.height + grow};
  const double p[2] = {in.a.x, in.a.y};
  const double d[2] = {double(in.b.x) - in.a.x, double(in.b.y) - in.a.y};
  double t0 = 0.0, t1 = 1.0;
  for (int axis = 0; axis < 2; ++axis) {
    if (d[axis] == 0.0) {
      if (p[axis] < lo[axis] || p[axis] > hi[axis]) return false;
      continue;
    }
    double ta = (lo[axis] - p[axis]) / d[axis], tb = (hi[axis] - p[axis]) / d[axis];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  const double dr = double(in.rb) - in.ra;
  out->a = {float(p[0] + t0 * d[0]), float(p[1] + t0 * d[1])};
  out->b = {float(p[0] + t1 * d[0]), float(p[1] + t1 * d[1])};
  out->ra = float(in.ra + t0 * dr);
  out->rb = float(in.ra + t1 * dr);
  return true;
}

// Widens [*lo, *hi] by the x-range where the row y = yc crosses the disc (cx, cy, r).
void AddDiscSpan(float cx, float cy, float r, float yc, float* lo, float* hi) {
  const float dy = yc - cy;
  const float s = r * r - dy * dy;
  if (s < 0.0f) return;
  const float w = std::sqrt(s);
  *lo = std::min(*lo, cx - w);
  *hi = std::max(*hi, cx + w);
}

// Narrows [*lo, *hi] to the X with v_lo <= X * coef + off <= v_hi.
void Constrain(float coef, float off, float v_lo, float v_hi, float* lo, float* hi) {
  if (std::fabs(coef) < 1e-9f) {
    if (off < v_lo || off > v_hi) *lo = kInf, *hi = -kInf;
    return;
  }
  float a = (v_lo - off) / coef, b = (v_hi - off) / coef;
  if (coef < 0.0f) std::swap(a, b);
  *lo = std::max(*lo, a);
  *hi = std::min(*hi, b);
}

// The x-range where the row y = yc crosses the uniform capsule of radius r around g's axis.
bool CapsuleSpan(const CapsuleGeom& g, float r, float yc, float* lo, float* hi) {
  if (r <= 0.0f) return false;
  *lo = kInf;
  *hi = -kInf;
  AddDiscSpan(g.ax, g.ay, r, yc, lo, hi);
  if (g.len > 0.0f) {
    AddDiscSpan(g.ax + g.len * g.ux, g.ay + g.len * g.uy, r, yc, lo, hi);
    // The band between the end discs, in X = x - ax.
    const float dy = yc - g.ay;
    float blo = -kInf, bhi = kInf;
    Constrain(g.ux, dy * g.uy, 0.0f, g.len, &blo, &bhi);
    Constrain(-g.uy, dy * g.ux, -r, r, &blo, &bhi);
    if (blo <= bhi) {
      *lo = std::min(*lo, g.ax + blo);
      *hi = std::max(*hi, g.ax + bhi);
    }
  }
  return *lo <= *hi;
}

// Coverage of pixels [xs, xe) of row y (centre yc), merged into out[0 ..) with max. The
// regions are selected without branches so the loop vectorises.
void CapsuleEdgeCoverage(const CapsuleGeom& g, float yc, int xs, int xe, std::uint8_t* out) {
  const float qy = yc - g.ay;
  const int n = xe - xs;
  for (int i = 0; i < n; ++i) {
    const float qx = static_cast<float>(xs + i) + 0.5f - g.ax;
    const float s = qx * g.ux + qy * g.uy;
    const float t = std::fabs(qy * g.ux - qx * g.uy);
    const float side = s * g.c - t * g.k;
    // Past the end of the side: the distance to end b's disc; before it, to a's; one sqrt.
    const bool at_b = side > g.reach;
    const float se = at_b ? s - g.len : s;
    const float de = std::sqrt(se * se + t * t) - (at_b ? g.rb : g.ra);
    const float dm = s * g.k + t * g.c - g.ra;
    const float d = (side < 0.0f || at_b) ? de : dm;
    const float cov = std::min(std::max(0.5f - d, 0.0f), 1.0f);
    const int v = static_cast<int>(cov * 255.0f + 0.5f);
    out[i] = static_cast<std::uint8_t>(std::max<int>(out[i], v));
  }
}

// Below this inner radius the full-coverage run is too short to pay for finding it.
constexpr float kMinInnerRun = 3.0f;

void RasteriseCapsule(const CapsuleGeom& g, Tile* tile) {
  const float by = g.ay + g.len * g.uy;
  const int ys = std::max(
      tile->y0, FirstCentreAtOrAfter(std::min(g.ay, by) - g.r_out, tile->y0 - 1, tile->y1 + 1));
  const int ye = std::min(
      tile->y1, PastLastCentreAtOrBefore(std::max(g.ay, by) + g.r_out, tile->y0 - 1, tile->y1 + 1));
  for (int y = ys; y < ye; ++y) {
    const float yc = static_cast<float>(y) + 0.5f;
    float lo, hi;
    if (!CapsuleSpan(g, g.r_out, yc, &lo, &hi)) continue;
    const int xs = std::max(tile->x0, FirstCentreAtOrAfter(lo, tile->x0 - 1, tile->x1 + 1));
    const int xe = std::min(tile->x1, PastLastCentreAtOrBefore(hi, tile->x0 - 1, tile->x1 + 1));
    if (xs >= xe) continue;
    int is = xs, ie = xs;  // pixels whose coverage is certainly 1: no distance needed
    if (g.r_in >= kMinInnerRun && CapsuleSpan(g, g.r_in, yc, &lo, &hi)) {
      is = std::clamp(FirstCentreAtOrAfter(lo, tile->x0 - 1, tile->x1 + 1), xs, xe);
      ie = std::clamp(PastLastCentreAtOrBefore(hi, tile->x0 - 1, tile->x1 + 1), is, xe);
    }
    std::uint8_t* row = tile->At(xs, y);
    CapsuleEdgeCoverage(g, yc, xs, is, row);
    std::memset(row + (is - xs), 255, static_cast<std::size_t>(ie - is));
    CapsuleEdgeCoverage(g, yc, ie, xe, row + (ie - xs));
    tile->Touch(y, xs, xe);
  }
}

// Bounds of a capsule's nonzero coverage, grown by one pixel for safety.
Box CapsuleBounds(const Capsule& s) {
  const float r = std::max(s.ra, s.rb) + 1.0f;
  return {std::min(s.a.x, s.b.x) - r, std::min(s.a.y, s.b.y) - r, std::max(s.a.x, s.b.x) + r,
          std::max(s.a.y, s.b.y) + r};
}

RasterResult ValidateCapsule(const Capsule& s, int index) {
  if (!Finite(s.a.x) || !Finite(s.a.y) || !Finite(s.b.x) || !Finite(s.b.y)) {
    return {RasterStatus::kNonFiniteInput, index};
  }
  if (!GoodSize(s.ra) || !GoodSize(s.rb)) return {RasterStatus::kBadSize, index};
  return {};
}

// Capsules produced on demand by `get(i)`: a caller's array, or the segments of a polyline.
template <class Get>
class CapsuleSource {
 public:
  CapsuleSource(const Canvas& canvas, int count, Get get)
      : canvas_(canvas), count_(count), get_(get) {}
  int Count() const { return count_; }
  Box Bounds(int i) const { return CapsuleBounds(get_(i)); }
  void Rasterise(int i, Tile* tile) const {
    Capsule s;
    if (!ClipCapsule(canvas_, get_(i), &s)) return;
    CapsuleGeom g;
    PrepareCapsule(s.a.x, s.a.y, s.b.x, s.b.y, s.ra, s.rb, &g);
    RasteriseCapsule(g, tile);
  }

 private:
  const Canvas& canvas_;
  int count_;
  Get get_;
};

// Validates every capsule, then fills their union (its coverage scaled by `shade`).
template <class Get, class Shade = NoShade>
RasterResult FillCapsuleSet(const Canvas& canvas, int count, Get get, Rgba colour,
                            const Shade& shade = Shade{}) {
  if (RasterResult r = ValidateCanvas(canvas); !r.ok()) return r;
  Box all;
  for (int i = 0; i < count; ++i) {
    const Capsule s = get(i);
    if (RasterResult r = ValidateCapsule(s, i); !r.ok()) return r;
    all.Add(CapsuleBounds(s));
  }
  RectI box;
  if (count == 0 || !PixelBox(canvas, all, &box)) return {};
  FillTiles(canvas, box, CapsuleSource<Get>(canvas, count, get), colour, shade);
  return {};
}

// ---------------------------------------------------------------------------------------------
// Ellipses and falloffs: q is the pixel centre's distance from the centre in units of the radii
// (1 on the rim).

inline float EllipseQ(float dx, float dy, float inv_rx, float inv_ry) {
  const float u = dx * inv_rx, v = dy * inv_ry;
  return std::sqrt(u * u + v * v);
}

// The x-range of pixel centres strictly inside the ellipse on the row y = yc; false when none.
bool EllipseSpan(float cx, float cy, float rx, float ry, float yc, float* lo, float* hi) {
  const float v = (yc - cy) / ry;
  const float s = 1.0f - v * v;
  if (s <= 0.0f) return false;
  const float w = rx * std::sqrt(s);
  *lo = cx - w;
  *hi = cx + w;
  return true;
}

struct EllipseSource {
  float cx, cy, rx, ry, soft;
  int Count() const { return 1; }
  Box Bounds(int) const { return {cx - rx - 1.0f, cy - ry - 1.0f, cx + rx + 1.0f, cy + ry + 1.0f}; }
  void Rasterise(int, Tile* tile) const {
    const float inv_rx = 1.0f / rx, inv_ry = 1.0f / ry, inv_soft = 1.0f / soft;
    const int ys = std::max(tile->y0, FirstCentreAtOrAfter(cy - ry, tile->y0 - 1, tile->y1 + 1));
    const int ye =
        std::min(tile->y1, PastLastCentreAtOrBefore(cy + ry, tile->y0 - 1, tile->y1 + 1));
    for (int y = ys; y < ye; ++y) {
      const float yc = static_cast<float>(y) + 0.5f;
      float lo, hi;
      if (!EllipseSpan(cx, cy, rx, ry, yc, &lo, &hi)) continue;
      const int xs = std::max(tile->x0, FirstCentreAtOrAfter(lo, tile->x0 - 1, tile->x1 + 1));
      const int xe = std::min(tile->x1, PastLastCentreAtOrBefore(hi, tile->x0 - 1, tile->x1 + 1));
      if (xs >= xe) continue;
      std::uint8_t* row = tile->At(xs, y);
      for (int x = xs; x < xe; ++x) {
        const float q = EllipseQ(static_cast<float>(x) + 0.5f - cx, yc - cy, inv_rx, inv_ry);
        row[x - xs] = std::max(row[x - xs], ToCoverage((1.0f - q) * inv_soft));
      }
      tile->Touch(y, xs, xe);
    }
  }
};

// Scales coverage by clamp(1 - q, 0, 1) for a Falloff.
struct FalloffShade {
  float cx, cy, inv_rx, inv_ry;
  void operator()(int x0, int y, std::uint8_t* cov, int n) const {
    const float dy = static_cast<float>(y) + 0.5f - cy;
    for (int i = 0; i < n; ++i) {
      const float q = EllipseQ(static_cast<float>(x0 + i) + 0.5f - cx, dy, inv_rx, inv_ry);
      const float f = std::clamp(1.0f - q, 0.0f, 1.0f);
      cov[i] = static_cast<std::uint8_t>(static_cast<float>(cov[i]) * f + 0.5f);
    }
  }
};

// ---------------------------------------------------------------------------------------------
// Rings.

struct RingSource {
  float cx, cy, r_out, r_in;
  int Count() const { return 1; }
  Box Bounds(int) const {
    const float r = r_out + 1.0f;
    return {cx - r, cy - r, cx + r, cy + r};
  }
  void Rasterise(int, Tile* tile) const {
    const float reach = r_out + 0.5f, hole = r_in - 0.5f;
    const int ys = std::max(tile->y0, FirstCentreAtOrAfter(cy - reach, tile->y0 - 1, tile->y1 + 1));
    const int ye =
        std::min(tile->y1, PastLastCentreAtOrBefore(cy + reach, tile->y0 - 1, tile->y1 + 1));
    for (int y = ys; y < ye; ++y) {
      const float yc = static_cast<float>(y) + 0.5f;
      float lo = kInf, hi = -kInf;
      AddDiscSpan(cx, cy, reach, yc, &lo, &hi);
      if (lo > hi) continue;
      const int xs = std::max(tile->x0, FirstCentreAtOrAfter(lo, tile->x0 - 1, tile->x1 + 1));
      const int xe = std::min(tile->x1, PastLastCentreAtOrBefore(hi, tile->x0 - 1, tile->x1 + 1));
      if (xs >= xe) continue;
      int hs = xe, he = xe;  // the hole: coverage certainly 0
      float hlo = kInf, hhi = -kInf;
      if (hole > 0.0f) AddDiscSpan(cx, cy, hole, yc, &hlo, &hhi);
      if (hlo <= hhi) {
        hs = std::clamp(FirstCentreAtOrAfter(hlo, tile->x0 - 1, tile->x1 + 1), xs, xe);
        he = std::clamp(PastLastCentreAtOrBefore(hhi, tile->x0 - 1, tile->x1 + 1), hs, xe);
      }
      std::uint8_t* row = tile->At(xs, y);
      const float dy = yc - cy;
      for (int x = xs; x < xe; ++x) {
        if (x == hs) x = he;
        if (x >= xe) break;
        const float dx = static_cast<float>(x) + 0.5f - cx;
        const float d = std::sqrt(dx * dx + dy * dy);
        const float cov =
            std::clamp(r_out + 0.5f - d, 0.0f, 1.0f) - std::clamp(r_in + 0.5f - d, 0.0f, 1.0f);
        row[x - xs] = std::max(row[x - xs], ToCoverage(cov));
      }
      tile->Touch(y, xs, xe);
    }
  }
};

}  // namespace

const char* RasterStatusMessage(RasterStatus status) {
  switch (status) {
    case RasterStatus::kOk:
      return "ok";
    case RasterStatus::kBadCanvas:
      return "canvas has no pixels, a bad size or a stride below 4 bytes per pixel";
    case RasterStatus::kNonFiniteInput:
      return "coordinate is not finite";
    case RasterStatus::kBadSize:
      return "width or radius is negative, not finite or too large";
    case RasterStatus::kTargetTooSmall:
      return "target rectangle is too small for the figure";
  }
  return "unknown raster status";
}

RasterResult ValidateCanvas(const Canvas& c) {
  if (c.pixels == nullptr || c.width < 1 || c.height < 1 || c.width > kMaxCanvasSide ||
      c.height > kMaxCanvasSide || c.stride_bytes < 4 * c.width) {
    return {RasterStatus::kBadCanvas, -1};
  }
  return {};
}

Canvas Crop(const Canvas& canvas, const RectI& rect) {
  if (!ValidateCanvas(canvas).ok()) return {};
  // In 64 bits: rect may sit anywhere in int range.
  const long long x0 = std::max<long long>(rect.x, 0);
  const long long y0 = std::max<long long>(rect.y, 0);
  const long long x1 = std::min<long long>(static_cast<long long>(rect.x) + rect.w, canvas.width);
  const long long y1 = std::min<long long>(static_cast<long long>(rect.y) + rect.h, canvas.height);
  if (x1 <= x0 || y1 <= y0) return {};
  Canvas out = canvas;
  out.pixels = PixelAt(canvas, static_cast<int>(x0), static_cast<int>(y0));
  out.width = static_cast<int>(x1 - x0);
  out.height = static_cast<int>(y1 - y0);
  return out;
}

RasterResult Clear(const Canvas& canvas, Rgba colour) {
  if (RasterResult r = ValidateCanvas(canvas); !r.ok()) return r;
  std::uint8_t* first = canvas.pixels;
  for (int x = 0; x < canvas.width; ++x) std::memcpy(first + 4 * x, &colour, 4);
  const std::size_t row_bytes = std::size_t{4} * static_cast<std::size_t>(canvas.width);
  for (int y = 1; y < canvas.height; ++y) std::memcpy(PixelAt(canvas, 0, y), first, row_bytes);
  return {};
}

RasterResult FillRect(const Canvas& canvas, const RectF& rect, Rgba colour) {
  if (RasterResult r = ValidateCanvas(canvas); !r.ok()) return r;
  if (!Finite(rect.x) || !Finite(rect.y) || !Finite(rect.w) || !Finite(rect.h)) {
    return {RasterStatus::kNonFiniteInput, 0};
  }
  if (!(rect.w > 0.0f) || !(rect.h > 0.0f)) return {};
  const float fx0 = std::max(rect.x, 0.0f), fy0 = std::max(rect.y, 0.0f);
  const float fx1 = std::min(rect.x + rect.w, float(canvas.width));
  const float fy1 = std::min(rect.y + rect.h, float(canvas.height));
  RectI box;
  if (!(fx0 < fx1) || !(fy0 < fy1) || !PixelBox(canvas, {fx0, fy0, fx1, fy1}, &box)) return {};
  constexpr int kChunk = 256;
  float cover_x[kChunk];
  std::uint8_t cov[kChunk];
  for (int cx = box.x; cx < box.x + box.w; cx += kChunk) {
    const int n = std::min(kChunk, box.x + box.w - cx);
    for (int i = 0; i < n; ++i) {
      const float px = static_cast<float>(cx + i);
      cover_x[i] = std::min(px + 1.0f, fx1) - std::max(px, fx0);
    }
    for (int y = box.y; y < box.y + box.h; ++y) {
      const float py = static_cast<float>(y);
      const float cover_y = std::min(py + 1.0f, fy1) - std::max(py, fy0);
      for (int i = 0; i < n; ++i) cov[i] = ToCoverage(cover_x[i] * cover_y);
      BlendSpan(PixelAt(canvas, cx, y), cov, n, colour);
    }
  }
  return {};
}

RasterResult FillCapsules(const Canvas& canvas, std::span<const Capsule> shapes, Rgba colour) {
  if (shapes.size() > std::size_t{kMaxShapes}) return {RasterStatus::kBadSize, -1};
  const Capsule* data = shapes.data();
  return FillCapsuleSet(
      canvas, static_cast<int>(shapes.size()), [data](int i) { return data[i]; }, colour);
}

RasterResult DrawLine(const Canvas& canvas, Vec2 a, Vec2 b, float width, Rgba colour) {
  const Capsule s{a, b, width * 0.5f, width * 0.5f};
  return FillCapsules(canvas, std::span<const Capsule>(&s, 1), colour);
}

RasterResult FillDisc(const Canvas& canvas, Vec2 centre, float radius, Rgba colour) {
  const Capsule s{centre, centre, radius, radius};
  return FillCapsules(canvas, std::span<const Capsule>(&s, 1), colour);
}

RasterResult DrawRing(const Canvas& canvas, Vec2 centre, float radius, float thickness,
                      Rgba colour) {
  if (RasterResult r = ValidateCanvas(canvas); !r.ok()) return r;
  if (!Finite(centre.x) || !Finite(centre.y)) return {RasterStatus::kNonFiniteInput, 0};
  if (!GoodSize(radius) || !GoodSize(thickness)) return {RasterStatus::kBadSize, 0};
  if (thickness <= 0.0f) return {};
  if (thickness >= radius) return FillDisc(canvas, centre, radius, colour);
  const RingSource ring{centre.x, centre.y, radius, radius - thickness};
  RectI box;
  if (!PixelBox(canvas, ring.Bounds(0), &box)) return {};
  FillTiles(canvas, box, ring, colour);
  return {};
}

RasterResult Veil(const Canvas& canvas, Rgba colour) {
  if (RasterResult r = ValidateCanvas(canvas); !r.ok()) return r;
  if (colour.a == 0) return {};
  // Over an opaque pixel the alpha stays 255, which is also what src.A = 255 gives; so every
  // byte of a run of opaque pixels is Div255(add + byte * inv) with add repeating every 4
  // bytes. Everything fits 16 bits (add + byte * inv <= 255 * 255), so the block loop below
  // vectorises eight bytes at a time.
  const std::uint16_t a = colour.a, inv = static_cast<std::uint16_t>(255 - a);
  constexpr int kBlock = 64;  // bytes: 16 pixels
  std::uint16_t add[kBlock];
  for (int i = 0; i < kBlock; i += 4) {
    add[i] = static_cast<std::uint16_t>(colour.r * a);
    add[i + 1] = static_cast<std::uint16_t>(colour.g * a);
    add[i + 2] = static_cast<std::uint16_t>(colour.b * a);
    add[i + 3] = static_cast<std::uint16_t>(255 * a);
  }
  constexpr int kChunk = 256;  // pixels whose alpha is checked at once
  std::uint8_t full[kChunk];
  std::memset(full, 255, sizeof full);
  for (int y = 0; y < canvas.height; ++y) {
    std::uint8_t* row = PixelAt(canvas, 0, y);
    for (int x0 = 0; x0 < canvas.width; x0 += kChunk) {
      const int n = std::min(kChunk, canvas.width - x0);
      std::uint8_t* px = row + 4 * x0;
      unsigned alpha_and = 255;
      for (int i = 0; i < n; ++i) alpha_and &= px[4 * i + 3];
      if (alpha_and != 255) {
        BlendSpan(px, full, n, colour);
        continue;
      }
      const int bytes = 4 * n;
      int i = 0;
      for (; i + kBlock <= bytes; i += kBlock) {
        std::uint8_t* b = px + i;
        for (int j = 0; j < kBlock; ++j) {
          std::uint16_t v = static_cast<std::uint16_t>(add[j] + b[j] * inv + 128);
          b[j] = static_cast<std::uint8_t>((v + (v >> 8)) >> 8);
        }
      }
      for (; i < bytes; ++i) {
        std::uint16_t v = static_cast<std::uint16_t>(add[i % kBlock] + px[i] * inv + 128);
        px[i] = static_cast<std::uint8_t>((v + (v >> 8)) >> 8);
      }
    }
  }
  return {};
}

RasterResult FillSoftEllipse(const Canvas& canvas, Vec2 centre, float rx, float ry, float softness,
                             Rgba colour) {
  if (RasterResult r = ValidateCanvas(canvas); !r.ok()) return r;
  if (!Finite(centre.x) || !Finite(centre.y)) return {RasterStatus::kNonFiniteInput, 0};
  if (!Finite(rx) || !Finite(ry) || std::fabs(rx) > kMaxShapeSize ||
      std::fabs(ry) > kMaxShapeSize || !(softness >= 0.0f && softness <= 1.0f)) {
    return {RasterStatus::kBadSize, 0};
  }
  if (!(rx > 0.0f) || !(ry > 0.0f)) return {};
  const float soft = std::max(softness, 1.0f / std::min(rx, ry));
  const EllipseSource ellipse{centre.x, centre.y, rx, ry, soft};
  RectI box;
  if (!PixelBox(canvas, ellipse.Bounds(0), &box)) return {};
  FillTiles(canvas, box, ellipse, colour);
  return {};
}

RasterResult FillCapsulesFaded(const Canvas& canvas, std::span<const Capsule> shapes, Rgba colour,
                               const Falloff& falloff) {
  if (shapes.size() > std::size_t{kMaxShapes}) return {RasterStatus::kBadSize, -1};
  if (!Finite(falloff.centre.x) || !Finite(falloff.centre.y)) {
    return {RasterStatus::kNonFiniteInput, -1};
  }
  if (!Finite(falloff.rx) || !Finite(falloff.ry) || std::fabs(falloff.rx) > kMaxShapeSize ||
      std::fabs(falloff.ry) > kMaxShapeSize) {
    return {RasterStatus::kBadSize, -1};
  }
  if (RasterResult r = ValidateCanvas(canvas); !r.ok()) return r;
  if (!(falloff.rx > 0.0f) || !(falloff.ry > 0.0f)) return {};
  // Only the ellipse's box can be touched: crop to it, and shift the shapes with the view.
  const Box fall{falloff.centre.x - falloff.rx, falloff.centre.y - falloff.ry,
                 falloff.centre.x + falloff.rx, falloff.centre.y + falloff.ry};
  RectI box;
  if (!PixelBox(canvas, fall, &box)) return {};
  const Canvas view = Crop(canvas, box);
  const float ox = static_cast<float>(box.x), oy = static_cast<float>(box.y);
  const Capsule* data = shapes.data();
  const FalloffShade shade{falloff.centre.x - ox, falloff.centre.y - oy, 1.0f / falloff.rx,
                           1.0f / falloff.ry};
  return FillCapsuleSet(
      view, static_cast<int>(shapes.size()),
      [data, ox, oy](int i) {
        Capsule s = data[i];
        s.a = {s.a.x - ox, s.a.y - oy};
        s.b = {s.b.x - ox, s.b.y - oy};
        return s;
      },
      colour, shade);
}

RasterResult DrawPolyline(const Canvas& canvas, std::span<const StrokePoint> points, Rgba colour) {
  if (points.size() > std::size_t{kMaxShapes}) return {RasterStatus::kBadSize, -1};
  const StrokePoint* p = points.data();
  const int n = static_cast<int>(points.size());
  // Segment i joins points i and i + 1; a single point is a disc. Errors name the point.
  auto get = [p, n](int i) {
    const StrokePoint& a = p[i];
    const StrokePoint& b = p[std::min(i + 1, n - 1)];
    return Capsule{{a.x, a.y}, {b.x, b.y}, a.width * 0.5f, b.width * 0.5f};
  };
  for (int i = 0; i < n; ++i) {
    if (!Finite(p[i].x) || !Finite(p[i].y)) return {RasterStatus::kNonFiniteInput, i};
    if (!GoodSize(0.5f * p[i].width)) return {RasterStatus::kBadSize, i};
  }
  return FillCapsuleSet(canvas, std::max(n - 1, std::min(n, 1)), get, colour);
}

RasterResult DrawPolyline(const Canvas& canvas, std::span<const Vec2> points, float width,
                          Rgba colour) {
  if (points.size() > std::size_t{kMaxShapes}) return {RasterStatus::kBadSize, -1};
  const Vec2* p = points.data();
  const int n = static_cast<int>(points.size());
  const float r = width * 0.5f;
  auto get = [p, n, r](int i) { return Capsule{p[i], p[std::min(i + 1, n - 1)], r, r}; };
  for (int i = 0; i < n; ++i) {
    if (!Finite(p[i].x) || !Finite(p[i].y)) return {RasterStatus::kNonFiniteInput, i};
  }
  if (!GoodSize(r)) return {RasterStatus::kBadSize, 0};
  return FillCapsuleSet(canvas, std::max(n - 1, std::min(n, 1)), get, colour);
}

}  // namespace sketchmo::raster
