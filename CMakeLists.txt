# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.25)
project(sketchmo VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SKETCHMO_WERROR "Treat compiler warnings as errors (CI)" OFF)
option(SKETCHMO_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SKETCHMO_TSAN "Build with ThreadSanitizer (tools/check --tsan: the thread tests only)" OFF)
option(SKETCHMO_FUZZ "Build the libFuzzer harnesses (clang; tools/check --fuzz)" OFF)
option(SKETCHMO_BENCHMARKS "Build the Google Benchmark programs" ON)
option(SKETCHMO_DEFAULT_BUNDLE
       "Build the default bundle from assets/cmu with the build (tools/kiosk, the package)" ON)

# Warnings for our own targets only (Debian's headers are included as SYSTEM).
add_library(sketchmo_warnings INTERFACE)
target_compile_options(sketchmo_warnings INTERFACE -Wall -Wextra -Wpedantic
                       $<$<BOOL:${SKETCHMO_WERROR}>:-Werror>)

if(SKETCHMO_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SKETCHMO_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
if(SKETCHMO_FUZZ)
  # Coverage instrumentation everywhere; only the fuzz_* programs link libFuzzer's main.
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SKETCHMO_FUZZ needs clang (CXX=clang++): libFuzzer is clang's")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Every dependency comes from Debian's packages (see tools/lib/common.sh).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SQLite3 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(GTest REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(SDL2 REQUIRED)
find_package(SDL2_ttf REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBEVDEV REQUIRED IMPORTED_TARGET libevdev)
# sd_notify for the kiosk's systemd unit (Type=notify, WatchdogSec); optional for a plain build,
# used by the Debian package (cmake/SketchmoPackage.cmake).
pkg_check_modules(LIBSYSTEMD IMPORTED_TARGET libsystemd)
find_path(NANOFLANN_INCLUDE_DIR nanoflann.hpp REQUIRED)
find_package(Threads REQUIRED)
if(SKETCHMO_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# Where the tests find the shipped corpus and fixtures.
set(SKETCHMO_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})

enable_testing()
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(SketchmoModules)
include(SketchmoTest)
add_subdirectory(core)
add_subdirectory(formats)
add_subdirectory(tools)
add_subdirectory(firmware_app)
add_subdirectory(tests)
if(SKETCHMO_BENCHMARKS)
  add_subdirectory(bench)
endif()
sketchmo_check_floors()
include(SketchmoPackage)
