// SPDX-License-Identifier: MIT
#include "firmware_app/app/headless.h"

#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <utility>

#include "firmware_app/app/frame.h"
#include "firmware_app/app/image.h"
#include "firmware_app/app/kiosk_core.h"
#include "firmware_app/app/report.h"
#include "firmware_app/pen/pen_input.h"
#include "formats/file_io/file_io.h"
#include "formats/pen_session/evemu.h"
#include "formats/pen_session/libinput_record.h"

namespace sketchmo::kiosk {
namespace {

Result<HeadlessRun> Fail(std::string why) { return Result<HeadlessRun>::Fail(std::move(why)); }

// True when `output` names the same existing file as `input` (a typo in a script, or a link).
bool SameFile(const std::string& output, const std::string& input) {
  std::error_code ec;
  return !output.empty() && !input.empty() && std::filesystem::equivalent(output, input, ec) && !ec;
}

// An output must never replace the inputs of the run: "" when none does, else why.
std::string OutputOverInput(const KioskOptions& o) {
  const std::string recorded = o.record_dir.empty()
                                   ? std::string()
                                   : (std::filesystem::path(o.record_dir) /
                                      (std::filesystem::path(o.replay).stem().string() + ".evemu"))
                                         .string();
  const std::pair<const char*, const std::string*> outputs[] = {
      {"--report", &o.report}, {"--screenshot", &o.screenshot}, {"--record-dir", &recorded}};
  for (const auto& [flag, path] : outputs) {
    if (SameFile(*path, o.bundle)) return *path + ": " + flag + " would overwrite the bundle";
    // Re-recording a session into its own file is allowed: the events are the same.
    if (std::string(flag) != "--record-dir" && SameFile(*path, o.replay)) {
      return *path + ": " + flag + " would overwrite the session being replayed";
    }
  }
  return {};
}

// The first device of a libinput recording, or the evemu session.
Result<pen_session::Session> ReadSession(const std::string& path,
                                         const pen_session::ReadLimits& limits) {
  using R = Result<pen_session::Session>;
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext != ".yml" && ext != ".yaml") return pen_session::ReadEvemuFile(path, limits);
  auto r = pen_session::ReadLibinputRecordFile(path, limits);
  if (!r.ok()) return R::Fail(std::move(r.error));
  if (r.value->empty()) return R::Fail(path + ": no device in the recording");
  return R::Ok(std::move(r.value->front()));
}

}  // namespace

