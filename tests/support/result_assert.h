// SPDX-License-Identifier: MIT
// ASSERT_TRUE(IsOk(engine.Init(&bundle))): passes when a Result or Status is ok, and otherwise
// fails with its error message, so a call needs no variable just to print why it failed.
#pragma once

#include <gtest/gtest.h>

#include "core/result/result.h"

namespace sketchmo {

template <class T>
::testing::AssertionResult IsOk(const Result<T>& result) {
  if (result.ok()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << result.error;
}

}  // namespace sketchmo
