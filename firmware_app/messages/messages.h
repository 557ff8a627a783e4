// SPDX-License-Identifier: MIT
// The kiosk's visitor-facing text in several languages: a message catalogue per language, one
// UTF-8 file each (MESSAGES.md beside this file), read once at start. English is built in (the
// source every catalogue is checked against), so a missing or broken file never leaves a
// screen without text: its messages fall back to English and the problem names file and line.
// The core's sentences (sketch refusals, drawing prompts, query errors) are catalogue messages
// too, keyed by their English text, so the flow and the report keep English and only the
// screens translate.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace sketchmo::kiosk {

// The format version MESSAGES.md describes (the file's first line: "sketchmo-messages 1").
inline constexpr int kMessagesVersion = 1;
// A message's longest translation in bytes (a screen's text line holds 159).
inline constexpr std::size_t kMaxMessageBytes = 150;

// The kiosk's own messages. The core's sentences follow them in the catalogue (CoreMessages()).
enum class Msg : std::uint8_t {
  kLanguageName = 0,  // the language's own name, on its attract button ("Deutsch")
  kDecimalPoint,      // "." or ","
  kAttractTitle,
  kAttractInvite,
  kMotionId,          // {id}
  kDrawingStart,
  kDrawingReady,
  kLooksLike,
  kPostureOfSequence,  // {n}
  kCandidatesTitle,
  kYourSketch,
  kYourPostureOf,  // {n} {count}
  kFigureLeft,
  kFigureRight,
  kStripTitle,
  kStripHint,
  kStripSlotPick,   // {n} {title}
  kStripSlotDrawn,  // {n}
  kResultsTitle,
  kPartialMatch,  // {matched} {count}
  kPlaybackHint,
  kPlaybackTime,  // {time} {length}
  kPlaybackLegendOne,
  kPlaybackLegendMany,
  kLessonPaper,
  kLessonHeadLoop,
  kLessonArmsOneStroke,
  kLessonLegsOneStroke,
  kLessonThreeStrokes,
  kLessonBodyAnywhere,
  kLessonYourTurn,
  kUndo,
  kClear,
  kSearch,
  kKeepDrawing,
  kUseSketch,
  kAddPosture,
  kFindMotions,
  kStartAgain,
  kBack,
  kRemove,
  kPlay,
  kPause,
  kSpeed,  // {speed}
  kLoopOn,
  kLoopOff,
  kResults,
  kTabletDisconnected,
  kAskStaff,
  kOutOfOrderTitle,
  kOutOfOrderSorry,
  kOutOfOrderLater,
  kForStaff,  // the staff line's prefix; the reason after it stays English
  // Set by the flow (its message(), kept in English for the report).
  kTooManyStrokes,
  kNoPostureFound,
  kStripFull,
  kNoMotionFound,
  kYouDrew,  // {count}: appended to a stroke-count refusal
};
inline constexpr int kOwnMessageCount = static_cast<int>(Msg::kYouDrew) + 1;

// Every message of a catalogue: its key and its English text, the kiosk's own first (in Msg
// order), then the core's sentences.
struct MessageDef {
  std::string key;
  std::string english;
};
const std::vector<MessageDef>& MessageDefs();
const char* EnglishText(Msg m);

// The {name} placeholders of a message, in order of appearance. False when a brace is
// unbalanced or a name is not [a-z_]+.
bool Placeholders(std::string_view text, std::vector<std::string>* names);

struct MsgArg {
  const char* name;
  const char* value;
};
// `pattern` with each {name} replaced by its argument's value (an unknown name is kept as
// it is), cut at a whole UTF-8 character to fit `out`. No allocation.
void FormatMessage(const char* pattern, std::span<const MsgArg> args, char* out,
                   std::size_t size);

class Catalogue {
 public:
  Catalogue();  // English, built in
  const char* Text(Msg m) const { return text_[static_cast<std::size_t>(m)].c_str(); }
  const char* TextAt(std::size_t index) const { return text_[index].c_str(); }
  const std::string& code() const { return code_; }  // "en", "de", ...
  // This language's text of an English sentence from the flow or the core (a refusal, a
  // prompt), or null when it is none of the catalogue's.
  const char* FromEnglish(std::string_view english) const;

  // Reads a catalogue file's text. Lines that cannot be used are skipped with a problem
  // ("PATH:LINE: what"), and every message not given keeps its English text (one problem
  // naming the keys). False, with a problem, when the file as a whole cannot be used (not
  // UTF-8, no or a wrong version line); *out is then English.
  bool Parse(std::string_view text, const std::string& path, const std::string& code,
             std::vector<std::string>* problems);

 private:
  std::string code_ = "en";
  std::vector<std::string> text_;
};

// The catalogues of `codes` (ISO 639-1, "en", "de", ...) from dir/CODE.txt, in that order.
// One that cannot be read or used is left out with a problem; one with bad lines or missing
// keys is kept, those messages in English. English is always there: the file when it is
// usable, else built in. Never more than kMaxLanguages; duplicates are left out.
inline constexpr int kMaxLanguages = 4;
std::vector<Catalogue> LoadCatalogues(const std::string& dir, std::span<const std::string> codes,
                                      std::vector<std::string>* problems);

}  // namespace sketchmo::kiosk
