// SPDX-License-Identifier: MIT
// The kiosk's screens as a state machine: attract -> drawing -> candidates -> key-posture strip
// -> results -> playback, and back to attract after an idle timeout; or, with no usable bundle,
// out of order (InitOutOfOrder: one screen that ignores all input). Pure logic: pointer input
// in canvas pixels and the time (microseconds, any origin, never decreasing) are passed in;
// nothing here reads a clock, a device or a file, or draws. Searches go through a Retriever so
// tests can run it without a bundle. Strokes, candidates and the sequence live in fixed arrays
// inside the Flow object (make it once; it is large); only the message text and the log of
// submitted sketches kept for the report (outcomes(), REPORT.md) allocate.
//
// Gestures: a contact that starts on a button of the current screen is a tap (the button fires
// when the contact ends over it); on the drawing screen any other contact that starts in the
// drawing area is a stroke; in attract, a contact on a language button switches the language,
// and any other contact starts drawing and becomes the first stroke. Nothing is searched by surprise: only Search submits what is drawn (a refusal says
// why), and for FlowConfig::tap_grace_us after any screen change a contact on a button or a
// tile is ignored, so a tap aimed at the last screen never lands on the new one. While the
// visitor draws, the strokes so far are read after every stroke (core/sketch's progress): the
// prompt says what to draw next, and once the body and two limbs are there, provisional
// candidates are shown. Undo (eraser, side button, Undo button) removes the last stroke.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/bundle/bundle.h"
#include "core/result/result.h"
#include "core/retrieval/retrieval.h"
#include "core/sketch/sketch.h"
#include "firmware_app/flow/layout.h"

namespace sketchmo::kiosk {

// The searches the flow needs (firmware_app/app's EngineRetriever in the kiosk, a fake in
// tests).
class Retriever {
 public:
  virtual ~Retriever() = default;
  virtual QueryStatus Prepare(const Posture2D& sketch, SketchQuery* out) = 0;
  // Best candidates, distinct motions, nearest first; returns how many.
  virtual int Candidates(const SketchQuery& query, std::span<Candidate> out) = 0;
  virtual int Sequence(std::span<const SketchQuery> sketches, std::span<const Pick> picks,
                       std::span<SequenceMatch> out, QueryStatus* status) = 0;
  // Provisional candidates of a figure still being drawn: the joints of `sketch` (y up) whose
  // bit is set in `known_joints`. None by default (a retriever without the matcher).
  virtual int Provisional(const Posture2D& /*sketch*/, std::uint16_t /*known_joints*/,
                          std::span<Candidate> /*out*/) {
    return 0;
  }
};

struct FlowConfig {
  int width = 1920;  // canvas pixels
  int height = 1080;
  std::int64_t idle_timeout_us = 90'000'000;
  double min_stroke_px = 4.0;  // shorter contacts in the drawing area are ignored (a tap)
  // After a screen change, contacts on buttons and tiles are ignored this long.
  std::int64_t tap_grace_us = 500'000;
  SketchParams sketch{};
  // Languages offered on the attract screen (1: no language buttons), and the one each visitor
  // starts in (after an idle timeout the kiosk returns to it).
  int languages = 1;
  int start_language = 0;
  bool left_handed = false;  // every button mirrored left to right (layout.h's ButtonSet)
  // Playback draws the trails of the hands and feet (the kiosk's --trail). The flow only
  // carries it to the renderer.
  bool trail = false;
  bool Validate() const {
    return width >= 64 && height >= 64 && idle_timeout_us > 0 && sketch.Validate() &&
           languages >= 1 && languages <= kLanguageButtons && start_language >= 0 &&
           start_language < languages;
  }
};

// One pointer sample in canvas pixels (y down); pressure in [0, 1].
struct PointerSample {
  float x = 0, y = 0;
  float pressure = 1.0f;
  std::int64_t time_us = 0;
};

inline constexpr int kMaxFlowStrokes = 16;
inline constexpr int kMaxFlowStrokePoints = 1024;

struct FlowStroke {
  int count = 0;
  std::array<Point2, kMaxFlowStrokePoints> points;  // canvas pixels, y down
  std::array<float, kMaxFlowStrokePoints> pressure;
};

// What happened to one submitted sketch (for the report and the screen).
struct SketchOutcome {
  std::int64_t time_us = 0;
  int strokes = 0;
  bool answered = false;
  std::string refusal;  // the visitor-facing reason when refused
  std::vector<Candidate> candidates;
  int picked = -1;     // index into candidates, or -1
  bool added = false;  // went into the key-posture strip
};

struct SequenceEntry {
  SketchQuery query;
  Posture2D posture{};  // as labelled (y up)
  bool has_pick = false;
  Candidate pick{};
};

struct PlaybackState {
  int motion = -1;  // bundle motion index
  double time_s = 0;
  bool playing = true;
  double speed = 1.0;
  bool loop = true;
  double azimuth = 0, elevation = 0.15;      // radians
  std::array<int, kMaxSequence> keyposes{};  // matched key postures, -1 = none
  int keypose_count = 0;
};

class Flow {
 public:
  // `bundle` may be null (no attract animation, no playback); `retriever` must outlive the
  // flow. Fails on a bad config.
  Status Init(const FlowConfig& config, const Bundle* bundle, Retriever* retriever);
  // The out-of-order state, when there is no bundle to search: the flow stays on
  // Screen::kOutOfOrder, ignores all input, and message() is `staff_note` (the error, for the
  // staff line of the screen and the report). Fails on a bad config.
  Status InitOutOfOrder(const FlowConfig& config, const std::string& staff_note);
  bool out_of_order() const { return screen_ == Screen::kOutOfOrder; }

