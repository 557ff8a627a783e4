// SPDX-License-Identifier: MIT
#include "core/retrieval/view_fit.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/skeleton/skeleton.h"

namespace sketchmo {
namespace {

// The search lattice: azimuth offsets in units of 22.5/32 deg over [-32, 32], elevations in
// units of 0.625 deg over [0, 64] from -15 deg. The coarse grid steps 16 units and each round
// of the pattern search halves the step, so every view visited is a lattice point and its
// sines and cosines come from these tables, not from std::sin per evaluation.
constexpr int kLattice = 32;
constexpr int kElevationSteps = 64;

struct Tables {
  std::array<double, 2 * kLattice + 1> cos_a, sin_a;
  std::array<double, kElevationSteps + 1> cos_e, sin_e;
  Tables() {
    for (int k = -kLattice; k <= kLattice; ++k) {
      const double d = kFitAzimuthHalfRange * k / kLattice;
      cos_a[k + kLattice] = std::cos(d);
      sin_a[k + kLattice] = std::sin(d);
    }
    for (int k = 0; k <= kElevationSteps; ++k) {
      const double e =
          kFitElevationMin + (kFitElevationMax - kFitElevationMin) * k / kElevationSteps;
      cos_e[k] = std::cos(e);
      sin_e[k] = std::sin(e);
    }
  }
};

const Tables& LatticeTables() {
  static const Tables tables;  // thread-safe initialisation, no allocation
  return tables;
}

// Sums of sketch coordinate x pose coordinate over the joints: (sx*px, sx*py, sx*pz, sy*px,
// sy*py, sy*pz), the only sketch data a view's Procrustes fit needs.
using Moments = std::array<double, 6>;

// A view: the camera's right and up axes' coefficients (see ProjectPose).
struct View {
  double ca, sa, ce, se;
};

// |C|^2 / |Q|^2 for the projection Q of `pose` in view `v` and the sketch moments `m`, where
// C = sum conj(s_j) q_j (complex numbers): the residual of the best similarity from Q onto
// the centred sketch S is |S|^2 - |C|^2 / |Q|^2.
double Explained(const PoseShape& pose, const Moments& m, const View& v) {
  const double uu = v.ca * v.ca * pose.xx - 2 * v.ca * v.sa * pose.xz + v.sa * v.sa * pose.zz;
  const double dd = v.sa * v.sa * pose.xx + 2 * v.sa * v.ca * pose.xz + v.ca * v.ca * pose.zz;
  const double yd = v.sa * pose.xy + v.ca * pose.yz;
  const double vv = v.ce * v.ce * pose.yy - 2 * v.ce * v.se * yd + v.se * v.se * dd;
  const double q2 = uu + vv;
  if (!(q2 > 0)) return 0;
  // u = ca x - sa z; w = ce y - se (sa x + ca z); s = (sx, sy).
  const double re = v.ca * m[0] - v.sa * m[2] + v.ce * m[4] - v.se * (v.sa * m[3] + v.ca * m[5]);
  const double im = v.ce * m[1] - v.se * (v.sa * m[0] + v.ca * m[2]) - (v.ca * m[3] - v.sa * m[5]);
  return (re * re + im * im) / q2;
}

// Labelling l's moments, and a lower bound on the residual of any view's fit in it: no
// similarity of any orthographic view fits better than the best linear map of the 3D joints
// onto the sketch, |S|^2 - sum over rows r of m_r M^-1 m_r^T (less a margin for rounding).
double LabellingBound(const SketchJoints& sketch, const PoseShape& pose, int l, Moments* out) {
  Moments& ml = *out;
  ml.fill(0);
  for (int j = 0; j < kJointCount; ++j) {
    const double sx = sketch.centred[l][2 * j], sy = sketch.centred[l][2 * j + 1];
    const double* p = &pose.p[3 * j];
    ml[0] += sx * p[0];
    ml[1] += sx * p[1];
    ml[2] += sx * p[2];
    ml[3] += sy * p[0];
    ml[4] += sy * p[1];
    ml[5] += sy * p[2];
  }
  double explained = 0;
  for (int r = 0; r < 2; ++r) {
    const double* mr = &ml[3 * r];
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) explained += mr[i] * pose.inverse[3 * i + k] * mr[k];
  }
  return (sketch.norm_sq - explained) * (1 - 1e-9) - 1e-12 * sketch.norm_sq;
}

}  // namespace

float FitLowerBound(const SketchJoints& sketch, const PoseShape& pose) {
  double least = std::numeric_limits<double>::infinity();
  Moments m;
  for (int l = 0; l < kFitLabellings; ++l)
    least = std::min(least, LabellingBound(sketch, pose, l, &m));
  // FitView's error is float(sqrt(residual / scale)) of a residual above every labelling's
  // bound; the same expression of the least bound is no larger (rounding is monotone).
  const double scale = sketch.height * sketch.height * kJointCount;
  return static_cast<float>(std::sqrt(std::max(0.0, least) / scale));
}

