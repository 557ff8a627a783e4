// SPDX-License-Identifier: MIT
#include "firmware_app/flow/flow.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/projection/projection.h"
#include "firmware_app/messages/messages.h"
#include "firmware_app/flow/lessons.h"

namespace sketchmo::kiosk {
namespace {

constexpr double kAttractMaxSeconds = 8.0;
constexpr double kOrbitRadiansPerPixel = 0.01;

}  // namespace

Status Flow::Init(const FlowConfig& config, const Bundle* bundle, Retriever* retriever) {
  ready_ = false;
  if (!config.Validate() || retriever == nullptr) {
    return Status::Fail(
        "kiosk flow: bad configuration (canvas at least 64x64, timeout > 0, a retriever)");
  }
  Start(config, bundle && !bundle->motions.empty() ? bundle : nullptr, retriever);
  ready_ = true;
  return Status::Ok();
}

Status Flow::InitOutOfOrder(const FlowConfig& config, const std::string& staff_note) {
  ready_ = false;
  if (!config.Validate()) {
    return Status::Fail("kiosk flow: bad configuration (canvas at least 64x64, timeout > 0)");
  }
  Start(config, nullptr, nullptr);
  Enter(Screen::kOutOfOrder, 0);
  message_ = staff_note;
  return Status::Ok();  // ready_ stays false: nothing a visitor does reaches the missing engine
}

void Flow::Start(const FlowConfig& config, const Bundle* bundle, Retriever* retriever) {
  config_ = config;
  bundle_ = bundle;
  retriever_ = retriever;
  outcomes_.clear();
  timeouts_ = 0;
  ignored_taps_ = 0;
  started_ = false;
  connected_ = true;
  language_ = config.start_language;
  attract_lesson_ = 0;
  attract_motion_ = bundle_ ? NextAttractMotion(-1) : 0;
  ResetToAttract(0);
}

void Flow::Enter(Screen s, std::int64_t time_us) {
  // The attract screen has no buttons, so leaving it by a stroke needs no grace.
  tap_grace_until_us_ = screen_ == Screen::kAttract ? time_us : time_us + config_.tap_grace_us;
  screen_ = s;
  screen_since_us_ = time_us;
  gesture_ = Gesture::kNone;
  pressed_ = Button::kNone;
}

void Flow::Activity(std::int64_t time_us) {
  now_us_ = std::max(now_us_, time_us);
  last_activity_us_ = now_us_;
}

void Flow::ClearStrokes() {
  stroke_count_ = 0;
  in_stroke_ = false;
  progress_ = SketchProgress{};
  overlay_known_ = 0;
  provisional_count_ = 0;
  message_.clear();
}

void Flow::ResetToAttract(std::int64_t time_us) {
  ClearStrokes();
  candidate_count_ = 0;
  sequence_size_ = 0;
  result_count_ = 0;
  playback_ = PlaybackState{};
  attract_time_s_ = 0;
  attract_teaching_ = false;  // back in attract, a motion comes first
  Enter(Screen::kAttract, time_us);
}

double Flow::MotionDuration(int motion) const {
  if (!bundle_ || motion < 0 || motion >= static_cast<int>(bundle_->motions.size())) return 0;
  const BundleMotion& m = bundle_->motions[static_cast<std::size_t>(motion)];
  if (m.playback_fps <= 0 || m.playback_frames < 1) return 0;
  return (m.playback_frames - 1) / m.playback_fps;
}

int Flow::NextAttractMotion(int motion) const {
  const int n = static_cast<int>(bundle_->motions.size());
  if (n == 0) return 0;
  for (int k = 1; k <= n; ++k) {
    const int m = (motion + k + n) % n;
    if (bundle_->motions[static_cast<std::size_t>(m)].curated_title) return m;
  }
  return (motion + 1 + n) % n;  // no curated titles: every motion in turn
}

void Flow::Tick(std::int64_t time_us) {
  if (!ready_) return;
  if (!started_) {
    started_ = true;
    last_tick_us_ = time_us;
    last_activity_us_ = time_us;
    screen_since_us_ = time_us;
  }
  now_us_ = std::max(now_us_, time_us);
  const double dt = std::max<std::int64_t>(0, now_us_ - last_tick_us_) * 1e-6;
  last_tick_us_ = now_us_;

  if (screen_ != Screen::kAttract && !in_stroke_ &&
      now_us_ - last_activity_us_ >= config_.idle_timeout_us) {
    ++timeouts_;
    language_ = config_.start_language;  // the next visitor starts in the kiosk's language
    ResetToAttract(now_us_);
    return;
  }
  if (screen_ == Screen::kAttract && bundle_) {
    attract_time_s_ += dt;
    if (attract_teaching_) {
      const std::span<const Lesson> lessons = Lessons();
      if (attract_time_s_ > LessonDuration(lessons[static_cast<std::size_t>(attract_lesson_)])) {
        attract_time_s_ = 0;
        attract_teaching_ = false;
        attract_lesson_ = (attract_lesson_ + 1) % static_cast<int>(lessons.size());
      }
    } else {
      const double length = std::min(kAttractMaxSeconds, MotionDuration(attract_motion_));
      if (attract_time_s_ > length) {
        attract_time_s_ = 0;
        attract_teaching_ = true;
        attract_motion_ = NextAttractMotion(attract_motion_);
      }
    }
  }
  if (screen_ == Screen::kPlayback && playback_.playing) {
    const double length = MotionDuration(playback_.motion);
    playback_.time_s += dt * playback_.speed;
    if (playback_.time_s > length) {
      if (playback_.loop && length > 0) {
        playback_.time_s = std::fmod(playback_.time_s, length);
      } else {
        playback_.time_s = length;
        playback_.playing = false;
      }
    }
  }
}

// Reads the strokes so far (the same reading LabelSketch makes when they are complete), and
// refreshes the overlay, the prompt and the provisional candidates from it.
void Flow::UpdateProgress() {
  std::array<StrokeView, kMaxFlowStrokes> views{};
  for (int i = 0; i < stroke_count_; ++i) {
    views[static_cast<std::size_t>(i)] = {strokes_[static_cast<std::size_t>(i)].points.data(),
                                          strokes_[static_cast<std::size_t>(i)].count};
  }
  ReadSketchProgress({views.data(), static_cast<std::size_t>(stroke_count_)}, config_.sketch,
                     &progress_);
  overlay_known_ = progress_.known_joints;
  for (int j = 0; j < kJointCount; ++j) {
    const Point2 p = progress_.labelling.joints[j];
    overlay_[static_cast<std::size_t>(j)] = {p.x, -p.y};
  }
  provisional_count_ = 0;
  if (progress_.status == SketchStatus::kOk && progress_.has_body &&
      progress_.arms + progress_.legs >= 2) {
    provisional_count_ =
        retriever_->Provisional(progress_.labelling.joints, progress_.known_joints, provisional_);
  }
}

void Flow::BeginStroke(const PointerSample& p) {
  if (stroke_count_ >= kMaxFlowStrokes) {
    message_ = EnglishText(Msg::kTooManyStrokes);
    gesture_ = Gesture::kNone;
    return;
  }
  FlowStroke& s = strokes_[static_cast<std::size_t>(stroke_count_)];
  s.count = 0;
  in_stroke_ = true;
  gesture_ = Gesture::kStroke;
  message_.clear();
  AppendToStroke(p);
}

void Flow::AppendToStroke(const PointerSample& p) {
  FlowStroke& s = strokes_[static_cast<std::size_t>(stroke_count_)];
  // A full stroke keeps moving its last point, so the end is where the pen lifted.
  const int at = std::min(s.count, kMaxFlowStrokePoints - 1);
  s.points[static_cast<std::size_t>(at)] = {p.x, p.y};
  s.pressure[static_cast<std::size_t>(at)] = std::clamp(p.pressure, 0.0f, 1.0f);
  s.count = at + 1;
}

void Flow::PointerDown(const PointerSample& p) {
  if (!ready_) return;
  Activity(p.time_us);
  last_pointer_ = {p.x, p.y};
  gesture_ = Gesture::kNone;
  const float fx = Fx(p.x), fy = Fy(p.y);
  if (screen_ == Screen::kAttract && HitButton(screen_, fx, fy, buttons()) == Button::kNone) {
    ClearStrokes();
    Enter(Screen::kDrawing, p.time_us);
    if (kDrawArea.Contains(fx, fy)) BeginStroke(p);
    return;
  }
  const Button b = HitButton(screen_, fx, fy, buttons());
  if (b != Button::kNone || (screen_ != Screen::kDrawing && InTapGrace())) {
    // A tap this soon after the screen changed was aimed at the screen before: ignored.
    if (InTapGrace()) {
      ++ignored_taps_;
      return;
    }
    gesture_ = Gesture::kButton;
    pressed_ = b;
    return;
  }
  switch (screen_) {
    case Screen::kDrawing:
      if (kDrawArea.Contains(fx, fy)) BeginStroke(p);
      break;
    case Screen::kCandidates:
    case Screen::kResults: {
      const int n = screen_ == Screen::kCandidates ? candidate_count_ : result_count_;
      for (int i = 0; i < n; ++i) {
        if (TileRect(i).Contains(fx, fy)) {
          gesture_ = Gesture::kTile;
          pressed_index_ = i;
        }
      }
      break;
    }
    case Screen::kStrip:
      for (int i = 0; i < std::min(sequence_size_, kStripSlots); ++i) {
        if (StripRemoveRect(i).Contains(fx, fy)) {
          gesture_ = Gesture::kRemove;
          pressed_index_ = i;
        }
      }
      break;
    case Screen::kPlayback:
      if (kTimeline.Contains(fx, fy)) {
        gesture_ = Gesture::kScrub;
        ScrubTo((fx - kTimeline.x0) / (kTimeline.x1 - kTimeline.x0));
      } else if (kPlaybackFigure.Contains(fx, fy)) {
        gesture_ = Gesture::kOrbit;
      }
      break;
    case Screen::kAttract:
    case Screen::kOutOfOrder:  // not reached: ready_ is false out of order
      break;
  }
}

void Flow::PointerMove(const PointerSample& p) {
  if (!ready_) return;
  Activity(p.time_us);
  hover_ = {p.x, p.y};
  switch (gesture_) {
    case Gesture::kStroke:
      if (in_stroke_) AppendToStroke(p);
      break;
    case Gesture::kOrbit:
      playback_.azimuth -= (p.x - last_pointer_.x) * kOrbitRadiansPerPixel;
      playback_.elevation = std::clamp(
          playback_.elevation + (p.y - last_pointer_.y) * kOrbitRadiansPerPixel, -1.2, 1.2);
      break;
    case Gesture::kScrub:
      ScrubTo((Fx(p.x) - kTimeline.x0) / (kTimeline.x1 - kTimeline.x0));
      break;
    default:
      break;
  }
  last_pointer_ = {p.x, p.y};
}

void Flow::PointerUp(const PointerSample& p) {
  if (!ready_) return;
  Activity(p.time_us);
  const float fx = Fx(p.x), fy = Fy(p.y);
  const Gesture g = gesture_;
  gesture_ = Gesture::kNone;
  switch (g) {
    case Gesture::kStroke: {
      if (!in_stroke_) break;
      AppendToStroke(p);
      in_stroke_ = false;
      const FlowStroke& s = strokes_[static_cast<std::size_t>(stroke_count_)];
      double length = 0;
      for (int i = 1; i < s.count; ++i) {
        length += std::hypot(s.points[i].x - s.points[i - 1].x, s.points[i].y - s.points[i - 1].y);
      }
      if (length < config_.min_stroke_px) break;  // a tap on the canvas draws nothing
      ++stroke_count_;
      UpdateProgress();  // no search by itself: the visitor presses Search
      break;
    }
    case Gesture::kButton: {
      const Button b = pressed_;
      pressed_ = Button::kNone;
      if (HitButton(screen_, fx, fy, buttons()) == b) Press(b, p.time_us);
      break;
    }
    case Gesture::kTile:
      if (TileRect(pressed_index_).Contains(fx, fy)) {
        if (screen_ == Screen::kCandidates)
          PickCandidate(pressed_index_, p.time_us);
        else if (screen_ == Screen::kResults)
          OpenResult(pressed_index_, p.time_us);
      }
      break;
    case Gesture::kRemove:
      if (StripRemoveRect(pressed_index_).Contains(fx, fy))
        RemovePosture(pressed_index_, p.time_us);
      break;
    default:
      break;
  }
}

void Flow::Hover(float x, float y, std::int64_t time_us) {
  if (!ready_) return;
  Activity(time_us);
  hovering_ = true;
  hover_ = {x, y};
}

void Flow::HoverEnd(std::int64_t time_us) {
  now_us_ = std::max(now_us_, time_us);
  hovering_ = false;
}

void Flow::Undo(std::int64_t time_us) {
  if (!ready_) return;
  Activity(time_us);
  if (screen_ != Screen::kDrawing || in_stroke_ || stroke_count_ == 0) return;
  --stroke_count_;
  message_.clear();
  UpdateProgress();
}

void Flow::DeviceLost(std::int64_t time_us) {
  now_us_ = std::max(now_us_, time_us);
  connected_ = false;
  hovering_ = false;
  if (in_stroke_) in_stroke_ = false;  // half a stroke is not what the visitor meant
  if (gesture_ == Gesture::kStroke) gesture_ = Gesture::kNone;
}

void Flow::DeviceBack(std::int64_t time_us) {
  now_us_ = std::max(now_us_, time_us);
  connected_ = true;
}

void Flow::Submit(std::int64_t time_us) {
  SketchOutcome outcome;
  outcome.time_us = time_us;
  outcome.strokes = stroke_count_;
  std::array<StrokeView, kMaxFlowStrokes> views{};
  for (int i = 0; i < stroke_count_; ++i) {
    views[static_cast<std::size_t>(i)] = {strokes_[static_cast<std::size_t>(i)].points.data(),
                                          strokes_[static_cast<std::size_t>(i)].count};
  }
  LabelledSketch labelled;
  const SketchStatus st = LabelSketch({views.data(), static_cast<std::size_t>(stroke_count_)},
                                      config_.sketch, &labelled);
  candidate_count_ = 0;
  if (st != SketchStatus::kOk) {
    message_ = SketchStatusMessage(st);
    if (st == SketchStatus::kWrongStrokeCount) {
      char drew[48];
      const std::string count = std::to_string(stroke_count_);
      const MsgArg args[] = {{"count", count.c_str()}};
      FormatMessage(EnglishText(Msg::kYouDrew), args, drew, sizeof drew);
      message_ = message_ + " " + drew;
    }
    outcome.refusal = message_;
  } else {
    sketch_posture_ = labelled.joints;
    for (int j = 0; j < kJointCount; ++j) {
      overlay_[static_cast<std::size_t>(j)] = {labelled.joints[j].x, -labelled.joints[j].y};
    }
    overlay_known_ = static_cast<std::uint16_t>((1u << kJointCount) - 1);
    provisional_count_ = 0;
    const QueryStatus qs = retriever_->Prepare(labelled.joints, &query_);
    if (qs == QueryStatus::kOk) {
      candidate_count_ = retriever_->Candidates(query_, candidates_);
    }
    if (qs != QueryStatus::kOk || candidate_count_ == 0) {
      message_ = qs != QueryStatus::kOk ? QueryStatusMessage(qs)
                                        : EnglishText(Msg::kNoPostureFound);
      outcome.refusal = message_;
    } else {
      outcome.answered = true;
      outcome.candidates.assign(candidates_.begin(), candidates_.begin() + candidate_count_);
      message_.clear();
      Enter(Screen::kCandidates, time_us);
    }
  }
  if (static_cast<int>(outcomes_.size()) >= kMaxOutcomes) outcomes_.erase(outcomes_.begin());
  outcomes_.push_back(std::move(outcome));
}

void Flow::PickCandidate(int i, std::int64_t time_us) {
  if (screen_ != Screen::kCandidates || i < 0 || i >= candidate_count_) return;
  Activity(time_us);
  if (!outcomes_.empty()) outcomes_.back().picked = i;
  AddToSequence(&candidates_[static_cast<std::size_t>(i)], time_us);
}

void Flow::AddToSequence(const Candidate* pick, std::int64_t time_us) {
  if (sequence_size_ >= kMaxSequence) {
    message_ = EnglishText(Msg::kStripFull);
    Enter(Screen::kStrip, time_us);
    return;
  }
  SequenceEntry& e = sequence_[static_cast<std::size_t>(sequence_size_++)];
  e.query = query_;
  e.posture = sketch_posture_;
  e.has_pick = pick != nullptr;
  e.pick = pick ? *pick : Candidate{};
  if (!outcomes_.empty()) outcomes_.back().added = true;
  message_.clear();
  Enter(Screen::kStrip, time_us);
}

void Flow::RemovePosture(int i, std::int64_t time_us) {
  if (screen_ != Screen::kStrip || i < 0 || i >= sequence_size_) return;
  Activity(time_us);
  for (int j = i; j + 1 < sequence_size_; ++j) {
    sequence_[static_cast<std::size_t>(j)] = sequence_[static_cast<std::size_t>(j + 1)];
  }
  --sequence_size_;
  message_.clear();
  if (sequence_size_ == 0) {
    ClearStrokes();
    Enter(Screen::kDrawing, time_us);
  }
}

void Flow::FindMotions(std::int64_t time_us) {
  if (sequence_size_ == 0) return;
  std::array<SketchQuery, kMaxSequence> queries;
  std::array<Pick, kMaxSequence> picks{};
  int pick_count = 0;
  for (int i = 0; i < sequence_size_; ++i) {
    const SequenceEntry& e = sequence_[static_cast<std::size_t>(i)];
    queries[static_cast<std::size_t>(i)] = e.query;
    if (e.has_pick) picks[static_cast<std::size_t>(pick_count++)] = {i, e.pick.point};
  }
  const std::span<const SketchQuery> qs{queries.data(), static_cast<std::size_t>(sequence_size_)};
  // The visitor's picks first (they pin the motion), then the unpinned ranking.
  result_count_ = 0;
  QueryStatus status = QueryStatus::kOk;
  if (pick_count > 0) {
    result_count_ = retriever_->Sequence(qs, {picks.data(), static_cast<std::size_t>(pick_count)},
                                         results_, &status);
  }
  std::array<SequenceMatch, kTileCount> more;
  const int n = retriever_->Sequence(qs, {}, more, &status);
  for (int i = 0; i < n && result_count_ < kTileCount; ++i) {
    bool dup = false;
    for (int j = 0; j < result_count_; ++j)
      dup |=
          results_[static_cast<std::size_t>(j)].motion == more[static_cast<std::size_t>(i)].motion;
    if (!dup)
      results_[static_cast<std::size_t>(result_count_++)] = more[static_cast<std::size_t>(i)];
  }
  if (result_count_ == 0) {
    message_ = status != QueryStatus::kOk ? QueryStatusMessage(status)
                                          : EnglishText(Msg::kNoMotionFound);
    return;
  }
  message_.clear();
  Enter(Screen::kResults, time_us);
}

void Flow::OpenResult(int i, std::int64_t time_us) {
  if (screen_ != Screen::kResults || i < 0 || i >= result_count_ || !bundle_) return;
  Activity(time_us);
  const SequenceMatch& m = results_[static_cast<std::size_t>(i)];
  playback_ = PlaybackState{};
  playback_.motion = m.motion;
  playback_.keypose_count = 0;
  for (int s = 0; s < sequence_size_ && s < kMaxSequence; ++s) {
    if (m.keypose[static_cast<std::size_t>(s)] >= 0) {
      playback_.keyposes[static_cast<std::size_t>(playback_.keypose_count++)] =
          m.keypose[static_cast<std::size_t>(s)];
    }
  }
  for (int s = 0; s < sequence_size_; ++s) {
    if (m.view[static_cast<std::size_t>(s)] >= 1) {
      playback_.azimuth = ViewAzimuth(m.view[static_cast<std::size_t>(s)]);
      break;
    }
  }
  Enter(Screen::kPlayback, time_us);
}

void Flow::ScrubTo(double fraction) {
  playback_.time_s = std::clamp(fraction, 0.0, 1.0) * MotionDuration(playback_.motion);
}

void Flow::Press(Button button, std::int64_t time_us) {
  if (!ready_) return;
  Activity(time_us);
  switch (button) {
    case Button::kUndo:
      Undo(time_us);
      break;
    case Button::kClear:
      ClearStrokes();
      break;
    case Button::kSearch:
      if (screen_ == Screen::kDrawing && !in_stroke_) Submit(time_us);
      break;
    case Button::kKeepDrawing:
      Enter(Screen::kDrawing, time_us);
      break;
    case Button::kUseSketch:
      if (screen_ == Screen::kCandidates) AddToSequence(nullptr, time_us);
      break;
    case Button::kAddPosture:
      ClearStrokes();
      Enter(Screen::kDrawing, time_us);
      break;
    case Button::kFindMotions:
      FindMotions(time_us);
      break;
    case Button::kNewSketch:
      ResetToAttract(time_us);
      Enter(Screen::kDrawing, time_us);
      break;
    case Button::kBackToStrip:
      Enter(Screen::kStrip, time_us);
      break;
    case Button::kPlayPause:
      playback_.playing = !playback_.playing;
      if (playback_.playing && playback_.time_s >= MotionDuration(playback_.motion)) {
        playback_.time_s = 0;
      }
      break;
    case Button::kSpeed:
      playback_.speed = playback_.speed < 0.75 ? 1.0 : playback_.speed < 1.5 ? 2.0 : 0.5;
      break;
    case Button::kLoop:
      playback_.loop = !playback_.loop;
      break;
    case Button::kBackToResults:
      Enter(Screen::kResults, time_us);
      break;
    case Button::kLanguage0:
    case Button::kLanguage1:
    case Button::kLanguage2:
    case Button::kLanguage3:
      if (LanguageOf(button) < config_.languages) language_ = LanguageOf(button);
      break;
    case Button::kNone:
      break;
  }
}

}  // namespace sketchmo::kiosk