  // Pointer: a contact (pen tip, mouse button, finger) and its samples.
  void PointerDown(const PointerSample& p);
  void PointerMove(const PointerSample& p);
  void PointerUp(const PointerSample& p);
  // The pen hovers at (x, y) / left proximity (cursor shown / hidden).
  void Hover(float x, float y, std::int64_t time_us);
  void HoverEnd(std::int64_t time_us);
  // Eraser contact or side button: remove the last stroke (drawing screen only).
  void Undo(std::int64_t time_us);
  // The tablet went away (an open stroke is dropped) / came back.
  void DeviceLost(std::int64_t time_us);
  void DeviceBack(std::int64_t time_us);
  // Advances playback and checks the idle timeout. Call once per frame.
  void Tick(std::int64_t time_us);

  // State for the renderer and the report.
  Screen screen() const { return screen_; }
  const FlowConfig& config() const { return config_; }
  const Bundle* bundle() const { return bundle_; }
  int stroke_count() const { return stroke_count_; }
  const FlowStroke& stroke(int i) const { return strokes_[static_cast<std::size_t>(i)]; }
  bool drawing_stroke() const { return in_stroke_; }
  // What the strokes so far hold, read after every stroke and undo (core/sketch).
  const SketchProgress& progress() const { return progress_; }
  // What to draw next, or why the strokes so far cannot become a figure (never null).
  const char* prompt() const { return SketchProgressPrompt(progress_); }
  // Joints recognised so far: bit j of overlay_known() set means overlay()[j] is placed (the
  // provisional labelling while drawing, all 12 once a sketch was labelled). Screen pixels,
  // y down.
  std::uint16_t overlay_known() const { return overlay_known_; }
  const std::array<Point2, kJointCount>& overlay() const { return overlay_; }
  // Provisional candidates while drawing: once the body and two limbs are drawn, refreshed
  // after every stroke and undo; none otherwise.
  std::span<const Candidate> provisional() const {
    return {provisional_.data(), static_cast<std::size_t>(provisional_count_)};
  }
  const std::string& message() const { return message_; }  // refusal or notice, "" = none
  bool hovering() const { return hovering_; }
  Point2 hover_point() const { return hover_; }
  bool device_connected() const { return connected_; }
  Button pressed_button() const { return pressed_; }
  // The visitor's language: an index into the languages offered (FlowConfig::languages).
  int language() const { return language_; }
  // The buttons of this kiosk's layout (left-handed or not, the language buttons).
  ButtonSet buttons() const { return {config_.left_handed, config_.languages}; }

  std::span<const Candidate> candidates() const {
    return {candidates_.data(), static_cast<std::size_t>(candidate_count_)};
  }
  const Posture2D& sketch_posture() const { return sketch_posture_; }
  int sequence_size() const { return sequence_size_; }
  const SequenceEntry& sequence(int i) const { return sequence_[static_cast<std::size_t>(i)]; }
  std::span<const SequenceMatch> results() const {
    return {results_.data(), static_cast<std::size_t>(result_count_)};
  }
  const PlaybackState& playback() const { return playback_; }
  // The attract loop alternates a motion of the bundle (those with curated titles, when there
  // are any) with a lesson (lessons.h: a figure drawn stroke by stroke in one of the accepted
  // habits), starting with a motion. Its motion or lesson, and the time (seconds into it).
  int attract_motion() const { return attract_motion_; }
  bool attract_teaching() const { return attract_teaching_; }
  int attract_lesson() const { return attract_lesson_; }
  double attract_time_s() const { return attract_time_s_; }
  std::int64_t now_us() const { return now_us_; }
  // Seconds since the current screen was entered.
  double screen_age_s() const { return (now_us_ - screen_since_us_) * 1e-6; }

