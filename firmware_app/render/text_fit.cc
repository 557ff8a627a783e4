// SPDX-License-Identifier: MIT
#include "firmware_app/render/text_fit.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace sketchmo::kiosk {
namespace {

constexpr std::size_t kMaxBytes = sizeof(TextItem::text) - 1;
constexpr char kEllipsis[] = "\u2026";
constexpr int kMaxLines = 8;

struct Line {
  std::size_t begin = 0, end = 0;
  bool ellipsis = false;
};

bool IsContinuation(char c) { return (static_cast<unsigned char>(c) & 0xC0u) == 0x80u; }

// The whole-character prefix of `s` of at most n bytes.
std::size_t CharBoundary(const char* s, std::size_t n) {
  while (n > 0 && IsContinuation(s[n])) --n;
  return n;
}

class Layout {
 public:
  Layout(TextMeasure* m, const char* text, std::size_t len, float width)
      : m_(m), text_(text), len_(len), width_(width) {}

  // Greedy lines at `size`, at most `allowed`. `force`: the last line is cut with an ellipsis
  // and a word longer than a line is broken, so it always succeeds; otherwise false when the
  // text does not fit.
  bool Run(int size, int allowed, bool force) {
    count_ = 0;
    std::size_t pos = SkipSpaces(0);
    while (pos < len_) {
      if (count_ == allowed) return false;
      Line& line = lines_[static_cast<std::size_t>(count_++)];
      line = {pos, pos, false};
      if (force && count_ == allowed && !Fits(pos, len_, false, size)) {
        line.end = LongestFit(pos, len_, true, size);
        line.ellipsis = true;
        return true;
      }
      // Most strings fit whole: one measurement.
      line.end = Fits(pos, len_, false, size) ? len_ : LongestWordFit(pos, size);
      if (line.end == pos) {
        if (!force) return false;
        line.end = std::max(LongestFit(pos, len_, false, size), NextChar(pos));
      }
      pos = SkipSpaces(line.end);
    }
    return true;
  }
  int count() const { return count_; }
  const Line& line(int i) const { return lines_[static_cast<std::size_t>(i)]; }
  // Line i as a NUL-terminated string in `out`.
  void Copy(const Line& l, char* out) const {
    std::size_t n = l.end - l.begin;
    std::memcpy(out, text_ + l.begin, n);
    if (l.ellipsis) {
      while (n > 0 && (out[n - 1] == ' ' || out[n - 1] == ',')) --n;
      std::memcpy(out + n, kEllipsis, sizeof kEllipsis);
    } else {
      out[n] = '\0';
    }
  }

 private:
  std::size_t SkipSpaces(std::size_t p) const {
    while (p < len_ && text_[p] == ' ') ++p;
    return p;
  }
  std::size_t NextChar(std::size_t p) const {
    ++p;
    while (p < len_ && IsContinuation(text_[p])) ++p;
    return p;
  }
  bool Fits(std::size_t b, std::size_t e, bool ellipsis, int size) {
    Copy({b, e, ellipsis}, buf_);
    return m_->Width(buf_, size) <= width_;
  }
  // The end of the most words from `b` that fit on one line (b itself when not one does).
  // Binary search on the word ends: widths grow with the words.
  std::size_t LongestWordFit(std::size_t b, int size) {
    std::array<std::size_t, kMaxBytes / 2 + 1> ends{};
    std::size_t n = 0;
    for (std::size_t e = b; e < len_ && n < ends.size();) {
      while (e < len_ && text_[e] != ' ') ++e;
      ends[n++] = e;
      e = SkipSpaces(e);
    }
    std::size_t lo = 0, hi = n;  // ends[0, lo) fit; ends[hi, n) do not
    while (lo < hi) {
      const std::size_t mid = (lo + hi) / 2;
      if (Fits(b, ends[mid], false, size)) {
        lo = mid + 1;
      } else {
        hi = mid;
      }
    }
    return lo == 0 ? b : ends[lo - 1];
  }
  // The longest prefix of [b, e) that fits (with an ellipsis when asked): at a word end when one
  // fits, else at a character. Binary search on characters: widths grow with the prefix.
  std::size_t LongestFit(std::size_t b, std::size_t e, bool ellipsis, int size) {
    std::size_t lo = b, hi = e;  // lo fits (the empty prefix, taken to fit), hi may not
    if (Fits(b, e, ellipsis, size)) return e;
    while (hi - lo > 1) {
      const std::size_t mid = b + CharBoundary(text_ + b, (lo + hi) / 2 - b);
      if (mid <= lo) break;
      (Fits(b, mid, ellipsis, size) ? lo : hi) = mid;
    }
    for (std::size_t w = lo; w > b + (lo - b) / 2; --w)
      if (text_[w] == ' ') return w;  // a word end in the second half of what fits
    return lo;
  }

