// SPDX-License-Identifier: MIT
// A .bvh.gz file through the importer's whole-file path: the gzip layer (truncated, corrupt,
// bombs) and then the BVH parser. The bytes go to a temporary file because the gzip reader
// takes a path, as the builder gives it.
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>

#include <cstdio>
#include <string>

#include "tests/fuzz/fuzz_mocap.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sketchmo;
  static const std::string path = "/tmp/sketchmo-fuzz-" + std::to_string(::getpid()) +
                                  "/01_01.bvh.gz";
  static const bool made = [] {
    const std::string dir = path.substr(0, path.rfind('/'));
    return ::mkdir(dir.c_str(), 0700) == 0 || errno == EEXIST;
  }();
  if (!made) fuzz::Die("cannot make the temporary folder");
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) fuzz::Die("cannot write the temporary file");
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  auto motion = mocap::ImportMotionFile(path, mocap::ImportOptions{});
  if (motion.ok()) fuzz::CheckMotion(*motion.value);
  return 0;
}