  // Every sketch submitted since Init, oldest first (kept to the last kMaxOutcomes).
  static constexpr int kMaxOutcomes = 256;
  const std::vector<SketchOutcome>& outcomes() const { return outcomes_; }
  int timeouts() const { return timeouts_; }
  // Contacts on buttons or tiles ignored because they came within tap_grace_us of a change.
  int ignored_taps() const { return ignored_taps_; }

  // Actions (the buttons call these; tests may too).
  void Press(Button button, std::int64_t time_us);
  void PickCandidate(int i, std::int64_t time_us);
  void RemovePosture(int i, std::int64_t time_us);
  void OpenResult(int i, std::int64_t time_us);
  void ScrubTo(double fraction);
  // The left-handed layout on or off while running (FlowConfig::left_handed; tests, and a
  // staff setting that needs no restart).
  void SetLeftHanded(bool on) { config_.left_handed = on; }

 private:
  // What both Init()s share: the configuration, the engine (or none) and a fresh attract screen.
  void Start(const FlowConfig& config, const Bundle* bundle, Retriever* retriever);
  void Enter(Screen s, std::int64_t time_us);
  void Activity(std::int64_t time_us);
  void ResetToAttract(std::int64_t time_us);
  void ClearStrokes();
  void Submit(std::int64_t time_us);
  void AddToSequence(const Candidate* pick, std::int64_t time_us);
  void FindMotions(std::int64_t time_us);
  void UpdateProgress();
  bool InTapGrace() const { return now_us_ < tap_grace_until_us_; }
  void BeginStroke(const PointerSample& p);
  void AppendToStroke(const PointerSample& p);
  double MotionDuration(int motion) const;
  // The attract loop's motion after `motion`: the next with a curated title (the bundle's
  // well-known motions), or simply the next when the bundle has none.
  int NextAttractMotion(int motion) const;
  float Fx(float x) const { return x / static_cast<float>(config_.width); }
  float Fy(float y) const { return y / static_cast<float>(config_.height); }

  FlowConfig config_{};
  const Bundle* bundle_ = nullptr;
  Retriever* retriever_ = nullptr;
  bool ready_ = false;  // false: input and ticks are ignored (not initialised, or out of order)

  Screen screen_ = Screen::kAttract;
  std::int64_t now_us_ = 0, last_activity_us_ = 0, screen_since_us_ = 0, last_tick_us_ = 0;
  bool started_ = false;

  std::array<FlowStroke, kMaxFlowStrokes> strokes_{};
  int stroke_count_ = 0;
  bool in_stroke_ = false;
  SketchProgress progress_{};
  std::array<Point2, kJointCount> overlay_{};
  std::uint16_t overlay_known_ = 0;
  std::array<Candidate, kTileCount> provisional_{};
  int provisional_count_ = 0;
  std::string message_;
  int ignored_taps_ = 0;
  std::int64_t tap_grace_until_us_ = 0;
  bool hovering_ = false;
  Point2 hover_{};
  bool connected_ = true;

  // The contact in progress and what it means.
  enum class Gesture : std::uint8_t { kNone, kStroke, kButton, kTile, kRemove, kOrbit, kScrub };
  Gesture gesture_ = Gesture::kNone;
  Button pressed_ = Button::kNone;
  int pressed_index_ = -1;
  Point2 last_pointer_{};

  SketchQuery query_{};
  Posture2D sketch_posture_{};
  std::array<Candidate, kTileCount> candidates_{};
  int candidate_count_ = 0;

  std::array<SequenceEntry, kMaxSequence> sequence_{};
  int sequence_size_ = 0;
  std::array<SequenceMatch, kTileCount> results_{};
  int result_count_ = 0;
  PlaybackState playback_{};

  int attract_motion_ = 0;
  bool attract_teaching_ = false;
  int attract_lesson_ = 0;
  double attract_time_s_ = 0;
  int language_ = 0;

  std::vector<SketchOutcome> outcomes_;
  int timeouts_ = 0;
};

}  // namespace sketchmo::kiosk
