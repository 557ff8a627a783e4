// SPDX-License-Identifier: MIT
#include "firmware_app/messages/messages.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/retrieval/retrieval.h"
#include "core/sketch/sketch.h"

namespace sketchmo::kiosk {
namespace {

struct OwnMessage {
  Msg id;
  const char* key;
  const char* english;
};

// The kiosk's own English, in Msg order (checked at start-up by MessageDefs()).
constexpr OwnMessage kOwn[] = {
    {Msg::kLanguageName, "language.name", "English"},
    {Msg::kDecimalPoint, "number.decimal_point", "."},
    {Msg::kAttractTitle, "attract.title", "Draw a stick figure, find a motion"},
    {Msg::kAttractInvite, "attract.invite", "Touch the tablet with the pen to start drawing"},
    {Msg::kMotionId, "motion.id", "CMU motion {id}"},
    {Msg::kDrawingStart, "drawing.start",
     "Draw a stick figure: a body from the head to the hips, two arms, two legs"},
    {Msg::kDrawingReady, "drawing.ready", "Press Search when it is ready"},
    {Msg::kLooksLike, "drawing.looks_like", "Looks like:"},
    {Msg::kPostureOfSequence, "drawing.posture_of_sequence", "Posture {n} of your sequence"},
    {Msg::kCandidatesTitle, "candidates.title",
     "Is it one of these? Tap the closest, or keep drawing"},
    {Msg::kYourSketch, "tile.your_sketch", "Your sketch"},
    {Msg::kYourPostureOf, "tile.your_posture_of", "Your posture {n} of {count}"},
    {Msg::kFigureLeft, "legend.figure_left", "figure's left"},
    {Msg::kFigureRight, "legend.figure_right", "figure's right"},
    {Msg::kStripTitle, "strip.title", "Your key postures, in order"},
    {Msg::kStripHint, "strip.hint", "Add another posture, remove one, or find the motions"},
    {Msg::kStripSlotPick, "strip.slot_pick", "{n}: {title}"},
    {Msg::kStripSlotDrawn, "strip.slot_drawn", "{n}: as drawn"},
    {Msg::kResultsTitle, "results.title", "Motions with your postures: tap one to play it"},
    {Msg::kPartialMatch, "results.partial_match", "{matched} of {count} postures"},
    {Msg::kPlaybackHint, "playback.hint", "Drag the figure to turn it, drag the timeline to scrub"},
    {Msg::kPlaybackTime, "playback.time", "{time} / {length} s"},
    {Msg::kPlaybackLegendOne, "playback.legend_one", "Where your posture matched: it shows as a ghost as the playhead nears it"},
    {Msg::kPlaybackLegendMany, "playback.legend_many", "Where your postures matched: each shows as a ghost as the playhead nears it"},
    {Msg::kLessonPaper, "lesson.paper", "The body from the head to the hips, then two arms and two legs"},
    {Msg::kLessonHeadLoop, "lesson.head_loop", "A round head, the body, then the arms and legs"},
    {Msg::kLessonArmsOneStroke, "lesson.arms_one_stroke", "Both arms can be one line through the shoulders"},
    {Msg::kLessonLegsOneStroke, "lesson.legs_one_stroke", "Both legs can be one upside-down V"},
    {Msg::kLessonThreeStrokes, "lesson.three_strokes", "Three lines are enough: the body, the arms, the legs"},
    {Msg::kLessonBodyAnywhere, "lesson.body_anywhere", "Any order, any direction: here the body comes last"},
    {Msg::kLessonYourTurn, "lesson.your_turn", "Then it is your turn: draw any posture you like"},
    {Msg::kUndo, "button.undo", "Undo"},
    {Msg::kClear, "button.clear", "Clear"},
    {Msg::kSearch, "button.search", "Search"},
    {Msg::kKeepDrawing, "button.keep_drawing", "Keep drawing"},
    {Msg::kUseSketch, "button.use_sketch", "Use my sketch"},
    {Msg::kAddPosture, "button.add_posture", "Add a posture"},
    {Msg::kFindMotions, "button.find_motions", "Find motions"},
    {Msg::kStartAgain, "button.start_again", "Start again"},
    {Msg::kBack, "button.back", "Back"},
    {Msg::kRemove, "button.remove", "Remove"},
    {Msg::kPlay, "button.play", "Play"},
    {Msg::kPause, "button.pause", "Pause"},
    {Msg::kSpeed, "button.speed", "Speed {speed}x"},
    {Msg::kLoopOn, "button.loop_on", "Loop: on"},
    {Msg::kLoopOff, "button.loop_off", "Loop: off"},
    {Msg::kResults, "button.results", "Results"},
    {Msg::kTabletDisconnected, "tablet.disconnected", "Tablet disconnected"},
    {Msg::kAskStaff, "tablet.ask_staff", "Please ask a member of staff"},
    {Msg::kOutOfOrderTitle, "out_of_order.title", "This exhibit is resting"},
    {Msg::kOutOfOrderSorry, "out_of_order.sorry",
     "We are sorry: it cannot search for motions just now."},
    {Msg::kOutOfOrderLater, "out_of_order.later",
     "Please come back a little later, or tell a member of staff."},
    {Msg::kForStaff, "out_of_order.for_staff", "For staff:"},
    {Msg::kTooManyStrokes, "flow.too_many_strokes",
     "That is a lot of strokes: undo some, or clear and start again."},
    {Msg::kNoPostureFound, "flow.no_posture_found", "No posture like this one was found. Try again."},
    {Msg::kStripFull, "flow.strip_full", "The strip is full: remove a posture first."},
    {Msg::kNoMotionFound, "flow.no_motion_found", "No motion has these postures in this order."},
    {Msg::kYouDrew, "flow.you_drew", "(you drew {count})"},
};
static_assert(std::size(kOwn) == static_cast<std::size_t>(kOwnMessageCount));

constexpr const char* kSketchKeys[kSketchStatusCount] = {
    "sketch.ok",                 "sketch.wrong_stroke_count", "sketch.too_many_points",
    "sketch.non_finite",         "sketch.stroke_too_short",   "sketch.stroke_far_from_body",
    "sketch.limbs_ambiguous",    "sketch.head_ambiguous",     "sketch.bad_params",
    "sketch.no_body",            "sketch.head_far_from_body", "sketch.arm_missing",
    "sketch.leg_missing",        "sketch.too_many_lines",     "sketch.extra_head"};

// Every prompt SketchProgressPrompt() gives for a figure that is still fine: the progress that
// asks for it.
struct PromptCase {
  const char* key;
  bool complete, has_body, has_head;
  int arms, legs;
};
constexpr PromptCase kPrompts[] = {
    {"prompt.complete", true, true, true, 2, 2},
    {"prompt.body_after_head", false, false, true, 0, 0},
    {"prompt.body", false, false, false, 0, 0},
    {"prompt.arms_and_legs", false, true, false, 0, 0},
    {"prompt.arms_and_other_leg", false, true, false, 0, 1},
    {"prompt.other_arm_and_legs", false, true, false, 1, 0},
    {"prompt.other_arm_and_other_leg", false, true, false, 1, 1},
    {"prompt.arms", false, true, false, 0, 2},
    {"prompt.other_arm", false, true, false, 1, 2},
    {"prompt.legs", false, true, false, 2, 0},
    {"prompt.other_leg", false, true, false, 2, 1},
};

constexpr std::pair<QueryStatus, const char*> kQueryKeys[] = {
    {QueryStatus::kNonFinite, "query.non_finite"},
    {QueryStatus::kBadOptions, "query.bad_options"},
    {QueryStatus::kTooManySketches, "query.too_many_sketches"},
    {QueryStatus::kTooManyPicks, "query.too_many_picks"},
    {QueryStatus::kBadScratch, "query.bad_scratch"},
};

std::vector<MessageDef> MakeDefs() {
  std::vector<MessageDef> defs;
  for (int i = 0; i < kOwnMessageCount; ++i) {
    // kOwn is in Msg order; a slip here would give screens the wrong text.
    if (static_cast<int>(kOwn[i].id) != i) std::abort();
    defs.push_back({kOwn[i].key, kOwn[i].english});
  }
  for (int s = 0; s < kSketchStatusCount; ++s)
    defs.push_back({kSketchKeys[s], SketchStatusMessage(static_cast<SketchStatus>(s))});
  for (const PromptCase& p : kPrompts) {
    SketchProgress progress;
    progress.complete = p.complete;
    progress.has_body = p.has_body;
    progress.has_head = p.has_head;
    progress.arms = p.arms;
    progress.legs = p.legs;
    defs.push_back({p.key, SketchProgressPrompt(progress)});
  }
  for (const auto& [status, key] : kQueryKeys) defs.push_back({key, QueryStatusMessage(status)});
  return defs;
}

bool IsNameChar(char c) { return (c >= 'a' && c <= 'z') || c == '_'; }

// Valid UTF-8 (no overlong forms, no surrogates); *bad: the byte offset of the first error.
bool ValidUtf8(std::string_view s, std::size_t* bad) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto b = static_cast<unsigned char>(s[i]);
    int n = b < 0x80 ? 0 : (b >> 5) == 0x6 ? 1 : (b >> 4) == 0xe ? 2 : (b >> 3) == 0x1e ? 3 : -1;
    if (n < 0 || b == 0xc0 || b == 0xc1 || b > 0xf4 || i + n >= s.size() + (n == 0 ? 1 : 0)) {
      *bad = i;
      return false;
    }
    std::uint32_t cp = n == 0 ? b : b & (0x3f >> n);
    for (int k = 1; k <= n; ++k) {
      const auto c = static_cast<unsigned char>(s[i + k]);
      if ((c & 0xc0) != 0x80) {
        *bad = i;
        return false;
      }
      cp = cp << 6 | (c & 0x3f);
    }
    const std::uint32_t least[4] = {0, 0x80, 0x800, 0x10000};
    if (cp < least[n] || (cp >= 0xd800 && cp <= 0xdfff) || cp > 0x10ffff) {
      *bad = i;
      return false;
    }
    i += static_cast<std::size_t>(n) + 1;
  }
  return true;
}

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

}  // namespace

