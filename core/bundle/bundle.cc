// SPDX-License-Identifier: MIT
#include "core/bundle/bundle.h"

#include "core/bundle/huge_pages.h"

#include <fcntl.h>
#include <sqlite3.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <limits>
#include <map>

#include "core/bundle/schema.h"
#include "core/projection/projection.h"

namespace sketchmo {
namespace {

// One prepared statement, finalised on scope exit.
class Statement {
 public:
  Statement(sqlite3* db, const char* sql) { ok_ = sqlite3_prepare_v2(db, sql, -1, &st_, nullptr) == SQLITE_OK; }
  ~Statement() { sqlite3_finalize(st_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  bool ok() const { return ok_; }
  bool Step() { return sqlite3_step(st_) == SQLITE_ROW; }
  std::int64_t Int(int c) const { return sqlite3_column_int64(st_, c); }
  double Real(int c) const { return sqlite3_column_double(st_, c); }
  std::string Text(int c) const {
    const unsigned char* t = sqlite3_column_text(st_, c);
    return t ? reinterpret_cast<const char*>(t) : "";
  }
  const std::uint8_t* Blob(int c, int* size) const {
    *size = sqlite3_column_bytes(st_, c);
    return static_cast<const std::uint8_t*>(sqlite3_column_blob(st_, c));
  }
  int Type(int c) const { return sqlite3_column_type(st_, c); }
  int Columns() const { return sqlite3_column_count(st_); }

 private:
  sqlite3_stmt* st_ = nullptr;
  bool ok_ = false;
};

// Hashes every column of the statement's current row, as the content hash defines it. The
// row's bytes are gathered and hashed in one call (the hash is split-invariant): a call per
// column was a sixth of a 754k-point bundle's open.
void HashRow(const Statement& st, ContentHash* h) {
  std::uint8_t gathered[1024];
  std::size_t used = 0;
  const auto add = [&](const void* data, std::size_t size) {
    if (used + size > sizeof gathered) {
      h->Add(gathered, used);
      used = 0;
    }
    if (size > sizeof gathered) {
      h->Add(data, size);
    } else if (size > 0) {
      std::memcpy(gathered + used, data, size);
      used += size;
    }
  };
  for (int c = 0; c < st.Columns(); ++c) {
    const int type = st.Type(c);
    add(&type, sizeof type);
    if (type == SQLITE_INTEGER) {
      const std::int64_t v = st.Int(c);
      add(&v, sizeof v);
    } else if (type == SQLITE_FLOAT) {
      const double v = st.Real(c);
      add(&v, sizeof v);
    } else if (type == SQLITE_BLOB) {
      int size = 0;
      const std::uint8_t* p = st.Blob(c, &size);
      add(&size, sizeof size);
      add(p, static_cast<std::size_t>(size));
    } else {
      const std::string text = st.Text(c);
      const std::uint64_t n = text.size();  // length-prefixed, as ContentHash::AddString
      add(&n, sizeof n);
      add(text.data(), text.size());
    }
  }
  h->Add(gathered, used);
}

// A query's single value (a count, a sum, a maximum), 0 when it has none.
std::int64_t QueryInt(sqlite3* db, const char* sql) {
  Statement st(db, sql);
  return st.ok() && st.Step() ? st.Int(0) : 0;
}
double QueryReal(sqlite3* db, const char* sql) {
  Statement st(db, sql);
  return st.ok() && st.Step() ? st.Real(0) : 0;
}

// Reserves room for `wanted` more elements, but never more than the file could hold at
// `min_bytes` stored bytes per element: the counts come from the file, which may lie, and
// reserving up front spares the reallocations (copies and page faults: a third of the default
// bundle's load time before).
// (`wanted` in double: a hostile count times a row size must not overflow.)
template <typename T>
void ReserveFromFile(sqlite3* db, double wanted, int min_bytes, std::vector<T>* v) {
  const double file_bytes = static_cast<double>(QueryInt(db, "PRAGMA page_count")) *
                            static_cast<double>(QueryInt(db, "PRAGMA page_size"));
  const double n = std::clamp(wanted, 0.0, min_bytes > 0 ? file_bytes / min_bytes : 0.0);
  ReserveHuge(v, v->size() + static_cast<std::size_t>(n));
}

// Hashes every column of every row of `sql` (which must order its rows).
bool HashQuery(sqlite3* db, const char* sql, ContentHash* h) {
  Statement st(db, sql);
  if (!st.ok()) return false;
  while (st.Step()) HashRow(st, h);
  return true;
}

// A double as the refusals print it: "nan", "inf", "1e+300", "0.25".
std::string Number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

bool ParseInt(const std::string& s, int* out) {
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || errno == ERANGE || v < std::numeric_limits<int>::min() ||
      v > std::numeric_limits<int>::max())
    return false;
  *out = static_cast<int>(v);
  return true;
}

}  // namespace

void Fnv1a64::Add(const void* data, std::size_t size) {
  const auto* p = static_cast<const std::uint8_t*>(data);
  for (std::size_t i = 0; i < size; ++i) {
    state ^= p[i];
    state *= 0x100000001b3ull;
  }
}

void Fnv1a64::AddString(const std::string& s) {
  const std::uint64_t n = s.size();
  Add(&n, sizeof n);
  Add(s.data(), s.size());
}

std::string ContentHash::Hex() const {
  if (!lanes_) return fnv_.Hex();
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(lane_.Value()));
  return buf;
}

std::string Fnv1a64::Hex() const {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(state));
  return buf;
}

