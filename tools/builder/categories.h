// SPDX-License-Identifier: MIT
// Category words for a CMU description ("walk", "dance", ...), by keyword match. The
// evaluation reports accuracy per category and the kiosk can show them.
#pragma once

#include <string>

namespace sketchmo::builder {

// Space-separated category words in a fixed order, "" when none matches; e.g.
// "playground - forward jumps, turn around" -> "jump".
std::string CategoriesOf(const std::string& description);

}  // namespace sketchmo::builder