bool PrepareSketchJoints(const std::array<Posture2D, kFitLabellings>& labellings,
                         SketchJoints* out) {
  for (int l = 0; l < kFitLabellings; ++l) {
    double mx = 0, my = 0;
    for (const Point2& p : labellings[l]) {
      mx += p.x;
      my += p.y;
    }
    mx /= kJointCount;
    my /= kJointCount;
    double n2 = 0;
    for (int j = 0; j < kJointCount; ++j) {
      const double x = labellings[l][j].x - mx, y = labellings[l][j].y - my;
      out->centred[l][2 * j] = x;
      out->centred[l][2 * j + 1] = y;
      n2 += x * x + y * y;
    }
    out->norm_sq = n2;
  }
  const Posture2D& s = labellings[0];
  auto len = [&](int a, int b) { return std::hypot(s[a].x - s[b].x, s[a].y - s[b].y); };
  out->height = len(kHead, kNeck) + len(kNeck, kSpine) + len(kSpine, kPelvis) +
                0.5 * (len(kPelvis, kLKnee) + len(kLKnee, kLFoot) + len(kPelvis, kRKnee) +
                       len(kRKnee, kRFoot));
  return std::isfinite(out->norm_sq) && out->norm_sq > 0 && out->height > 0;
}

void PreparePoseShape(const Pose3D& pose, PoseShape* out) {
  double mx = 0, my = 0, mz = 0;
  for (const Point3& p : pose) {
    mx += p.x;
    my += p.y;
    mz += p.z;
  }
  mx /= kJointCount;
  my /= kJointCount;
  mz /= kJointCount;
  *out = PoseShape{};
  for (int j = 0; j < kJointCount; ++j) {
    const double x = pose[j].x - mx, y = pose[j].y - my, z = pose[j].z - mz;
    out->p[3 * j] = x;
    out->p[3 * j + 1] = y;
    out->p[3 * j + 2] = z;
    out->xx += x * x;
    out->yy += y * y;
    out->zz += z * z;
    out->xy += x * y;
    out->xz += x * z;
    out->yz += y * z;
  }
  auto bone = [&](int a, int b) {
    return std::sqrt((pose[a].x - pose[b].x) * (pose[a].x - pose[b].x) +
                     (pose[a].y - pose[b].y) * (pose[a].y - pose[b].y) +
                     (pose[a].z - pose[b].z) * (pose[a].z - pose[b].z));
  };
  out->height = bone(kHead, kNeck) + bone(kNeck, kSpine) + bone(kSpine, kPelvis) +
                0.5 * (bone(kPelvis, kLKnee) + bone(kLKnee, kLFoot) + bone(kPelvis, kRKnee) +
                       bone(kRKnee, kRFoot));
  // A flat pose (all joints in a plane) has singular moments; the ridge keeps the inverse
  // finite and changes the bound by ~1e-12 of it (FitView leaves a margin far above that).
  const double ridge = 1e-12 * (out->xx + out->yy + out->zz) + 1e-300;
  const double a = out->xx + ridge, b = out->xy, c = out->xz, d = out->yy + ridge, e = out->yz,
               f = out->zz + ridge;
  const double c00 = d * f - e * e, c01 = c * e - b * f, c02 = b * e - c * d;
  const double det = a * c00 + b * c01 + c * c02;
  const double inv = det != 0 ? 1 / det : 0;
  out->inverse = {c00 * inv,
                  c01 * inv,
                  c02 * inv,
                  c01 * inv,
                  (a * f - c * c) * inv,
                  (b * c - a * e) * inv,
                  c02 * inv,
                  (b * c - a * e) * inv,
                  (a * d - b * b) * inv};
}