  TextMeasure* m_;
  const char* text_;
  std::size_t len_;
  float width_;
  std::array<Line, kMaxLines> lines_{};
  int count_ = 0;
  char buf_[kMaxBytes + sizeof kEllipsis]{};
};

}  // namespace

void TextList::ScaleAlpha(float share) {
  const float k = std::clamp(share, 0.0f, 1.0f);
  for (int i = 0; i < count_; ++i) {
    raster::Rgba& c = items_[static_cast<std::size_t>(i)].colour;
    c.a = static_cast<std::uint8_t>(static_cast<float>(c.a) * k + 0.5f);
  }
}

TextItem* TextList::Add(const char* text, float x, float y, float size_px, raster::Rgba colour,
                        TextAlign align) {
  if (count_ >= kCapacity || text == nullptr || text[0] == '\0') return nullptr;
  TextItem& t = items_[static_cast<std::size_t>(count_++)];
  const std::size_t n = CharBoundary(text, std::min(std::strlen(text), kMaxBytes));
  std::memcpy(t.text.data(), text, n);
  t.text[n] = '\0';
  t.x = x;
  t.y = y;
  t.size_px = size_px;
  t.colour = colour;
  t.align = align;
  t.box = {};
  t.fitted = false;
  return &t;
}

int AddTextInBox(TextList* list, TextMeasure* measure, const char* text, const raster::RectF& box,
                 const TextBoxStyle& style) {
  if (text == nullptr || text[0] == '\0') return 0;
  const float ax = style.align == TextAlign::kLeft    ? box.x
                   : style.align == TextAlign::kRight ? box.x + box.w
                                                      : box.x + box.w / 2;
  if (measure == nullptr) {
    TextItem* t = list->Add(text, ax, box.y + box.h / 2, style.size_px, style.colour, style.align);
    if (t) t->box = box;
    return t ? 1 : 0;
  }
  const std::size_t len = CharBoundary(text, std::min(std::strlen(text), kMaxBytes));
  Layout layout(measure, text, len, box.w);
  const int largest = std::max(1, static_cast<int>(std::lround(style.size_px)));
  const int smallest = std::clamp(static_cast<int>(std::lround(style.min_size_px)), 1, largest);
  const int max_lines = std::clamp(style.max_lines, 1, kMaxLines);
  int size = smallest;
  float line_h = 0;
  bool done = false;
  for (int s = largest; s >= smallest && !done; --s) {
    line_h = measure->Height(s);
    const int allowed = std::min(max_lines, static_cast<int>(box.h / std::max(line_h, 1.0f)));
    size = s;
    if (allowed >= 1) done = layout.Run(s, allowed, false);
  }
  if (!done) {
    size = smallest;
    line_h = measure->Height(size);
    layout.Run(size, std::clamp(static_cast<int>(box.h / std::max(line_h, 1.0f)), 1, max_lines),
               true);
  }
  const float top = box.y + box.h / 2 - line_h * static_cast<float>(layout.count()) / 2;
  char buf[kMaxBytes + sizeof kEllipsis];
  int added = 0;
  for (int i = 0; i < layout.count(); ++i) {
    layout.Copy(layout.line(i), buf);
    TextItem* t = list->Add(buf, ax, top + line_h * (static_cast<float>(i) + 0.5f),
                            static_cast<float>(size), style.colour, style.align);
    if (!t) break;
    t->box = box;
    t->fitted = true;
    ++added;
  }
  return added;
}

}  // namespace sketchmo::kiosk
