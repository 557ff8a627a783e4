// SPDX-License-Identifier: MIT
// The 2D Geometric Posture Descriptor (2GPD) of docs/METHOD.md §2: 12 points in, 717 features /
// 783 dimensions out, every dimension in [0, 1]. Fixed-size types only; nothing here allocates
// except DimensionName(), which is for tools and reports, never for the query path.
//
// Dimension order (see DESCRIPTOR.md beside this file for the full spec):
//   [  0,  66) jj_dist(a,b)      joint-joint distance / H, clamped to 1
//   [ 66, 198) jj_dir_x/y(a,b)   unit vector a -> b, x then y for each pair
//   [198, 458) jl_dist(j;l)      distance of joint j from the line l / H, clamped to 1
//   [458, 783) ll_angle(l1,l2)   angle between two lines' directions, in [0, pi]
// Pairs (a,b) run a < b in joint order; joint-line entries run line by line, then by joint;
// line pairs run l1 < l2 in line order.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>

#include "core/skeleton/pose.h"
#include "core/skeleton/skeleton.h"

namespace sketchmo {

// Bump when the meaning or order of any dimension changes; bundles record it.
inline constexpr int kDescriptorVersion = 1;

inline constexpr int kJointPairCount = kJointCount * (kJointCount - 1) / 2;  // 66
inline constexpr int kJointLineCount = kLineCount * (kJointCount - 2);      // 260
inline constexpr int kLinePairCount = kLineCount * (kLineCount - 1) / 2;    // 325
inline constexpr int kFeatureCount =
    kJointPairCount * 2 + kJointLineCount + kLinePairCount;  // 717
inline constexpr int kDimensionCount =
    kJointPairCount * 3 + kJointLineCount + kLinePairCount;  // 783

// Beyond the 2GPD, a bundle may select the joint coordinates (DESCRIPTOR.md "Joint
// coordinates"): each joint but the pelvis, x then y, pelvis-relative over H, as
// (v / H + 1) / 2 clamped to [0, 1]. They let the index's pool follow the joints that the
// re-ranking stage fits (core/retrieval/RETRIEVAL.md, stage 1).
inline constexpr int kJointCoordinateOffset = kDimensionCount;              // 783
inline constexpr int kJointCoordinateDims = 2 * (kJointCount - 1);         // 22
inline constexpr int kFeatureDimensionCount = kDimensionCount + kJointCoordinateDims;  // 805
inline constexpr bool IsJointCoordinateDim(int dim) {
  return dim >= kJointCoordinateOffset && dim < kFeatureDimensionCount;
}

inline constexpr int kDistanceOffset = 0;
inline constexpr int kDirectionOffset = kDistanceOffset + kJointPairCount;
inline constexpr int kJointLineOffset = kDirectionOffset + 2 * kJointPairCount;
inline constexpr int kAngleOffset = kJointLineOffset + kJointLineCount;
static_assert(kAngleOffset + kLinePairCount == kDimensionCount);
static_assert(kFeatureCount == 717 && kDimensionCount == 783);

enum class DescriptorStatus : std::uint8_t {
  kOk = 0,
  kNonFiniteInput,  // a joint coordinate is NaN or infinite; the output is left untouched
  kBadParams,       // DescriptorParams::Validate() failed; the output is left untouched
};

// A descriptor ready for the index: every dimension in [0, 1].
using Descriptor = std::array<float, kDimensionCount>;

// Discretisation of docs/METHOD.md §2. The defaults are provisional until the evaluation picks them.
struct DescriptorParams {
  int distance_bins = 16;      // n_d: equal bins over [0, 1] of a distance / H
  int angle_bins = 16;         // n_a: equal bins over [0, pi]
  int direction_sectors = 16;  // n_s: sectors of the circle, the first centred on +x
  // True when both bin counts are in [1, kMaxBins] and the sector count is even and in
  // [2, kMaxSectors] (an even count keeps a mirrored sketch's sectors exact mirrors).
  bool Validate() const;

