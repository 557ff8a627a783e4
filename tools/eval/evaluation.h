// SPDX-License-Identifier: MIT
// The evaluation of sketchmo-eval: simulated sketches of bundle frames, sent through the kiosk's
// path (LabelSketch -> Engine), scored against the 3D truth, for several retrieval methods on
// the same queries. Protocol and definitions: EVAL.md beside this file.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/bundle/bundle.h"
#include "core/result/result.h"
#include "core/retrieval/retrieval.h"
#include "tools/eval/simulator.h"

namespace sketchmo::eval {

// Mean joint error between two 3D poses in body heights (ChainHeight of `query`), after moving
// both pelvises to the origin and turning `candidate` about Y to fit `query` best (least
// squares). With any_labelling, the least error over the four left/right labellings of the
// candidate (a stick figure does not say which limb is left); otherwise the labels as they are.
double PoseError(const Pose3D& query, const Pose3D& candidate, bool any_labelling);

// Angular distance in degrees of an azimuth (radians) from the nearest of the 8 views, [0, 22.5].
double ViewOffsetDeg(double azimuth);

// Baseline features of a 2D posture (EVAL.md §Baselines), written to out[0..count).
inline constexpr int kLimbDirectionDims = 2 * kBoneCount;     // 22
inline constexpr int kJointCoordinateDims = 2 * kJointCount;  // 24
void LimbDirectionFeatures(const Posture2D& posture, float* out);
void JointCoordinateFeatures(const Posture2D& posture, float* out);

struct EvalOptions {
  std::uint64_t seed = 1;
  int queries = 1000;                 // single-posture queries
  int sequences = 300;                // sequence queries (2..4 sketches)
  double accept_error = 0.10;         // acceptable: PoseError <= this (body heights)
  double strict_accept_error = 0.08;  // the strict threshold (about 13 cm mean joint error)
  // Rare postures: a query frame is rare when fewer than rare_share of `rarity_draws` key
  // postures drawn uniformly from the bundle (stream 4 of the seed, per query) are acceptable
  // for it at accept_error. 0 draws: no rarity estimate (no query is rare).
  int rarity_draws = 400;
  double rare_share = 0.05;
  double same_motion_s = 0.5;   // "same motion" window
  double sequence_gap_s = 0.5;  // least time between two postures of a sequence
  SimulatorParams sim;
  bool brute_force = false;  // exact either way; only speed differs (above 128 dims single
                             // postures always scan: there the tree is slower)
};

// One simulated query, shared by every method.
struct SingleQuery {
  int motion = 0, frame = 0;  // playback frame of the motion
  double time_s = 0, azimuth = 0, elevation = 0, view_offset_deg = 0;
  Pose3D pose{};                  // the frame's 3D pose
  bool labelled = false;          // LabelSketch accepted the strokes
  int sketch_status = 0;          // its SketchStatus
  int strokes = 0;                // how many strokes the simulator drew
  Posture2D joints{};             // its output (pixels, y up)
  double random_match_share = 1;  // share of random key postures acceptable for the frame
  bool rare = false;              // random_match_share < EvalOptions::rare_share
};

struct SequenceQuery {
  int motion = 0;
  std::vector<int> frames;
  std::vector<Pose3D> poses;  // the frames' 3D poses, for the posture-equivalent success
  double azimuth = 0, elevation = 0;
  bool labelled = false;  // every sketch of it was accepted
  std::vector<Posture2D> joints;
};

// Simulated queries from the bundle's playback frames: a motion uniformly, then a frame
// uniformly; azimuth uniform on the circle, elevation uniform in [0, max]. The choice of
// frames and views and each sketch's distortions come from separate streams of the seed, so
// changing a simulator strength changes nothing else.
// The elevation range is options.sim's [elevation_min_deg, elevation_max_deg].
std::vector<SingleQuery> MakeSingleQueries(const Bundle& bundle, const EvalOptions& options);
std::vector<SequenceQuery> MakeSequenceQueries(const Bundle& bundle, const EvalOptions& options);

enum class FeatureKind : std::uint8_t { k2gpd, kLimbDirections, kJointCoordinates };

// How a row ranks its candidates (QueryOptions::method and SequenceOptions::method):
// kDescriptorDistance is the paper's pipeline, kReranked the engine's default (a pool by
// descriptor, re-ranked by the fine measure, core/retrieval/RETRIEVAL.md). Rows whose queries
// carry no joints (features made elsewhere) are ranked by descriptor either way.
// kRerankedByFit is the re-ranking as first built: a pool of the 32 nearest by descriptor (no
// second search), candidates in fit order, no consensus (core/retrieval/consensus.h).
enum class RowRanking : std::uint8_t { kDescriptorDistance, kReranked, kRerankedByFit };
const char* RankingName(RowRanking ranking);  // "descriptor", "reranked", "reranked-by-fit"

// A retrieval method: an engine over its own index (a bundle sharing the main bundle's motions
// and key postures but with its own features), or over the main bundle itself.
class Method {
 public:
  // Each fails when the engine refuses the bundle it makes (Engine::Init's message).
  // The loaded bundle as it is: the kiosk's method.
  static Result<std::unique_ptr<Method>> FromBundle(
      std::string name, const Bundle* bundle, RowRanking ranking = RowRanking::kDescriptorDistance);
  // The 2GPD restricted to `dims` (indices into the 783), from a precomputed full matrix
  // (KeyposeDescriptors) of `base`'s index points.
  // With a re-ranked `ranking`, the baselines' queries carry the sketch's joints too, so the
  // same fine measure re-ranks a pool that their own features chose.
  static Result<std::unique_ptr<Method>> From2gpd(
      std::string name, const Bundle& base, const std::vector<float>& full,
      const std::vector<int>& dims, RowRanking ranking = RowRanking::kDescriptorDistance);
  static Result<std::unique_ptr<Method>> FromFeatures(
      std::string name, const Bundle& base, FeatureKind kind,
      RowRanking ranking = RowRanking::kDescriptorDistance);