void AppendFloat32LE(std::vector<std::uint8_t>* out, float v) {
  std::uint32_t u;
  std::memcpy(&u, &v, 4);
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<std::uint8_t>(u >> (8 * i)));
}

float ReadFloat32LE(const std::uint8_t* p) {
  const std::uint32_t u = std::uint32_t{p[0]} | std::uint32_t{p[1]} << 8 |
                          std::uint32_t{p[2]} << 16 | std::uint32_t{p[3]} << 24;
  float v;
  std::memcpy(&v, &u, 4);
  return v;
}

Result<std::string> ComputeBundleContentHash(sqlite3* db) {
  std::int64_t version = 0;
  {
    Statement st(db, "PRAGMA user_version");
    if (st.ok() && st.Step()) version = st.Int(0);
  }
  ContentHash h(static_cast<int>(std::clamp<std::int64_t>(version, 0, 1 << 20)));
  for (const char* q : schema::kContentHashQueries) {
    // A version 1 bundle has no titles table and hashes without it.
    if (q == std::end(schema::kContentHashQueries)[-1] && version < schema::kFirstFormatWithTitles)
      continue;
    if (!HashQuery(db, q, &h)) {
      return Result<std::string>::Fail(std::string("cannot read bundle tables: ") +
                                       sqlite3_errmsg(db));
    }
  }
  return Result<std::string>::Ok(h.Hex());
}

namespace {

// ASCII letters only: descriptions are CMU's English, and a byte of a UTF-8 sequence is
// never an ASCII letter.
bool IsLower(char c) { return c >= 'a' && c <= 'z'; }
bool IsUpper(char c) { return c >= 'A' && c <= 'Z'; }

std::string Trimmed(const std::string& s) {
  const std::size_t a = s.find_first_not_of(' '), b = s.find_last_not_of(' ');
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

// At most `max_bytes`, cut at a word with an ellipsis, never inside a UTF-8 sequence.
std::string Bounded(const std::string& s, std::size_t max_bytes) {
  if (s.size() <= max_bytes) return s;
  static constexpr char kEllipsis[] = "\u2026";
  const std::size_t room = max_bytes - (sizeof kEllipsis - 1);
  std::size_t cut = room;
  while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0u) == 0x80u) --cut;
  const std::size_t space = s.rfind(' ', cut);
  if (space != std::string::npos && space > room / 2) cut = space;
  std::string out = s.substr(0, cut);
  while (!out.empty() && (out.back() == ' ' || out.back() == ',')) out.pop_back();
  return out + kEllipsis;
}

}  // namespace

MotionTitle FallbackTitle(const std::string& description, const std::string& name) {
  // Spaced out: "charleston_side_by_side" and "ZombieWalk" read as words.
  std::string spaced;
  for (std::size_t i = 0; i < description.size(); ++i) {
    const char c = description[i];
    if (c == '_' || c == '\t') {
      spaced += ' ';
      continue;
    }
    if (IsUpper(c) && i > 0 && IsLower(description[i - 1])) spaced += ' ';
    spaced += c;
  }
  std::string words;
  for (char c : spaced)
    if (!(c == ' ' && (words.empty() || words.back() == ' '))) words += c;
  words = Trimmed(words);
  // The first clause ends at " - ", a comma, a semicolon, a colon or a parenthesis.
  std::size_t end = words.find(" - ");
  std::size_t rest = end == std::string::npos ? end : end + 3;
  const std::size_t mark = words.find_first_of(",;:(");
  if (mark != std::string::npos && mark < end) {
    end = mark;
    rest = mark + 1;
  }
  MotionTitle t;
  t.title = Trimmed(words.substr(0, end));
  if (rest != std::string::npos && rest < words.size()) t.subtitle = Trimmed(words.substr(rest));
  if (!t.subtitle.empty() && t.subtitle.back() == ')') t.subtitle.pop_back();
  if (t.title.empty()) {
    t.title = "Motion " + name;
  } else if (IsLower(t.title[0])) {
    t.title[0] = static_cast<char>(t.title[0] - 'a' + 'A');
  }
  t.title = Bounded(t.title, kMaxTitleBytes);
  t.subtitle = Bounded(t.subtitle, kMaxSubtitleBytes);
  return t;
}