bool FitView(const SketchJoints& sketch, const PoseShape& pose, double centre_azimuth, float beat,
             ViewFit* fit) {
  const Tables& t = LatticeTables();
  // Residuals are compared unnormalised: error = sqrt(residual / 12) / height.
  const double scale = sketch.height * sketch.height * kJointCount;
  const double beat_residual = std::isfinite(beat) ? static_cast<double>(beat) * beat * scale
                                                   : std::numeric_limits<double>::infinity();
  std::array<Moments, kFitLabellings> m;
  std::array<double, kFitLabellings> bound;
  bool any = false;
  for (int l = 0; l < kFitLabellings; ++l) {
    bound[l] = LabellingBound(sketch, pose, l, &m[l]);
    any |= bound[l] < beat_residual;
  }
  if (!any) return false;

  const double cc = std::cos(centre_azimuth), sc = std::sin(centre_azimuth);
  auto view = [&](int ka, int ke) {
    const double c = t.cos_a[ka + kLattice], s = t.sin_a[ka + kLattice];
    return View{cc * c - sc * s, sc * c + cc * s, t.cos_e[ke], t.sin_e[ke]};
  };
  // Coarse 5 x 5 grid, every labelling that the bound leaves in.
  struct Best {
    double explained = -1;
    int ka = 0, ke = 0;
  };
  std::array<Best, kFitLabellings> coarse;
  for (int ka = -kLattice; ka <= kLattice; ka += kLattice / 2) {
    for (int ke = 0; ke <= kElevationSteps; ke += kElevationSteps / 4) {
      const View v = view(ka, ke);
      for (int l = 0; l < kFitLabellings; ++l) {
        if (bound[l] >= beat_residual) continue;
        const double e = Explained(pose, m[l], v);
        if (e > coarse[l].explained) coarse[l] = {e, ka, ke};
      }
    }
  }
  // Refine the labellings from the most promising; one whose bound is no better than the best
  // refined residual so far cannot win.
  std::array<int, kFitLabellings> order = {0, 1, 2, 3};
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return coarse[a].explained > coarse[b].explained; });
  double best_residual = std::numeric_limits<double>::infinity();
  Best best;
  int best_l = -1;
  for (int l : order) {
    if (bound[l] >= std::min(beat_residual, best_residual)) continue;
    Best b = coarse[l];
    for (int step = kLattice / 4; step >= 1; step /= 2) {
      const Best centre = b;
      for (int da = -1; da <= 1; ++da) {
        for (int de = -1; de <= 1; ++de) {
          if (da == 0 && de == 0) continue;
          const int ka = centre.ka + da * step, ke = centre.ke + de * step;
          if (ka < -kLattice || ka > kLattice || ke < 0 || ke > kElevationSteps) continue;
          const double e = Explained(pose, m[l], view(ka, ke));
          if (e > b.explained) b = {e, ka, ke};
        }
      }
    }
    const double residual = std::max(0.0, sketch.norm_sq - b.explained);
    if (residual < best_residual) {
      best_residual = residual;
      best = b;
      best_l = l;
    }
  }
  if (best_l < 0) return false;
  fit->error = static_cast<float>(std::sqrt(best_residual / scale));
  fit->azimuth = static_cast<float>(centre_azimuth + kFitAzimuthHalfRange * best.ka / kLattice);
  fit->elevation = static_cast<float>(kFitElevationMin + (kFitElevationMax - kFitElevationMin) *
                                                             best.ke / kElevationSteps);
  fit->labelling = best_l;
  return fit->error < beat;
}

float AcrossBoneError(const SketchJoints& sketch, const PoseShape& pose, const ViewFit& fit) {
  const double ca = std::cos(fit.azimuth), sa = std::sin(fit.azimuth);
  const double ce = std::cos(fit.elevation), se = std::sin(fit.elevation);
  // The projection as Explained's (u right, w up), then the similarity z = conj(C) / |Q|^2
  // that maps it onto the centred sketch.
  std::array<double, 2 * kJointCount> q;
  double re = 0, im = 0, q2 = 0;
  const auto& s = sketch.centred[static_cast<std::size_t>(fit.labelling)];
  for (int j = 0; j < kJointCount; ++j) {
    const double x = pose.p[3 * j], y = pose.p[3 * j + 1], z = pose.p[3 * j + 2];
    const double u = ca * x - sa * z, w = ce * y - se * (sa * x + ca * z);
    q[2 * j] = u;
    q[2 * j + 1] = w;
    re += s[2 * j] * u + s[2 * j + 1] * w;
    im += s[2 * j] * w - s[2 * j + 1] * u;
    q2 += u * u + w * w;
  }
  if (!(q2 > 0) || !(sketch.height > 0)) return 0;
  const double zr = re / q2, zi = -im / q2;
  double sum = 0;
  for (const JointPair& b : kBones) {
    const double bx = q[2 * b.to] - q[2 * b.from], by = q[2 * b.to + 1] - q[2 * b.from + 1];
    const double cx = zr * bx - zi * by, cy = zr * by + zi * bx;  // the pose's bone, mapped
    const double dx = (s[2 * b.to] - s[2 * b.from]) - cx;
    const double dy = (s[2 * b.to + 1] - s[2 * b.from + 1]) - cy;
    const double length = std::hypot(cx, cy);
    // A bone seen end on has no direction: all of its difference counts.
    const double across = length > 1e-9 * sketch.height ? (dy * cx - dx * cy) / length
                                                         : std::hypot(dx, dy);
    sum += across * across;
  }
  return static_cast<float>(std::sqrt(sum / kBoneCount) / sketch.height);
}

bool FitPosture(const SketchJoints& sketch, const PoseShape& pose, double centre_azimuth,
                float beat, ViewFit* fit) {
  if (!FitView(sketch, pose, centre_azimuth, beat, fit)) return false;
  fit->error = static_cast<float>(fit->error + kBoneWeight * AcrossBoneError(sketch, pose, *fit));
  return fit->error < beat;
}

}  // namespace sketchmo
