// SPDX-License-Identifier: MIT
// bench_bundle_load BUNDLE [--runs N]: LoadBundle's wall time with the content hash check on
// and off, interleaved run by run so both see the same page cache and machine load; prints
// the medians, the difference, and the difference per index point (FORMAT.md quotes these).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "core/bundle/bundle.h"

namespace {

double LoadMs(const std::string& path, bool verify, std::size_t* points) {
  sketchmo::BundleLoadOptions options;
  options.verify_content_hash = verify;
  sketchmo::Bundle b;
  const auto t = std::chrono::steady_clock::now();
  const sketchmo::Status r = sketchmo::LoadBundle(path, &b, options);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
  if (!r.ok()) {
    std::fprintf(stderr, "bench_bundle_load: %s\n", r.error.c_str());
    std::exit(1);
  }
  *points = b.point_count();
  return ms;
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
  LoadMs(path, false, &points);  // warm the page cache
  std::vector<double> on, off;
  for (int i = 0; i < runs; ++i) {
    on.push_back(LoadMs(path, true, &points));
    off.push_back(LoadMs(path, false, &points));
  }
  const double m_on = Median(on), m_off = Median(off);
  std::printf("bundle %s: %zu index points, %d runs per mode\n", path.c_str(), points, runs);
  std::printf("load, hash checked   median %.1f ms\n", m_on);
  std::printf("load, no hash check  median %.1f ms\n", m_off);
  std::printf("hash check           %.1f ms (+%.0f%%), %.2f us per index point\n", m_on - m_off,
              100.0 * (m_on - m_off) / m_off, 1000.0 * (m_on - m_off) / static_cast<double>(points));
  return 0;
}