  static constexpr int kMaxBins = 1024;
  static constexpr int kMaxSectors = 64;
};

// The descriptor before discretisation, in natural units.
struct RawDescriptor {
  double body_height = 0.0;  // H actually used, in input units (0 when all joints coincide)
  std::array<double, kJointPairCount> distance{};   // / H, clamped to [0, 1]
  std::array<Point2, kJointPairCount> direction{};  // unit vector, or (0, 0) when coincident
  std::array<double, kJointLineCount> joint_line{};  // / H, clamped to [0, 1]
  std::array<double, kLinePairCount> angle{};        // radians in [0, pi]
};

class SelectedDescriptorPlan;

// The parameters with their derived tables (sector centres, bin widths), prepared once and
// reused for every posture. Fill with PrepareQuantiser().
class DescriptorQuantiser {
 public:
  const DescriptorParams& params() const { return params_; }

 private:
  friend DescriptorStatus PrepareQuantiser(const DescriptorParams&, DescriptorQuantiser*);
  friend void DiscretiseDescriptor(const RawDescriptor&, const DescriptorQuantiser&,
                                   Descriptor*);
  friend DescriptorStatus ComputeSelected(const Posture2D&, const DescriptorQuantiser&,
                                          const SelectedDescriptorPlan&, float*);
  DescriptorParams params_;
  double inv_distance_bins_ = 0, inv_angle_bins_ = 0;
  std::array<double, DescriptorParams::kMaxSectors> centre_x_{}, centre_y_{};
};

// A readable message for a status ("ok", "joint coordinate is not finite", ...).
const char* DescriptorStatusMessage(DescriptorStatus status);

// The raw descriptor of a posture. Degenerate geometry has defined, finite values:
// - body height H = max(|Head - mid(LFoot, RFoot)|, half the unfolded height, i.e.
//   Head-Neck-Spine-Pelvis plus the mean leg length); when that is below 1e-9 of the largest
//   joint-joint distance, H falls back to that largest distance; when all joints coincide,
//   H = 0 and every distance is 0;
// - two joints closer than 1e-9 H have direction (0, 0);
// - a line shorter than 1e-9 H is "zero-length": a joint's distance to it is the distance to
//   its point, and its angle with any line is pi/2.
DescriptorStatus ComputeRawDescriptor(const Posture2D& posture, RawDescriptor* out);

// Checks `params` and fills `out` with its tables; kBadParams leaves `out` untouched.
DescriptorStatus PrepareQuantiser(const DescriptorParams& params, DescriptorQuantiser* out);

// Discretise a raw descriptor into [0, 1] (DESCRIPTOR.md §Discretisation):
// distances and angles/pi go to n equal bins, half-open [k/n, (k+1)/n) with the last closed,
// and are replaced by the bin's upper edge (k+1)/n; a direction becomes the centre unit vector
// c of the sector whose centre is nearest (ties: the lower sector index, judged on the dot
// products computed in double, see DESCRIPTOR.md), stored as (c + 1) / 2; a (0, 0) direction is
// stored as (0.5, 0.5).
void DiscretiseDescriptor(const RawDescriptor& raw, const DescriptorQuantiser& quantiser,
                          Descriptor* out);

// The same scaling to [0, 1] without bins (for baselines and tests).
void ScaleDescriptor(const RawDescriptor& raw, Descriptor* out);

// ComputeRawDescriptor followed by DiscretiseDescriptor; the one entry point the builder and
// the kiosk share.
DescriptorStatus ComputeDescriptor(const Posture2D& posture, const DescriptorQuantiser& quantiser,
                                   Descriptor* out);
// The same, preparing the tables on every call: for one-off use only (tests, tools).
DescriptorStatus ComputeDescriptor(const Posture2D& posture, const DescriptorParams& params,
                                   Descriptor* out);

// A chosen list of dimensions (a bundle's selected dims), sorted once into what each needs so
// that ComputeSelected() computes only those (DESCRIPTOR.md "Selected dimensions only").
// Fixed size (about 3 KB), no heap; fill with PrepareSelectedPlan().
class SelectedDescriptorPlan {
 public:
  int size() const { return count_; }  // dimensions written per posture

