// SPDX-License-Identifier: MIT
#include "firmware_app/app/headless.h"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "firmware_app/app/frame.h"
#include "firmware_app/app/image.h"
#include "firmware_app/app/kiosk_core.h"
#include "firmware_app/app/report.h"
#include "firmware_app/pen/pen_input.h"
#include "formats/pen_session/evemu.h"
#include "formats/pen_session/libinput_record.h"

namespace sketchmo::kiosk {
namespace {

Result<HeadlessRun> Fail(std::string why) { return Result<HeadlessRun>::Fail(std::move(why)); }

// The first device of a libinput recording, or the evemu session.
bool ReadSession(const std::string& path, pen_session::Session* out, std::string* error) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".yml" || ext == ".yaml") {
    auto r = pen_session::ReadLibinputRecordFile(path);
    if (!r.ok()) {
      *error = r.error;
      return false;
    }
    if (r.value->empty()) {
      *error = path + ": no device in the recording";
      return false;
    }
    *out = std::move(r.value->front());
    return true;
  }
  auto r = pen_session::ReadEvemuFile(path);
  if (!r.ok()) {
    *error = r.error;
    return false;
  }
  *out = std::move(*r.value);
  return true;
}

}  // namespace

bool ReplaySession(const KioskOptions& options, KioskCore* core, ReplayOutcome* out,
                   std::string* error) {
  pen_session::Session session;
  if (!ReadSession(options.replay, &session, error)) return false;
  Flow& flow = *core->flow;
  PenPipeline pen;
  PenConfig config;
  config.x_axis = static_cast<std::uint16_t>(options.x_axis);
  config.y_axis = static_cast<std::uint16_t>(options.y_axis);
  if (!pen.Init(session.device.Description(), config, options.rotate, &flow,
                !options.record_dir.empty(), error)) {
    *error = options.replay + ": " + session.device.name + ": " + *error;
    return false;
  }
  // Virtual time: microseconds since the first event. Each frame is handled at its own time,
  // with the flow ticked first so timeouts and playback see the gap before it.
  const std::int64_t t0 = session.events.empty() ? 0 : session.events.front().time_us;
  std::int64_t now = 0;
  flow.Tick(0);
  for (InputEvent e : session.events) {
    e.time_us -= t0;
    if (e.time_us < now) e.time_us = now;  // a clock step back in a recording: hold the time
    now = e.time_us;
    if (e.type == evcode::kEvSyn && e.code == evcode::kSynReport) flow.Tick(now);
    pen.Feed(e);
  }
  out->device_lost = pen.contact();
  if (out->device_lost) flow.DeviceLost(now);
  flow.Tick(now);
  out->device_name = session.device.name;
  out->events = static_cast<long long>(session.events.size());
  out->end_us = now;
  out->pen = pen.counts();
  out->recorded = std::move(pen.recorded());
  out->device = std::move(session.device);
  return true;
}

Result<HeadlessRun> RunHeadless(const KioskOptions& options, TextPainter* text_painter) {
  if (options.replay.empty()) return Fail("headless mode needs --replay FILE");
  std::string error;
  KioskCore core;
  // A bundle that cannot be used gives the out-of-order screen, shot and reported like any.
  if (!core.LoadOrShowOutOfOrder(options, &error)) return Fail(error);
  ReplayOutcome replay;
  if (!ReplaySession(options, &core, &replay, &error)) return Fail(error);
  const Flow& flow = *core.flow;

  FrameBuffer frame(options.width, options.height);
  TextList text;
  const raster::RasterResult drawn = RenderFrame(flow, text_painter, &text, &frame);
  if (!drawn.ok()) {
    return Fail(std::string("rendering failed: ") + raster::RasterStatusMessage(drawn.status));
  }

  HeadlessRun result;
  result.out_of_order = core.out_of_order;
  if (!options.screenshot.empty() && !WritePng(frame.canvas(), options.screenshot, &error)) {
    return Fail(error);
  }
  if (!options.record_dir.empty()) {
    const pen_session::Session rec{replay.device, replay.recorded};
    const std::string stem = std::filesystem::path(options.replay).stem().string();
    result.recorded_path = (std::filesystem::path(options.record_dir) / (stem + ".evemu")).string();
    if (!pen_session::WriteEvemuFile(rec, result.recorded_path, &error)) return Fail(error);
  }
  ReportInputs in;
  in.session = options.replay;
  in.device_name = replay.device_name;
  in.events = replay.events;
  in.duration_s = replay.end_us * 1e-6;
  in.pen = replay.pen;
  in.device_lost = replay.device_lost;
  in.frame_width = options.width;
  in.frame_height = options.height;
  in.pixel_hash = PixelHash(frame.canvas());
  in.thumbnail = LumaThumbnail(frame.canvas());
  in.screenshot = options.screenshot;
  result.report = BuildReport(flow, in);
  result.summary = SummaryText(result.report);
  if (!options.report.empty()) {
    // Written beside the old report and renamed over it, so a failed run never empties it.
    const std::string tmp = options.report + ".tmp";
    {
      std::ofstream out(tmp);
      out << result.report.dump(2) << '\n';
      if (!out) {
        std::filesystem::remove(tmp);
        return Fail(options.report + ": cannot write the report");
      }
    }
    std::error_code ec;
    std::filesystem::rename(tmp, options.report, ec);
    if (ec) return Fail(options.report + ": cannot write the report: " + ec.message());
  }
  return Result<HeadlessRun>::Ok(std::move(result));
}

}  // namespace sketchmo::kiosk