const std::vector<MessageDef>& MessageDefs() {
  static const std::vector<MessageDef> defs = MakeDefs();
  return defs;
}

const char* EnglishText(Msg m) { return kOwn[static_cast<std::size_t>(m)].english; }

bool Placeholders(std::string_view text, std::vector<std::string>* names) {
  names->clear();
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '}') return false;
    if (text[i] != '{') continue;
    const std::size_t end = text.find('}', i + 1);
    if (end == std::string_view::npos || end == i + 1) return false;
    const std::string_view name = text.substr(i + 1, end - i - 1);
    if (!std::all_of(name.begin(), name.end(), IsNameChar)) return false;
    names->emplace_back(name);
    i = end;
  }
  return true;
}

void FormatMessage(const char* pattern, std::span<const MsgArg> args, char* out,
                   std::size_t size) {
  if (size == 0) return;
  std::size_t n = 0;
  // Appends bytes, never splitting a UTF-8 character at the end of `out`.
  auto put = [&](const char* s, std::size_t len) {
    if (n + len > size - 1) {
      len = size - 1 - n;
      while (len > 0 && (static_cast<unsigned char>(s[len]) & 0xc0) == 0x80) --len;
    }
    std::memcpy(out + n, s, len);
    n += len;
  };
  const char* p = pattern;
  while (*p && n < size - 1) {
    const char* open = std::strchr(p, '{');
    if (!open) {
      put(p, std::strlen(p));
      break;
    }
    put(p, static_cast<std::size_t>(open - p));
    const char* close = std::strchr(open, '}');
    if (!close) {
      put(open, std::strlen(open));
      break;
    }
    const std::string_view name(open + 1, static_cast<std::size_t>(close - open - 1));
    const MsgArg* arg = nullptr;
    for (const MsgArg& a : args)
      if (name == a.name) arg = &a;
    if (arg)
      put(arg->value, std::strlen(arg->value));
    else
      put(open, static_cast<std::size_t>(close - open + 1));
    p = close + 1;
  }
  out[n] = '\0';
}

