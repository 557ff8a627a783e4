# SPDX-License-Identifier: MIT
# Shared by tools/check and tools/kiosk: the Debian packages sketchmo needs, installed only
# when missing, and the CMake configure + build of one tree.

SKETCHMO_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)

# Everything the build, the tests and the kiosk use; all from Debian 12's archive.
SKETCHMO_PACKAGES=(
  g++ cmake ninja-build pkg-config
  libeigen3-dev libnanoflann-dev libsqlite3-dev sqlite3 zlib1g-dev
  libgtest-dev libbenchmark-dev nlohmann-json3-dev libcli11-dev
  libsdl2-dev libsdl2-ttf-dev libevdev-dev fonts-dejavu-core libsystemd-dev
)

# tools/check --package only: what builds the .deb and checks it (tests/package/README.md).
SKETCHMO_PACKAGE_PACKAGES=(dpkg-dev lintian)

# tools/check --fuzz only: clang and its libFuzzer and sanitizer runtimes.
SKETCHMO_FUZZ_PACKAGES=(clang libclang-rt-14-dev)

sketchmo_install_fuzz_deps() { sketchmo_install_deps "${SKETCHMO_FUZZ_PACKAGES[@]}"; }

# sketchmo_install_deps [PACKAGE...]: installs the packages (default: SKETCHMO_PACKAGES) that
# are missing.
sketchmo_install_deps() {
  local missing=()
  local p
  local wanted=("$@")
  [ ${#wanted[@]} -eq 0 ] && wanted=("${SKETCHMO_PACKAGES[@]}")
  for p in "${wanted[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" ||
      missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "sketchmo: installing ${missing[*]}" >&2
  local sudo=()
  [ "$(id -u)" -eq 0 ] || sudo=(sudo)
  export DEBIAN_FRONTEND=noninteractive
  "${sudo[@]}" apt-get update -qq
  "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

# sketchmo_build DIR [cmake args...]: configure once, then build incrementally.
sketchmo_build() {
  local dir=$1
  shift
  cmake -S "$SKETCHMO_ROOT" -B "$dir" -G Ninja "$@" >/dev/null
  cmake --build "$dir" -- -j"$(nproc)"
}

# sketchmo_default_bundle BUILD_DIR: prints the path of the default bundle. The build makes it
# from assets/cmu (target sketchmo_default_bundle, cmake/SketchmoPackage.cmake) whenever the
# corpus or the builder changed, so it is never stale after sketchmo_build.
sketchmo_default_bundle() {
  local bundle="$1/default.sketchmo"
  if [ ! -f "$bundle" ]; then
    echo "sketchmo: $bundle is missing: configure with -DSKETCHMO_DEFAULT_BUNDLE=ON" >&2
    return 1
  fi
  echo "$bundle"
}