std::string CheckTitleText(const std::string& s, std::size_t max_bytes) {
  if (s.size() > max_bytes)
    return std::to_string(s.size()) + " bytes, more than " + std::to_string(max_bytes);
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x20 || c == 0x7f) return "control character at byte " + std::to_string(i);
    const std::size_t n = c < 0x80 ? 1
                          : (c & 0xE0u) == 0xC0u ? 2
                          : (c & 0xF0u) == 0xE0u ? 3
                          : (c & 0xF8u) == 0xF0u ? 4
                                                 : 0;
    bool ok = n > 0 && i + n <= s.size() && !(n == 2 && c < 0xC2);
    for (std::size_t k = 1; ok && k < n; ++k)
      ok = (static_cast<unsigned char>(s[i + k]) & 0xC0u) == 0x80u;
    if (!ok) return "not UTF-8 at byte " + std::to_string(i);
    i += n;
  }
  return "";
}

Pose3D Bundle::PlaybackFrame(const BundleMotion& m, int f) const {
  Pose3D p;
  // The loader guarantees at least one frame; a frame past either end is clamped, and a
  // motion without frames (only a hand-made Bundle can have one) gives the zero pose.
  if (m.playback_frames < 1) return p;
  f = f < 0 ? 0 : (f >= m.playback_frames ? m.playback_frames - 1 : f);
  const float* src = &playback[(m.first_playback_frame + static_cast<std::size_t>(f)) * kPoseFloats];
  for (int j = 0; j < kJointCount; ++j) p[j] = {src[3 * j], src[3 * j + 1], src[3 * j + 2]};
  return p;
}

Pose3D Bundle::KeyposePose(int keypose) const {
  Pose3D p;
  const auto& src = keyposes[static_cast<std::size_t>(keypose)].pose;
  for (int j = 0; j < kJointCount; ++j) p[j] = {src[3 * j], src[3 * j + 1], src[3 * j + 2]};
  return p;
}

const float* Bundle::PointFeatures(std::size_t p) const {
  const std::size_t d = static_cast<std::size_t>(dims);
  if (all_features) return p < point_count() ? &features[p * d] : nullptr;
  const std::size_t stride = SpotCheckStride(point_count());
  if (p % stride != 0 || (p / stride + 1) * d > features.size()) return nullptr;
  return &features[p / stride * d];
}

const std::string* Bundle::Meta(const std::string& key) const {
  for (const auto& kv : meta)
    if (kv.first == key) return &kv.second;
  return nullptr;
}