 private:
  friend bool PrepareSelectedPlan(std::span<const int>, SelectedDescriptorPlan*);
  friend DescriptorStatus ComputeSelected(const Posture2D&, const DescriptorQuantiser&,
                                          const SelectedDescriptorPlan&, float*);
  // One wanted dimension: where it goes in the output and the indices it is made from
  // (distance: pair; direction: slot in direction_pairs_, component; joint-line: line, joint;
  // angle: two lines).
  struct Entry {
    std::uint16_t out;
    std::uint8_t a, b;
  };
  enum Family { kDistance, kDirection, kJointLine, kAngle, kJointCoordinate, kFamilyCount };
  std::array<Entry, kFeatureDimensionCount> entries_{};  // grouped by family, in that order
  std::array<std::uint16_t, kFamilyCount> end_{};  // family f: [end_[f - 1], end_[f])
  // The pairs whose direction is wanted, each once (both components share its sector).
  std::array<std::uint8_t, kJointPairCount> direction_pairs_{};
  int direction_pair_count_ = 0;
  std::array<std::uint8_t, kLineCount> angle_lines_{};  // lines whose direction angle is needed
  int angle_line_count_ = 0;
  int count_ = 0;
};

// Plans the dimensions `dims` (each in [0, kFeatureDimensionCount): the 2GPD's 783, then the
// joint coordinates; any order, repeats allowed), output i being dimension dims[i]. False,
// `out` untouched, when a dimension is out of range or there are more than
// kFeatureDimensionCount.
bool PrepareSelectedPlan(std::span<const int> dims, SelectedDescriptorPlan* out);

// out[i] = ComputeDescriptor(posture, quantiser)[dims[i]] for the plan's 2GPD dims, bitwise,
// and JointCoordinate(posture, dims[i]) for its joint coordinates, with the same status
// (kNonFiniteInput for any non-finite joint, `out` untouched), computing only what those
// dimensions need. Allocates nothing.
DescriptorStatus ComputeSelected(const Posture2D& posture, const DescriptorQuantiser& quantiser,
                                 const SelectedDescriptorPlan& plan, float* out);

// Joint-coordinate dimension `dim` (IsJointCoordinateDim) of a posture: (v / H + 1) / 2 as a
// float, clamped to [0, 1], v the joint's x or y minus the pelvis's and H the 2GPD's body
// height (0.5 when H = 0). The joint is 1 + (dim - 783) / 2, x for even dim - 783. For tests
// and tools; ComputeSelected computes the same values. kNonFiniteInput as ComputeDescriptor.
DescriptorStatus JointCoordinate(const Posture2D& posture, int dim, float* out);

// Readable name of dimension `dim` in [0, kFeatureDimensionCount), e.g. "jj_dist(LHand,RFoot)",
// "jj_dir_y(Neck,Head)", "jl_dist(Head;LFoot->Pelvis)", "ll_angle(Pelvis->Spine,Head->LHand)",
// "joint_x(LHand)".
std::string DimensionName(int dim);

// Index tables of the dimension order, for tests and tools.
struct JointLineEntry {
  std::uint8_t line;
  std::uint8_t joint;
};
struct LinePair {
  std::uint8_t first;
  std::uint8_t second;
};
const std::array<JointPair, kJointPairCount>& JointPairTable();
const std::array<JointLineEntry, kJointLineCount>& JointLineTable();
const std::array<LinePair, kLinePairCount>& LinePairTable();
// Index in JointPairTable() of the unordered pair {a, b}, a != b.
int JointPairIndex(int a, int b);

}  // namespace sketchmo
