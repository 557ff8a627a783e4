// SPDX-License-Identifier: MIT
#include "tools/builder/categories.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <string_view>

namespace sketchmo::builder {
namespace {

struct Category {
  std::string_view word;
  std::array<std::string_view, 18> keys;  // substrings of the lower-cased description
};

// The categories of ../shared/cmu/README.md, as data. Order is the output order. "kick" alone
// is not martial arts: CMU's soccer trials kick balls. Subject 135's karate trials are named
// by technique in romanised Japanese ("Mawashigeri", "Oiduki", "Heiansyodan"), hence the names;
// "wash " keeps its space so that "Mawashigeri" (a kick) is not an everyday wash.
constexpr std::array<Category, 11> kCategories = {{
    {"walk", {"walk", "stroll", "march", "stride"}},
    {"run", {"run", "jog", "sprint"}},
    {"jump", {"jump", "hop", "leap", "jete"}},
    {"dance", {"dance", "salsa", "waltz", "ballet", "pirouette", "charleston", "tango"}},
    {"martial_arts", {"jab", "punch", "karate", "sword", "fight", "martial", "box", "taichi",
                      "tai chi", "kung", "front kick", "geri", "zuki", "oiduki", "syutouuke",
                      "empi", "gedanbarai", "heian"}},
    {"basketball", {"basketball", "dribble", "shoot", "layup"}},
    {"climb", {"climb", "ladder", "hang", "swing"}},
    {"soccer", {"soccer", "football"}},
    {"acrobatics", {"cartwheel", "backflip", "flip", "handstand", "somersault", "acrobat"}},
    {"exercise", {"exercise", "stretch", "squat", "jumping jack", "push up", "sit up",
                  "lunge", "yoga", "bend"}},
    {"everyday", {"sit", "stand", "pick up", "wash ", "sweep", "drink", "wave", "reach",
                  "carry", "open", "laugh"}},
}};

}  // namespace

std::string CategoriesOf(const std::string& description) {
  std::string lower = description;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  std::string out;
  for (const Category& c : kCategories) {
    const bool hit = std::any_of(c.keys.begin(), c.keys.end(), [&](std::string_view k) {
      return !k.empty() && lower.find(k) != std::string::npos;
    });
    if (!hit) continue;
    if (!out.empty()) out += ' ';
    out += c.word;
  }
  return out;
}

}  // namespace sketchmo::builder
