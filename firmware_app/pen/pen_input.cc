// SPDX-License-Identifier: MIT
#include "firmware_app/pen/pen_input.h"

namespace sketchmo::kiosk {

struct PenPipeline::Storage {
  StrokeStorage<kKioskMaxStrokes, kKioskMaxPointsPerStroke> strokes;
};

PenPipeline::PenPipeline() : storage_(std::make_unique<Storage>()) {}
PenPipeline::~PenPipeline() = default;

Status PenPipeline::Init(const DeviceDescription& device, const PenConfig& config, int rotate,
                         Flow* flow, bool keep_events) {
  flow_ = flow;
  counts_ = {};
  keep_ = keep_events;
  recorded_.clear();
  storage_->strokes.store().Clear();
  const PenStatus st = machine_.Init(device, config, &storage_->strokes.store());
  if (st != PenStatus::kOk) return Status::Fail(PenStatusMessage(st));
  // Touch screens without single-touch axes report on the multi-touch ones.
  const bool mt = machine_.mode() == InputMode::kTouch && !device.HasAbs(config.x_axis);
  const AbsInfo& ax = device.absinfo[mt ? evcode::kAbsMtPositionX : config.x_axis];
  const AbsInfo& ay = device.absinfo[mt ? evcode::kAbsMtPositionY : config.y_axis];
  if (const char* why =
          AxisMap::Problem(ax, ay, rotate, flow->config().width, flow->config().height)) {
    return Status::Fail(why);
  }
  map_.Init(ax, ay, rotate, flow->config().width, flow->config().height);
  return Status::Ok();
}

PointerSample PenPipeline::Sample(const PenEvent& e) const {
  PointerSample s;
  map_.Map(e.point.x, e.point.y, &s.x, &s.y);
  s.pressure = e.point.pressure;
  s.time_us = e.time_us;
  return s;
}

void PenPipeline::Feed(const InputEvent& event) {
  if (keep_ && !recording_full()) recorded_.push_back(event);
  for (const PenEvent& e : machine_.Feed(event)) Handle(e);
}

void PenPipeline::Resync(const DeviceSnapshot& snapshot, std::int64_t time_us) {
  for (const PenEvent& e : machine_.Resync(snapshot, time_us)) Handle(e);
}

void PenPipeline::Handle(const PenEvent& e) {
  StrokeStore& store = storage_->strokes.store();
  switch (e.kind) {
    case PenEventKind::kProximityIn:
    case PenEventKind::kHover: {
      const PointerSample s = Sample(e);
      flow_->Hover(s.x, s.y, e.time_us);
      break;
    }
    case PenEventKind::kProximityOut:
      flow_->HoverEnd(e.time_us);
      break;
    case PenEventKind::kStrokeBegin:
      ++counts_.strokes;
      flow_->PointerDown(Sample(e));
      break;
    case PenEventKind::kStrokeMove:
      flow_->PointerMove(Sample(e));
      break;
    case PenEventKind::kStrokeEnd:
      flow_->PointerUp(Sample(e));
      // The flow keeps its own strokes; the machine's store only needs room for the next.
      if (!store.has_open_stroke()) store.Clear();
      break;
    case PenEventKind::kUndo:
      ++counts_.undos;
      flow_->Undo(e.time_us);
      break;
    case PenEventKind::kButton:
      if (e.pressed && (e.button == evcode::kBtnStylus || e.button == evcode::kBtnStylus2)) {
        ++counts_.undos;
        flow_->Undo(e.time_us);
      }
      break;
    case PenEventKind::kStoreFull:
      if (!store.has_open_stroke()) store.Clear();
      break;
    case PenEventKind::kDropped:
      ++counts_.drops;
      break;
    case PenEventKind::kResynced:
      ++counts_.resyncs;
      break;
  }
}

}  // namespace sketchmo::kiosk