Result<ReplayOutcome> ReplaySession(const KioskOptions& options, KioskCore* core) {
  Result<pen_session::Session> read = ReadSession(options.replay, options.session_limits);
  if (!read.ok()) return Result<ReplayOutcome>::Fail(std::move(read.error));
  pen_session::Session& session = *read.value;
  Flow& flow = *core->flow;
  PenPipeline pen;
  PenConfig config;
  config.x_axis = static_cast<std::uint16_t>(options.x_axis);
  config.y_axis = static_cast<std::uint16_t>(options.y_axis);
  if (const Status bound = pen.Init(session.device.Description(), config, options.rotate, &flow,
                                    !options.record_dir.empty());
      !bound.ok()) {
    return Result<ReplayOutcome>::Fail(options.replay + ": " + session.device.name + ": " +
                                       bound.error);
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
  const bool device_lost = pen.contact();
  if (device_lost) flow.DeviceLost(now);
  flow.Tick(now);
  // A session that ends on a screen change would otherwise be shot mid fade-in: the replay
  // runs on until the last screen has faded in, so the final frame shows it settled.
  if (const double left = kScreenFadeInS - flow.screen_age_s(); left > 0) {
    now += static_cast<std::int64_t>(std::ceil(left * 1e6));
    flow.Tick(now);
  }
  ReplayOutcome out;
  out.device_lost = device_lost;
  out.device_name = session.device.name;
  out.events = static_cast<long long>(session.events.size());
  out.end_us = now;
  out.pen = pen.counts();
  out.recorded = std::move(pen.recorded());
  out.device = std::move(session.device);
  return Result<ReplayOutcome>::Ok(std::move(out));
}

namespace {

Result<HeadlessRun> RunHeadlessOrThrow(const KioskOptions& options, TextPainter* text_painter) {
  if (options.replay.empty()) return Fail("headless mode needs --replay FILE");
  if (std::string clash = OutputOverInput(options); !clash.empty()) return Fail(clash);
  // The record folder is made (or found unusable) before anything is written.
  if (!options.record_dir.empty()) {
    if (Status made = file_io::EnsureDirectory(options.record_dir); !made.ok()) {
      return Fail(made.error);
    }
  }
  KioskCore core;
  // A bundle that cannot be used gives the out-of-order screen, shot and reported like any.
  if (Status loaded = core.LoadOrShowOutOfOrder(options); !loaded.ok()) {
    return Fail(std::move(loaded.error));
  }
  if (!options.quiet)
    for (const std::string& p : core.language_problems)
      std::fprintf(stderr, "sketchmo-kiosk: messages: %s\n", p.c_str());
  Result<ReplayOutcome> replayed = ReplaySession(options, &core);
  if (!replayed.ok()) return Fail(std::move(replayed.error));
  const ReplayOutcome& replay = *replayed.value;
  const Flow& flow = *core.flow;

  FrameBuffer frame(options.width, options.height);
  TextList text;
  const raster::RasterResult drawn = RenderFrame(flow, text_painter, &text, &frame, &core.look);
  if (!drawn.ok()) {
    return Fail(std::string("rendering failed: ") + raster::RasterStatusMessage(drawn.status));
  }

  HeadlessRun result;
  result.out_of_order = core.out_of_order;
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
  in.language = core.LanguageCode();
  result.report = BuildReport(flow, in);
  result.summary = SummaryText(result.report);
  // Everything is made before the first file is written, so a run that fails here changes no
  // output; each output is then a unique temporary file renamed over the old one.
  const std::string report_text = options.report.empty() ? "" : ReportText(result.report);
  if (!options.screenshot.empty()) {
    if (Status shot = WritePng(frame.canvas(), options.screenshot); !shot.ok()) {
      return Fail(std::move(shot.error));
    }
  }
  if (!options.record_dir.empty()) {
    if (replay.recorded.size() >= kMaxRecordedEvents &&
        static_cast<std::size_t>(replay.events) > replay.recorded.size()) {
      return Fail(options.replay + ": " + std::to_string(replay.events) +
                  " events, more than a recording keeps (" + std::to_string(kMaxRecordedEvents) +
                  "); not recorded");
    }
    const pen_session::Session rec{replay.device, replay.recorded};
    const std::string stem = std::filesystem::path(options.replay).stem().string();
    result.recorded_path = (std::filesystem::path(options.record_dir) / (stem + ".evemu")).string();
    if (Status written =
            pen_session::WriteEvemuFile(rec, result.recorded_path, file_io::kModePrivate);
        !written.ok()) {
      return Fail(written.error);
    }
  }
  if (!options.report.empty()) {
    if (Status written =
            file_io::WriteFileAtomically(options.report, report_text, file_io::kModeShared);
        !written.ok()) {
      return Fail("cannot write the report: " + written.error);
    }
  }
  return Result<HeadlessRun>::Ok(std::move(result));
}

}  // namespace

Result<HeadlessRun> RunHeadless(const KioskOptions& options, TextPainter* text_painter) {
  // Nothing a hostile session does may abort the kiosk: whatever escapes (an allocation that
  // fails, a JSON error) refuses this session with a message. Outputs are only ever renamed
  // into place whole, so an exception leaves every existing one as it was.
  try {
    return RunHeadlessOrThrow(options, text_painter);
  } catch (const std::exception& e) {
    return Fail(options.replay + ": session refused: " + e.what());
  }
}

}  // namespace sketchmo::kiosk
