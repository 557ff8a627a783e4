// SPDX-License-Identifier: MIT
// bench_bundle_load BUNDLE [--runs N]: LoadBundle's time with the content hash check on and
// off, interleaved run by run so both see the same page cache and machine load; prints the
// medians of wall and CPU time, and the check's CPU time per index point (FORMAT.md quotes
// these). CPU time is the steadier figure on a machine shared with other work.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <time.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "core/bundle/bundle.h"

namespace {

double CpuMs() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

struct Times {
  double wall_ms, cpu_ms;
};

Times Load(const std::string& path, bool verify, std::size_t* points) {
  sketchmo::BundleLoadOptions options;
  options.verify_content_hash = verify;
  sketchmo::Bundle b;
  const auto t = std::chrono::steady_clock::now();
  const double cpu = CpuMs();
  const sketchmo::Status r = sketchmo::LoadBundle(path, &b, options);
  const Times times{
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count(),
      CpuMs() - cpu};
  if (!r.ok()) {
    std::fprintf(stderr, "bench_bundle_load: %s\n", r.error.c_str());
    std::exit(1);
  }
  *points = b.point_count();
  return times;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string path;
  int runs = 9;
  CLI::App app{"bench_bundle_load: LoadBundle with and without the content hash check"};
  app.add_option("bundle", path, "bundle file")->required();
  app.add_option("--runs", runs, "loads per mode")->check(CLI::Range(1, 1000));
  CLI11_PARSE(app, argc, argv);

  std::size_t points = 0;
  Load(path, false, &points);  // warm the page cache
  std::vector<double> wall_on, wall_off, cpu_on, cpu_off;
  for (int i = 0; i < runs; ++i) {
    const Times on = Load(path, true, &points), off = Load(path, false, &points);
    wall_on.push_back(on.wall_ms);
    cpu_on.push_back(on.cpu_ms);
    wall_off.push_back(off.wall_ms);
    cpu_off.push_back(off.cpu_ms);
  }
  const double on = Median(cpu_on), off = Median(cpu_off);
  std::printf("bundle %s: %zu index points, %d runs per mode\n", path.c_str(), points, runs);
  std::printf("load, hash checked   median %.1f ms CPU, %.1f ms wall\n", on, Median(wall_on));
  std::printf("load, no hash check  median %.1f ms CPU, %.1f ms wall\n", off, Median(wall_off));
  std::printf("hash check           %.1f ms CPU (+%.0f%%), %.2f us per index point\n", on - off,
              100.0 * (on - off) / off, 1000.0 * (on - off) / static_cast<double>(points));
  return 0;
}