namespace {

// Dimensions a bundle of format `version` may select: [0, this).
int MaxSelectableDim(int version) {
  return version >= schema::kFirstFormatWithJointCoordinates ? kFeatureDimensionCount
                                                             : kDimensionCount;
}

// The stages of LoadBundle, in order. Each reads one part of the file into `b` and returns ""
// or what is wrong ("meta.dims missing"); LoadBundle prefixes the path.
std::string CheckFormatVersion(sqlite3* db, int* format_version) {
  Statement st(db, "PRAGMA user_version");
  if (!st.ok() || !st.Step()) return std::string("not a bundle: ") + sqlite3_errmsg(db);
  const std::int64_t version = st.Int(0);
  if (version < kOldestBundleFormatVersion || version > kBundleFormatVersion)
    return "format version " + std::to_string(version) + ", this sketchmo reads versions " +
           std::to_string(kOldestBundleFormatVersion) + " to " +
           std::to_string(kBundleFormatVersion);
  *format_version = static_cast<int>(version);
  return "";
}

std::string ReadMeta(sqlite3* db, Bundle* b, ContentHash* hash) {
  std::map<std::string, std::string> meta;
  {
    Statement st(db, schema::meta::kSelect);
    if (!st.ok()) return std::string("not a bundle (no meta table): ") + sqlite3_errmsg(db);
    while (st.Step()) {
      std::string k = st.Text(schema::meta::kKey);
      // The two keys the content hash leaves out (schema::kContentHashQueries).
      if (hash && k != schema::key::kBuildTime && k != schema::key::kContentHash)
        HashRow(st, hash);
      meta[std::move(k)] = st.Text(schema::meta::kValue);
    }
  }
  for (const auto& kv : meta) b->meta.push_back(kv);
  auto meta_int = [&](const char* key, int* v) {
    auto it = meta.find(key);
    return it != meta.end() && ParseInt(it->second, v);
  };
  namespace key = schema::key;
  if (meta[key::kFormat] != schema::kFormatName) return "meta.format is not sketchmo-bundle";
  int descriptor_version = 0;
  if (!meta_int(key::kDescriptorVersion, &descriptor_version))
    return "meta.descriptor_version missing or not a number";
  if (descriptor_version != kDescriptorVersion)
    return "descriptor version " + std::to_string(descriptor_version) +
           ", this sketchmo computes version " + std::to_string(kDescriptorVersion) +
           ": rebuild the bundle";
  if (!meta_int(key::kDistanceBins, &b->params.distance_bins) ||
      !meta_int(key::kAngleBins, &b->params.angle_bins) ||
      !meta_int(key::kDirectionSectors, &b->params.direction_sectors))
    return "meta: descriptor parameters missing or not numbers";
  if (!b->params.Validate()) return "meta: descriptor parameters out of range";
  const int max_dims = MaxSelectableDim(b->format_version);
  if (!meta_int(key::kDims, &b->dims) || b->dims < 1 || b->dims > max_dims)
    return "meta.dims missing or out of range 1.." + std::to_string(max_dims);
  b->selection = meta[key::kSelection];
  const std::string& fps = meta[key::kPlaybackFps];
  char* end = nullptr;
  b->playback_fps = std::strtod(fps.c_str(), &end);
  b->every_frame = meta[key::kEveryFrame] == "1";
  if (fps.empty() || *end != '\0' || !std::isfinite(b->playback_fps) || b->playback_fps <= 0 ||
      b->playback_fps > kMaxBundleFrameRate)
    return "meta.playback_fps '" + fps + "' is not a frame rate in (0, " +
           Number(kMaxBundleFrameRate) + "]";
  return "";
}

std::string ReadSelectedDims(sqlite3* db, Bundle* b, ContentHash* hash) {
  namespace col = schema::dims;
  Statement st(db, col::kSelect);
  if (!st.ok()) return std::string("no selected_dims table: ") + sqlite3_errmsg(db);
  while (st.Step()) {
    if (hash) HashRow(st, hash);
    const int rank = static_cast<int>(st.Int(col::kRank)), dim = static_cast<int>(st.Int(col::kDim));
    const std::string name = st.Text(col::kName);
    if (rank != static_cast<int>(b->selected_dims.size()))
      return "selected_dims: ranks are not 0.." + std::to_string(b->dims - 1);
    if (dim < 0 || dim >= MaxSelectableDim(b->format_version) || DimensionName(dim) != name)
      return "selected_dims rank " + std::to_string(rank) + ": dimension " + std::to_string(dim) +
             " named '" + name + "' does not match this sketchmo's descriptor";
    b->selected_dims.push_back(dim);
    b->selected_names.push_back(name);
    b->selected_scores.push_back(st.Type(col::kScore) == SQLITE_NULL ? std::nan("")
                                                                      : st.Real(col::kScore));
  }
  if (static_cast<int>(b->selected_dims.size()) != b->dims)
    return "selected_dims has " + std::to_string(b->selected_dims.size()) +
           " rows, meta.dims says " + std::to_string(b->dims);
  return "";
}

// "motions id 3 (49_02)": the row a refusal names.
// The name only when it is a valid one: a hostile name must not reach a terminal as it is.
std::string MotionRow(std::int64_t id, const std::string& name) {
  return "motions id " + std::to_string(id) +
         (MotionNameProblem(name).empty() ? " (" + name + ")" : std::string());
}

// An integer column that must fit in [lo, hi]; "" or what is wrong, naming the field.
std::string CheckRange(const char* field, std::int64_t v, std::int64_t lo, std::int64_t hi) {
  if (v >= lo && v <= hi) return "";
  return std::string(field) + " " + std::to_string(v) + " outside " + std::to_string(lo) +
         ".." + std::to_string(hi);
}

// A frame rate column: finite, positive and at most kMaxBundleFrameRate.
std::string CheckFrameRate(const char* field, double fps) {
  if (std::isfinite(fps) && fps > 0 && fps <= kMaxBundleFrameRate) return "";
  return std::string(field) + " " + Number(fps) + " is not a frame rate in (0, " +
         Number(kMaxBundleFrameRate) + "]";
}

// Reads `floats` coordinates of poses (kPoseFloats each) and checks every one is finite and
// within kMaxBundleCoordinate; "" or the first bad one, as "FIELD frame F joint NAME ...".
std::string ReadPoseFloats(const std::uint8_t* blob, std::size_t floats, const char* field,
                           float* out) {
  for (std::size_t i = 0; i < floats; ++i) {
    const float v = ReadFloat32LE(blob + 4 * i);
    if (!(std::fabs(v) <= kMaxBundleCoordinate)) {  // false for NaN too
      const std::size_t frame = i / kPoseFloats, joint = i % kPoseFloats / 3;
      return std::string(field) + " frame " + std::to_string(frame) + " joint " +
             std::string(kJointNames[joint]) + " " + "xyz"[i % 3] + " is " + Number(v) +
             ", not a finite coordinate within " + Number(kMaxBundleCoordinate) + " m";
    }
    out[i] = v;
  }
  return "";
}

std::string ReadMotions(sqlite3* db, Bundle* b, ContentHash* hash) {
  namespace col = schema::motions;
  Statement st(db, col::kSelect);
  if (!st.ok()) return std::string("no motions table: ") + sqlite3_errmsg(db);
  constexpr std::int64_t kIntMax = std::numeric_limits<int>::max();
  constexpr std::int64_t kIntMin = std::numeric_limits<int>::min();
  ReserveFromFile(db, QueryReal(db, "SELECT total(playback_frames) FROM motions") * kPoseFloats,
                  4, &b->playback);
  while (st.Step()) {
    if (hash) HashRow(st, hash);
    BundleMotion m;
    const std::int64_t id = st.Int(col::kId);
    if (id != static_cast<std::int64_t>(b->motions.size()))
      return "motions: ids are not consecutive from 0";
    m.name = st.Text(col::kName);
    if (const std::string bad = MotionNameProblem(m.name); !bad.empty())
      return MotionRow(id, m.name) + ": name " + bad;
    const std::int64_t subject = st.Int(col::kSubject), trial = st.Int(col::kTrial),
                       offset = st.Int(col::kSourceFrameOffset),
                       source_frames = st.Int(col::kSourceFrames),
                       frames = st.Int(col::kPlaybackFrames);
    m.source_fps = st.Real(col::kSourceFps);
    m.playback_fps = st.Real(col::kPlaybackFps);
    // Counts in 64 bits: a 32-bit product of a huge frame count can wrap to the blob's size.
    std::string why = CheckRange("subject", subject, kIntMin, kIntMax);
    if (why.empty()) why = CheckRange("trial", trial, kIntMin, kIntMax);
    if (why.empty()) why = CheckRange("source_frame_offset", offset, 0, kIntMax);
    if (why.empty()) why = CheckRange("source_frames", source_frames, 1, kIntMax - offset);
    if (why.empty()) why = CheckRange("playback_frames", frames, 1, kIntMax);
    if (why.empty()) why = CheckFrameRate("source_fps", m.source_fps);
    if (why.empty()) why = CheckFrameRate("playback_fps", m.playback_fps);
    if (!why.empty()) return MotionRow(id, m.name) + ": " + why;
    m.subject = static_cast<int>(subject);
    m.trial = static_cast<int>(trial);
    m.source_frame_offset = static_cast<int>(offset);
    m.source_frames = static_cast<int>(source_frames);
    m.playback_frames = static_cast<int>(frames);
    m.description = st.Text(col::kDescription);
    m.categories = st.Text(col::kCategories);
    m.source_file = st.Text(col::kSourceFile);
    m.source_format = st.Text(col::kSourceFormat);
    int size = 0;
    const std::uint8_t* blob = st.Blob(col::kJoints, &size);
    const std::int64_t expected = frames * kPoseFloats * 4;
    if (static_cast<std::int64_t>(size) != expected)
      return MotionRow(id, m.name) + ": joints blob has " + std::to_string(size) +
             " bytes, playback_frames " + std::to_string(frames) + " needs " +
             std::to_string(expected);
    m.first_playback_frame = b->playback.size() / kPoseFloats;
    const std::size_t floats = static_cast<std::size_t>(size) / 4;
    b->playback.resize(b->playback.size() + floats);
    why = ReadPoseFloats(blob, floats, "joints", b->playback.data() + b->playback.size() - floats);
    if (!why.empty()) return MotionRow(id, m.name) + ": " + why;
    b->motions.push_back(std::move(m));
  }
  if (b->motions.empty()) return "the bundle has no motions";
  return "";
}

std::string ReadKeyposes(sqlite3* db, Bundle* b, ContentHash* hash) {
  namespace col = schema::keyposes;
  Statement st(db, col::kSelect);
  if (!st.ok()) return std::string("no keyposes table: ") + sqlite3_errmsg(db);
  ReserveFromFile(db, QueryReal(db, "SELECT max(id) + 1 FROM keyposes"), kPoseFloats * 4,
                  &b->keyposes);
  while (st.Step()) {
    if (hash) HashRow(st, hash);
    BundleKeypose k;
    const std::int64_t id = st.Int(col::kId);
    if (id != static_cast<std::int64_t>(b->keyposes.size()))
      return "keyposes: ids are not consecutive from 0";
    // Made only for a refusal: a string per row was a tenth of the load.
    const auto row = [id] { return "keyposes id " + std::to_string(id); };
    const std::int64_t motion = st.Int(col::kMotion);
    if (motion < 0 || motion >= static_cast<std::int64_t>(b->motions.size()))
      return row() + ": motion " + std::to_string(motion) + " is not a motions id (0.." +
             std::to_string(b->motions.size() - 1) + ")";
    k.motion = static_cast<int>(motion);
    BundleMotion& m = b->motions[static_cast<std::size_t>(k.motion)];
    if (m.keypose_count == 0) {
      m.first_keypose = static_cast<int>(id);
    } else if (m.first_keypose + m.keypose_count != id) {
      return "keyposes: motion " + m.name + "'s key postures are not contiguous";
    }
    ++m.keypose_count;
    // Within the frames kept from the source, and at the time FORMAT.md derives from them.
    const std::int64_t frame = st.Int(col::kSourceFrame);
    const std::int64_t first = m.source_frame_offset, last = first + m.source_frames - 1;
    if (frame < first || frame > last)
      return row() + ": source_frame " + std::to_string(frame) + " outside motion " + m.name +
             "'s kept frames " + std::to_string(first) + ".." + std::to_string(last);
    k.source_frame = static_cast<int>(frame);
    k.time_s = st.Real(col::kTimeS);
    const double length_s = (m.source_frames - 1) / m.source_fps;
    if (!std::isfinite(k.time_s) || k.time_s < 0 || k.time_s > length_s * (1 + 1e-9) + 1e-9)
      return row() + ": time_s " + Number(k.time_s) + " outside motion " + m.name + "'s 0.." +
             Number(length_s) + " s";
    int size = 0;
    const std::uint8_t* blob = st.Blob(col::kPose, &size);
    if (size != kPoseFloats * 4)
      return row() + ": pose blob has " + std::to_string(size) + " bytes, expected " +
             std::to_string(kPoseFloats * 4);
    const std::string why = ReadPoseFloats(blob, kPoseFloats, "pose", k.pose.data());
    if (!why.empty()) return row() + ": " + why;
    b->keyposes.push_back(k);
  }
  if (b->keyposes.empty()) return "the bundle has no key postures";
  return "";
}

std::string ReadPoints(sqlite3* db, Bundle* b, ContentHash* hash) {
  namespace col = schema::points;
  Statement st(db, col::kSelect);
  if (!st.ok()) return std::string("no points table: ") + sqlite3_errmsg(db);
  const double points = QueryReal(db, "SELECT max(id) + 1 FROM points");
  ReserveFromFile(db, points, b->dims * 4, &b->point_keypose);
  ReserveFromFile(db, points, b->dims * 4, &b->point_view);
  // Without all features (so with a stored index the reader accepted, made for as many points
  // as the ids promise; a count that lies makes the ids fail below): the spot-check rows.
  const std::size_t stride = b->all_features ? 1 : SpotCheckStride(b->search->index->points);
  ReserveFromFile(db, std::ceil(points / static_cast<double>(stride)) * b->dims, 4, &b->features);
  std::array<float, kFeatureDimensionCount> values;
  while (st.Step()) {
    if (hash) HashRow(st, hash);
    const std::int64_t id = st.Int(col::kId);
    if (id != static_cast<std::int64_t>(b->point_keypose.size()))
      return "points: ids are not consecutive from 0";
    const auto row = [id] { return "points id " + std::to_string(id); };
    const std::int64_t kp = st.Int(col::kKeypose), view = st.Int(col::kView);
    if (kp < 0 || kp >= static_cast<std::int64_t>(b->keyposes.size()))
      return row() + ": keypose " + std::to_string(kp) + " is not a keyposes id (0.." +
             std::to_string(b->keyposes.size() - 1) + ")";
    if (view < 1 || view > kViewCount)
      return row() + ": view " + std::to_string(view) + " outside 1.." + std::to_string(kViewCount);
    int size = 0;
    const std::uint8_t* blob = st.Blob(col::kFeatures, &size);
    if (size != b->dims * 4)
      return row() + ": features blob has " + std::to_string(size) + " bytes, expected " +
             std::to_string(b->dims * 4);
    b->point_keypose.push_back(static_cast<std::int32_t>(kp));
    b->point_view.push_back(static_cast<std::uint8_t>(view));
    // The 2GPD is a histogram in [0, 1]; one NaN would make every distance NaN and every
    // query answer nothing. The row is checked whole (a loop the compiler vectorises), and
    // searched for its first bad value only when it has one. Appended after (not read into a
    // zero-filled row), so each fresh page is written once.
    bool in_range = true;
    for (int i = 0; i < b->dims; ++i) {
      values[i] = ReadFloat32LE(blob + 4 * i);
      in_range &= values[i] >= 0.0f && values[i] <= 1.0f;  // false for NaN
    }
    for (int i = 0; !in_range && i < b->dims; ++i) {
      if (!(values[i] >= 0.0f && values[i] <= 1.0f))
        return row() + ": features[" + std::to_string(i) + "] (" +
               b->selected_names[static_cast<std::size_t>(i)] + ") is " + Number(values[i]) +
               ", not a number in [0, 1]";
    }
    if (static_cast<std::size_t>(id) % stride == 0)
      b->features.insert(b->features.end(), values.begin(), values.begin() + b->dims);
  }
  if (b->point_keypose.empty()) return "the bundle has no index points";
  return "";
}

// Curated titles (format version 2 on), then a fallback title for every motion without one.
std::string ReadTitles(sqlite3* db, Bundle* b, ContentHash* hash) {
  if (b->format_version >= schema::kFirstFormatWithTitles) {
    namespace col = schema::titles;
    Statement st(db, col::kSelect);
    if (!st.ok()) return std::string("no titles table: ") + sqlite3_errmsg(db);
    while (st.Step()) {
      if (hash) HashRow(st, hash);
      const std::int64_t motion = st.Int(col::kMotion);
      if (motion < 0 || motion >= static_cast<std::int64_t>(b->motions.size()))
        return "titles motion " + std::to_string(motion) + ": not a motions id (0.." +
               std::to_string(b->motions.size() - 1) + ")";
      BundleMotion& m = b->motions[static_cast<std::size_t>(motion)];
      m.title = st.Text(col::kTitle);
      m.subtitle = st.Text(col::kSubtitle);
      const std::string row = "titles motion " + std::to_string(motion) + " (" + m.name + "): ";
      if (m.title.empty()) return row + "title is empty";
      std::string why = CheckTitleText(m.title, kMaxTitleBytes);
      if (!why.empty()) return row + "title: " + why;
      why = CheckTitleText(m.subtitle, kMaxSubtitleBytes);
      if (!why.empty()) return row + "subtitle: " + why;
      m.curated_title = true;
    }
  }
  for (BundleMotion& m : b->motions) {
    if (m.curated_title) continue;
    MotionTitle t = FallbackTitle(m.description, m.name);
    m.title = std::move(t.title);
    m.subtitle = std::move(t.subtitle);
  }
  return "";
}

// The stored content hash against the tables' (FORMAT.md, "Content hash at load"), which the
// stages computed while reading: every row once, in the order and columns the hash covers.
std::string CheckContentHash(const Bundle& b, const std::string& actual) {
  const std::string* stored = b.Meta(schema::key::kContentHash);
  if (!stored || stored->empty())
    return "meta.content_hash missing (load without the hash check to use it)";
  if (actual != *stored)
    return "content hash " + actual + " differs from meta.content_hash " + *stored +
           ": the file was changed after it was built (rebuild it; or load without the hash "
           "check, e.g. --no-hash-check, to use it anyway)";
  return "";
}

// A regular file, checked without blocking: open() of a FIFO with no writer would wait
// forever, and SQLite would open it plainly. "" or why not.
std::string CheckRegularFile(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) return std::string("cannot open: ") + std::strerror(errno);
  struct stat st {};
  const int r = ::fstat(fd, &st);
  const int saved = errno;
  ::close(fd);
  if (r != 0) return std::string("cannot open: ") + std::strerror(saved);
  if (S_ISREG(st.st_mode)) return "";
  const char* what = S_ISDIR(st.st_mode)    ? "a folder"
                     : S_ISFIFO(st.st_mode) ? "a FIFO"
                     : S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode) ? "a device"
                     : S_ISSOCK(st.st_mode) ? "a socket"
                                            : "not a regular file";
  return std::string("is ") + what + ", not a regular file";
}