Catalogue::Catalogue() {
  for (const MessageDef& d : MessageDefs()) text_.push_back(d.english);
}

const char* Catalogue::FromEnglish(std::string_view english) const {
  const std::vector<MessageDef>& defs = MessageDefs();
  for (std::size_t i = kOwnMessageCount; i < defs.size(); ++i)
    if (defs[i].english == english) return text_[i].c_str();
  for (std::size_t i = static_cast<std::size_t>(Msg::kTooManyStrokes); i < kOwnMessageCount; ++i)
    if (defs[i].english == english) return text_[i].c_str();
  return nullptr;
}

bool Catalogue::Parse(std::string_view text, const std::string& path, const std::string& code,
                      std::vector<std::string>* problems) {
  *this = Catalogue{};
  const std::vector<MessageDef>& defs = MessageDefs();
  std::size_t bad = 0;
  if (!ValidUtf8(text, &bad)) {
    const long line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(bad), '\n');
    problems->push_back(path + ":" + std::to_string(line) + ": not UTF-8 (byte " +
                        std::to_string(bad) + "); the file is not used");
    return false;
  }
  std::vector<bool> given(defs.size(), false);
  bool versioned = false;
  int line_no = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    const std::string_view line = Trim(text.substr(pos, end - pos));
    pos = end + 1;
    ++line_no;
    if (line.empty() || line.front() == '#') {
      if (end == text.size()) break;
      continue;
    }
    const std::string where = path + ":" + std::to_string(line_no) + ": ";
    if (!versioned) {
      const std::string want = "sketchmo-messages " + std::to_string(kMessagesVersion);
      if (line != want) {
        problems->push_back(where + "the first line must be \"" + want + "\", not \"" +
                            std::string(line.substr(0, 60)) + "\"; the file is not used");
        return false;
      }
      versioned = true;
      continue;
    }
    const std::size_t eq = line.find('=');
    if (eq == std::string_view::npos) {
      problems->push_back(where + "not \"key = text\"; line skipped");
      continue;
    }
    const std::string key(Trim(line.substr(0, eq)));
    const std::string value(Trim(line.substr(eq + 1)));
    const auto def = std::find_if(defs.begin(), defs.end(),
                                  [&](const MessageDef& d) { return d.key == key; });
    if (def == defs.end()) {
      problems->push_back(where + "unknown key \"" + key + "\"; line skipped");
      continue;
    }
    const std::size_t index = static_cast<std::size_t>(def - defs.begin());
    std::vector<std::string> want, have;
    Placeholders(def->english, &want);
    if (given[index]) {
      problems->push_back(where + "\"" + key + "\" given twice; the first is kept");
    } else if (value.empty() || value.size() > kMaxMessageBytes) {
      problems->push_back(where + "\"" + key + "\": the text must be 1 to " +
                          std::to_string(kMaxMessageBytes) + " bytes; English is used");
    } else if (!Placeholders(value, &have) ||
               (std::sort(want.begin(), want.end()), std::sort(have.begin(), have.end()),
                want != have)) {
      problems->push_back(where + "\"" + key + "\": placeholders must be those of English (" +
                          def->english + "); English is used");
    } else {
      text_[index] = value;
      given[index] = true;
    }
  }
  if (!versioned) {
    problems->push_back(path + ": empty, no \"sketchmo-messages " +
                        std::to_string(kMessagesVersion) + "\" line; the file is not used");
    return false;
  }
  std::string missing;
  int missing_count = 0;
  for (std::size_t i = 0; i < defs.size(); ++i) {
    if (given[i]) continue;
    if (missing_count++ < 8) missing += (missing.empty() ? "" : ", ") + defs[i].key;
  }
  if (missing_count > 0)
    problems->push_back(path + ": " + std::to_string(missing_count) + " message(s) missing (" +
                        missing + (missing_count > 8 ? ", ..." : "") + "); shown in English");
  code_ = code;
  return true;
}

