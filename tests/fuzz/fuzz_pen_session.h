// SPDX-License-Identifier: MIT
// Shared by the two pen-session harnesses: a parsed session is replayed through the pen state
// machine exactly as the kiosk's headless replay feeds it, so the parser's output is fuzzed
// into the core as well.
#pragma once

#include <array>

#include "core/input/pen_state_machine.h"
#include "core/input/stroke_store.h"
#include "formats/pen_session/session.h"

namespace sketchmo::fuzz {

inline void ReplayThroughPen(const pen_session::Session& session) {
  static std::array<StrokeInfo, 16> infos;
  static std::array<StrokePoint, 16 * 512> points;
  StrokeStore store(infos, points);
  PenStateMachine machine;
  if (machine.Init(session.device.Description(), PenConfig{}, &store) != PenStatus::kOk) return;
  pen_session::Replay(session, machine, [](const PenEvent&) {});
}

}  // namespace sketchmo::fuzz
