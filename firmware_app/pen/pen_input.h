// SPDX-License-Identifier: MIT
// Raw evdev events of one pen device -> core/input's state machine -> the flow's pointer
// calls, through the axis map. Shared by the live kiosk (libevdev) and headless replay, so a
// replayed session drives the same code as a real pen. Optionally keeps every raw event for
// --record-dir.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/input/pen_state_machine.h"
#include "core/result/result.h"
#include "firmware_app/flow/flow.h"
#include "firmware_app/pen/axis_map.h"

namespace sketchmo::kiosk {

// The kiosk's stroke limits (a policy of this program, not of core/input): a sequence of a few
// sketches, 2048 samples (about 10 s at 200 Hz) per stroke before decimation starts.
inline constexpr int kKioskMaxStrokes = 32;
inline constexpr int kKioskMaxPointsPerStroke = 2048;
// The most raw events kept for one recording (about 14 minutes of continuous drawing at 200 Hz,
// some 30 MB of evemu): memory stays bounded however long a session runs, and the file stays
// well within the readers' default limits (64 MiB, 4,000,000 events), so it always replays.
// The live kiosk writes a recording and starts the next when it is reached.
inline constexpr std::size_t kMaxRecordedEvents = 1'000'000;

struct PenCounts {
  int strokes = 0;  // contacts of a drawing tool (pen or finger): kStrokeBegin
  int undos = 0;    // eraser contacts and side-button presses
  int drops = 0;    // SYN_DROPPED seen
  int resyncs = 0;
};

class PenPipeline {
 public:
  PenPipeline();
  ~PenPipeline();
  PenPipeline(const PenPipeline&) = delete;
  PenPipeline& operator=(const PenPipeline&) = delete;
  // Binds to a device. Fails ("what") when the state machine or axis map refuses it.
  // `keep_events`: remember raw events for recorded() (--record-dir).
  Status Init(const DeviceDescription& device, const PenConfig& config, int rotate, Flow* flow,
              bool keep_events);
  // One raw event (time: microseconds on the flow's clock).
  void Feed(const InputEvent& event);
  // After libevdev's sync mode: the device's full state.
  void Resync(const DeviceSnapshot& snapshot, std::int64_t time_us);
  const PenCounts& counts() const { return counts_; }
  void ResetCounts() { counts_ = {}; }
  bool contact() const { return machine_.state().contact; }
  bool in_proximity() const { return machine_.state().tool != PenTool::kNone; }
  const PenStateMachine& machine() const { return machine_; }
  std::vector<InputEvent>& recorded() { return recorded_; }
  // The recording holds kMaxRecordedEvents; later events were not kept.
  bool recording_full() const { return recorded_.size() >= kMaxRecordedEvents; }

 private:
  void Handle(const PenEvent& e);
  PointerSample Sample(const PenEvent& e) const;

  struct Storage;
  std::unique_ptr<Storage> storage_;  // the stroke store: large, kept off the stack
  PenStateMachine machine_;
  AxisMap map_;
  Flow* flow_ = nullptr;
  PenCounts counts_{};
  bool keep_ = false;
  std::vector<InputEvent> recorded_;
};

}  // namespace sketchmo::kiosk
