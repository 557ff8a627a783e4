// SPDX-License-Identifier: MIT
// sketchmo-mocap-dump FILE: imports one motion file and prints what the bundle builder would
// see (format, fps, frames, bad frames) and the 12 joint positions of one frame.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <string>

#include "core/skeleton/skeleton.h"
#include "tools/mocap/motion.h"

int main(int argc, char** argv) {
  CLI::App app{"Import a CMU motion file (.amc, .bvh, optionally .gz) and print it"};
  std::string file;
  int frame = 0;
  double fps = 0;
  std::string index_path;
  app.add_option("file", file, "motion file")->required();
  app.add_option("--frame", frame, "frame whose joints to print (after any dropped T-pose)");
  app.add_option("--fps", fps, "frame rate from the CMU index (0 = unknown)");
  app.add_option("--index", index_path, "index.csv to take the frame rate from");
  CLI11_PARSE(app, argc, argv);

  namespace mc = sketchmo::mocap;
  if (!index_path.empty() && fps <= 0) {
    const sketchmo::Result<mc::MotionIndex> index = mc::LoadMotionIndex(index_path);
    if (!index.ok()) {
      std::fprintf(stderr, "error: %s\n", index.error.c_str());
      return 1;
    }
    // The file name gives the motion id (FORMATS.md "Files and names").
    if (const mc::IndexEntry* e = index.value->Find(mc::MotionNameOf(file).id)) fps = e->fps;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = mc::ImportMotionFile(file, fps);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (!r.ok()) {
    std::fprintf(stderr, "error: %s\n", r.error.c_str());
    return 1;
  }
  const mc::RawMotion& m = *r.value;
  std::printf(
      "id %s\nformat %s\nfps %g (file says %g)\nframes %zu\nsource_frame_offset %d\n"
      "bad_frames %d\nimport_ms %.1f\n",
      m.id.c_str(), m.format.c_str(), m.fps, m.file_fps, m.frames.size(), m.source_frame_offset,
      m.BadFrameCount(), ms);
  if (frame < 0 || frame >= static_cast<int>(m.frames.size())) {
    std::fprintf(stderr, "error: frame %d out of range [0, %zu)\n", frame, m.frames.size());
    return 1;
  }
  std::printf("frame %d%s (metres, Y up)\n", frame, m.bad_frame[frame] ? " [bad]" : "");
  for (int j = 0; j < sketchmo::kJointCount; ++j) {
    const sketchmo::Point3& p = m.frames[frame][j];
    std::printf("  %-7s %9.4f %9.4f %9.4f\n", std::string(sketchmo::kJointNames[j]).c_str(), p.x,
                p.y, p.z);
  }
  return 0;
}
