// SPDX-License-Identifier: MIT
#include "tools/builder/keyposes.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace sketchmo::builder {
namespace {

using Relative = std::array<Point3, kJointCount>;

Relative ToRelative(const Pose3D& p) {
  Relative r;
  for (int j = 0; j < kJointCount; ++j)
    r[j] = {p[j].x - p[kPelvis].x, p[j].y - p[kPelvis].y, p[j].z - p[kPelvis].z};
  return r;
}

// Largest joint distance between frame i and the interpolation between frames a and b.
double InterpolationError(const std::vector<Relative>& r, int a, int b, int i) {
  const double t = static_cast<double>(i - a) / (b - a);
  double worst = 0;
  for (int j = 0; j < kJointCount; ++j) {
    const Point3 pa = r[a][j], pb = r[b][j], pi = r[i][j];
    const double dx = pa.x + t * (pb.x - pa.x) - pi.x;
    const double dy = pa.y + t * (pb.y - pa.y) - pi.y;
    const double dz = pa.z + t * (pb.z - pa.z) - pi.z;
    worst = std::max(worst, dx * dx + dy * dy + dz * dz);
  }
  return std::sqrt(worst);
}

}  // namespace

KeyposeResult ExtractKeyposes(const std::vector<Pose3D>& frames, const std::vector<bool>& bad,
                              double max_error_m) {
  KeyposeResult out;
  // Work on the good frames only, remembering where each came from.
  std::vector<int> source;
  std::vector<Relative> rel;
  for (int i = 0; i < static_cast<int>(frames.size()); ++i) {
    if (i < static_cast<int>(bad.size()) && bad[i]) continue;
    source.push_back(i);
    rel.push_back(ToRelative(frames[i]));
  }
  const int n = static_cast<int>(rel.size());
  if (n == 0) return out;
  if (n == 1) {
    out.frames = {source[0]};
    return out;
  }
  std::vector<bool> keep(n, false);
  keep[0] = keep[n - 1] = true;
  // Iterative split (Douglas-Peucker): a stack of spans still to check.
  std::vector<std::pair<int, int>> spans = {{0, n - 1}};
  while (!spans.empty()) {
    const auto [a, b] = spans.back();
    spans.pop_back();
    int worst_i = -1;
    double worst = max_error_m;
    for (int i = a + 1; i < b; ++i) {
      const double e = InterpolationError(rel, a, b, i);
      if (e > worst) {
        worst = e;
        worst_i = i;
      }
    }
    if (worst_i < 0) continue;
    keep[worst_i] = true;
    spans.push_back({a, worst_i});
    spans.push_back({worst_i, b});
  }
  // Final error, measured independently of the splitting order.
  int prev = 0;
  for (int i = 1; i < n; ++i) {
    if (!keep[i]) continue;
    for (int k = prev + 1; k < i; ++k)
      out.max_error_m = std::max(out.max_error_m, InterpolationError(rel, prev, i, k));
    prev = i;
  }
  for (int i = 0; i < n; ++i)
    if (keep[i]) out.frames.push_back(source[i]);
  return out;
}

}  // namespace sketchmo::builder
