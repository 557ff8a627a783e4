// SPDX-License-Identifier: MIT
// The one result type of sketchmo's allocating layers (file readers and writers, the bundle
// loader, the engine's Init, the builder, the evaluation, the kiosk's start-up, the tools): a
// value, or an error message that names the file, line or field at fault ("PATH:LINE: what",
// "PATH: meta.dims missing"). A function that can fail returns Result<T> or Status, not a bool
// with a std::string* out-parameter. The fixed-size query path does not use it; it reports
// small status enums instead (QueryStatus, SketchStatus, ...).
#pragma once

#include <optional>
#include <string>
#include <utility>

namespace sketchmo {

template <class T>
struct [[nodiscard]] Result {
  std::optional<T> value;  // set exactly when ok()
  std::string error;       // empty exactly when ok()

  bool ok() const { return value.has_value(); }
  static Result Ok(T v) { return Result{std::move(v), {}}; }
  static Result Fail(std::string message) {
    return Result{std::nullopt, message.empty() ? "unknown error" : std::move(message)};
  }
};

// A result without a value: ok, or why not.
template <>
struct [[nodiscard]] Result<void> {
  std::string error;  // empty exactly when ok()

  bool ok() const { return error.empty(); }
  static Result Ok() { return {}; }
  static Result Fail(std::string message) {
    return Result{message.empty() ? "unknown error" : std::move(message)};
  }
};
using Status = Result<void>;

}  // namespace sketchmo