std::vector<Catalogue> LoadCatalogues(const std::string& dir, std::span<const std::string> codes,
                                      std::vector<std::string>* problems) {
  std::vector<Catalogue> out;
  bool has_english = false;
  for (const std::string& code : codes) {
    if (static_cast<int>(out.size()) >= kMaxLanguages) {
      problems->push_back("language " + code + ": at most " + std::to_string(kMaxLanguages) +
                          " languages are offered; left out");
      continue;
    }
    if (code.size() != 2 || !IsNameChar(code[0]) || !IsNameChar(code[1]) || code[0] == '_' ||
        code[1] == '_') {
      problems->push_back("language \"" + code + "\": not a two-letter code; left out");
      continue;
    }
    if (std::any_of(out.begin(), out.end(), [&](const Catalogue& c) { return c.code() == code; }))
      continue;
    const std::string path = dir + "/" + code + ".txt";
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    if (in) text << in.rdbuf();
    if (!in) {
      problems->push_back(path + ": cannot read it" +
                          std::string(code == "en" ? "; the built-in English is used"
                                                   : "; the language is left out"));
      if (code == "en") {
        out.emplace_back();
        has_english = true;
      }
      continue;
    }
    Catalogue c;
    const bool usable = c.Parse(text.str(), path, code, problems);
    if (!usable && code != "en") continue;
    has_english |= code == "en";
    out.push_back(std::move(c));  // English: the built-in one when the file is unusable
  }
  if (!has_english && out.empty()) out.emplace_back();
  return out;
}

}  // namespace sketchmo::kiosk