  const std::string& name() const { return name_; }
  int dims() const { return engine_.bundle().dims; }
  FeatureKind kind() const { return kind_; }
  RowRanking ranking() const { return ranking_; }
  // The query for a labelled sketch in all four labellings; false when not finite.
  bool Prepare(const Posture2D& joints, SketchQuery* out) const;
  Engine& engine() { return engine_; }

 private:
  // `m` with its engine made over `bundle`.
  static Result<std::unique_ptr<Method>> Started(std::unique_ptr<Method> m, const Bundle* bundle);

  std::string name_;
  FeatureKind kind_ = FeatureKind::k2gpd;
  RowRanking ranking_ = RowRanking::kDescriptorDistance;
  std::unique_ptr<Bundle> owned_;
  Engine engine_;
};

// The full 783-dim 2GPD of every index point of `bundle` (point-major), computed from its key
// postures with its descriptor parameters, exactly as the builder does.
std::vector<float> KeyposeDescriptors(const Bundle& bundle);

struct SingleOutcome {
  bool top1 = false, top4 = false;      // an acceptable posture among the first 1 / 4
  bool top4_strict = false;             // ... with the labels as drawn
  bool tight1 = false, tight4 = false;  // acceptable at the strict threshold (strict_accept_error)
  bool same1 = false, same4 = false;    // same motion within +-same_motion_s
  bool top4_several = false;            // top 4 without one-per-motion diversification
  bool view1 = false, view4 = false;    // 2D: the candidate as seen from its view (ViewError)
  double best_error = 9;                // least PoseError among the 4 (9 when refused or none)
  double first_error = 9;               // PoseError of the first candidate
};

// Mean 2D joint error in body heights (ChainHeight of `query`) between `query` seen from
// (azimuth, elevation) and `candidate` seen from database view `view`, both pelvis-centred,
// the least over the candidate's four labellings: "looks like the drawing's target from where
// the user stood", which the 3D measure cannot see when two poses differ only in depth.
double ViewError(const Pose3D& query, double azimuth, double elevation, const Pose3D& candidate,
                 int view);

struct MethodResult {
  std::string name;
  int dims = 0;
  std::vector<SingleOutcome> single;   // per SingleQuery
  std::vector<std::uint8_t> seq_rank;  // per SequenceQuery: 1-based rank of the motion, 0 = none
  // Per SequenceQuery: 1-based rank of the first motion that holds every drawn posture in
  // order (MotionHoldsInOrder) or is the source motion; 0 = none.
  std::vector<std::uint8_t> seq_equiv_rank;
  RowRanking ranking = RowRanking::kDescriptorDistance;
  double seconds = 0;
};

// True when `motion` of `bundle` has key postures k_1 <= k_2 <= ... (in time; one key posture
// may serve consecutive sketches) with PoseError(poses[i], k_i) <= accept_error, any
// labelling: the motion holds every drawn posture in order.
bool MotionHoldsInOrder(const Bundle& bundle, int motion, const std::vector<Pose3D>& poses,
                        double accept_error);

// Share of `draws` key postures drawn uniformly from `bundle` with `rng` that are acceptable
// for `pose` (the rarity estimate of EvalOptions::rarity_draws).
double RandomMatchShare(const Bundle& bundle, const Pose3D& pose, int draws, double accept_error,
                        Rng& rng);

MethodResult RunMethod(Method& method, const std::vector<SingleQuery>& singles,
                       const std::vector<SequenceQuery>& sequences, const EvalOptions& options);

// An experimental selection, not the paper's: dims ranked best first by a Fisher-like ratio,
// the variance of a dimension across key postures over its mean squared change when the same
// posture is sketched (simulator -> LabelSketch, best labelling). `samples` key postures are
// drawn from their own stream of options.seed (stream 3), at random azimuths, so the ranking
// never sees the evaluation's queries; it does see the same distortion model (say so with
// its figures).
std::vector<int> SketchFisherRanking(const Bundle& bundle, const EvalOptions& options, int samples);

// Share of `singles` for which some key posture of the bundle is acceptable: the ceiling of
// top-k success that the key-posture sampling leaves.
double OracleShare(const Bundle& bundle, const std::vector<SingleQuery>& singles,
                   double accept_error);

}  // namespace sketchmo::eval