// Derived data with its own checks: a stored index that does not fit is left out (the
// engine builds one), never a reason to refuse the bundle. Called before the points are read,
// so it takes their count from their ids (which ReadPoints then checks are 0..n-1).
void ReadStoredSearch(sqlite3* db, const std::string& path, const BundleLoadOptions& options,
                      Bundle* b) {
  if (b->format_version < schema::kFirstFormatWithSearchIndex) return;
  const std::string* content_hash = b->Meta(schema::key::kContentHash);
  const std::int64_t points = QueryInt(db, "SELECT max(id) + 1 FROM points");
  b->search = ReadSearchIndex(db, static_cast<std::size_t>(std::max<std::int64_t>(points, 0)),
                              b->dims, content_hash ? *content_hash : "", &b->search_problem);
  if (!b->search_problem.empty()) b->search_problem = path + ": " + b->search_problem;
  b->all_features = options.all_features || !b->search;
}

}  // namespace

Status LoadBundle(const std::string& path, Bundle* out, const BundleLoadOptions& options) {
  const std::string not_regular = CheckRegularFile(path);
  if (!not_regular.empty()) return Status::Fail(path + ": " + not_regular);
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    const std::string msg = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    return Status::Fail(path + ": cannot open: " + msg);
  }
  struct Closer {
    sqlite3* db;
    ~Closer() { sqlite3_close(db); }
  } closer{db};

  Bundle b;
  std::string why = CheckFormatVersion(db, &b.format_version);
  ContentHash hash(b.format_version);
  ContentHash* hashing = options.verify_content_hash ? &hash : nullptr;
  // In kContentHashQueries order, so the rows read are the rows hashed. The stored search
  // index (outside the hash) is read before the points: whether it fits decides which
  // features the points stage keeps.
  using Stage = std::string (*)(sqlite3*, Bundle*, ContentHash*);
  for (Stage stage : {ReadMeta, ReadSelectedDims, ReadMotions, ReadKeyposes}) {
    if (!why.empty()) break;
    why = stage(db, &b, hashing);
  }
  if (why.empty()) ReadStoredSearch(db, path, options, &b);
  for (Stage stage : {ReadPoints, ReadTitles}) {
    if (!why.empty()) break;
    why = stage(db, &b, hashing);
  }
  // Last, so a file that fails a check above is named by that check.
  if (why.empty() && hashing) why = CheckContentHash(b, hash.Hex());
  if (!why.empty()) return Status::Fail(path + ": " + why);
  *out = std::move(b);
  return Status::Ok();
}

std::string MotionNameProblem(std::string_view name) {
  if (name.empty()) return "is empty";
  if (name.size() > kMaxMotionNameBytes)
    return "is " + std::to_string(name.size()) + " bytes, over the limit of " +
           std::to_string(kMaxMotionNameBytes);
  for (std::size_t i = 0; i < name.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(name[i]);
    if (c < 0x20 || c > 0x7e) {
      char byte[8];
      std::snprintf(byte, sizeof byte, "0x%02x", c);
      return "has byte " + std::string(byte) + " at " + std::to_string(i) +
             ", not printable ASCII (0x20 to 0x7e)";
    }
    if (c == ',' || c == '"' || c == '\\' || c == '/')
      return "has '" + std::string(1, static_cast<char>(c)) + "' at " + std::to_string(i) +
             " (a motion name has no , \" \\ or /)";
  }
  if (name.front() == '#' || name.front() == ' ') return "begins with '#' or a space";
  if (name.back() == ' ') return "ends with a space";
  return "";
}

}  // namespace sketchmo
