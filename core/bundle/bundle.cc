// SPDX-License-Identifier: MIT
#include "core/bundle/bundle.h"

#include <sqlite3.h>

#include <cmath>
#include <cstdio>
#include <cstring>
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

// Hashes every column of every row of `sql` (which must order its rows).
bool HashQuery(sqlite3* db, const char* sql, Fnv1a64* h) {
  Statement st(db, sql);
  if (!st.ok()) return false;
  while (st.Step()) {
    for (int c = 0; c < st.Columns(); ++c) {
      const int type = st.Type(c);
      h->Add(&type, sizeof type);
      if (type == SQLITE_INTEGER) {
        const std::int64_t v = st.Int(c);
        h->Add(&v, sizeof v);
      } else if (type == SQLITE_FLOAT) {
        const double v = st.Real(c);
        h->Add(&v, sizeof v);
      } else if (type == SQLITE_BLOB) {
        int size = 0;
        const std::uint8_t* p = st.Blob(c, &size);
        h->Add(&size, sizeof size);
        h->Add(p, static_cast<std::size_t>(size));
      } else {
        h->AddString(st.Text(c));
      }
    }
  }
  return true;
}

bool ParseInt(const std::string& s, int* out) {
  char* end = nullptr;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0') return false;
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

std::string ComputeBundleContentHash(sqlite3* db, std::string* error) {
  Fnv1a64 h;
  for (const char* q : schema::kContentHashQueries) {
    if (!HashQuery(db, q, &h)) {
      if (error) *error = std::string("cannot read bundle tables: ") + sqlite3_errmsg(db);
      return "";
    }
  }
  return h.Hex();
}

Pose3D Bundle::PlaybackFrame(const BundleMotion& m, int f) const {
  Pose3D p;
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

const std::string* Bundle::Meta(const std::string& key) const {
  for (const auto& kv : meta)
    if (kv.first == key) return &kv.second;
  return nullptr;
}

namespace {

// The stages of LoadBundle, in order. Each reads one part of the file into `b` and returns ""
// or what is wrong ("meta.dims missing"); LoadBundle prefixes the path.
std::string CheckFormatVersion(sqlite3* db) {
  Statement st(db, "PRAGMA user_version");
  if (!st.ok() || !st.Step()) return std::string("not a bundle: ") + sqlite3_errmsg(db);
  const std::int64_t version = st.Int(0);
  if (version != kBundleFormatVersion)
    return "format version " + std::to_string(version) + ", this sketchmo reads version " +
           std::to_string(kBundleFormatVersion);
  return "";
}

std::string ReadMeta(sqlite3* db, Bundle* b) {
  std::map<std::string, std::string> meta;
  {
    Statement st(db, schema::meta::kSelect);
    if (!st.ok()) return std::string("not a bundle (no meta table): ") + sqlite3_errmsg(db);
    while (st.Step()) meta[st.Text(schema::meta::kKey)] = st.Text(schema::meta::kValue);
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
  if (!meta_int(key::kDims, &b->dims) || b->dims < 1 || b->dims > kDimensionCount)
    return "meta.dims missing or out of range 1..783";
  b->selection = meta[key::kSelection];
  b->playback_fps = std::strtod(meta[key::kPlaybackFps].c_str(), nullptr);
  b->every_frame = meta[key::kEveryFrame] == "1";
  if (!(b->playback_fps > 0)) return "meta.playback_fps missing or not positive";
  return "";
}

std::string ReadSelectedDims(sqlite3* db, Bundle* b) {
  namespace col = schema::dims;
  Statement st(db, col::kSelect);
  if (!st.ok()) return std::string("no selected_dims table: ") + sqlite3_errmsg(db);
  while (st.Step()) {
    const int rank = static_cast<int>(st.Int(col::kRank)), dim = static_cast<int>(st.Int(col::kDim));
    const std::string name = st.Text(col::kName);
    if (rank != static_cast<int>(b->selected_dims.size()))
      return "selected_dims: ranks are not 0.." + std::to_string(b->dims - 1);
    if (dim < 0 || dim >= kDimensionCount || DimensionName(dim) != name)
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

std::string ReadMotions(sqlite3* db, Bundle* b) {
  namespace col = schema::motions;
  Statement st(db, col::kSelect);
  if (!st.ok()) return std::string("no motions table: ") + sqlite3_errmsg(db);
  while (st.Step()) {
    BundleMotion m;
    if (st.Int(col::kId) != static_cast<std::int64_t>(b->motions.size()))
      return "motions: ids are not consecutive from 0";
    m.name = st.Text(col::kName);
    m.subject = static_cast<int>(st.Int(col::kSubject));
    m.trial = static_cast<int>(st.Int(col::kTrial));
    m.description = st.Text(col::kDescription);
    m.categories = st.Text(col::kCategories);
    m.source_file = st.Text(col::kSourceFile);
    m.source_format = st.Text(col::kSourceFormat);
    m.source_fps = st.Real(col::kSourceFps);
    m.source_frame_offset = static_cast<int>(st.Int(col::kSourceFrameOffset));
    m.source_frames = static_cast<int>(st.Int(col::kSourceFrames));
    m.playback_fps = st.Real(col::kPlaybackFps);
    m.playback_frames = static_cast<int>(st.Int(col::kPlaybackFrames));
    int size = 0;
    const std::uint8_t* blob = st.Blob(col::kJoints, &size);
    if (m.playback_frames < 0 || size != m.playback_frames * kJointCount * 3 * 4)
      return "motion " + m.name + ": joints blob has " + std::to_string(size) +
             " bytes, expected " + std::to_string(m.playback_frames * kJointCount * 12);
    m.first_playback_frame = b->playback.size() / kPoseFloats;
    for (int i = 0; i < size; i += 4) b->playback.push_back(ReadFloat32LE(blob + i));
    b->motions.push_back(std::move(m));
  }
  return "";
}

std::string ReadKeyposes(sqlite3* db, Bundle* b) {
  namespace col = schema::keyposes;
  Statement st(db, col::kSelect);
  if (!st.ok()) return std::string("no keyposes table: ") + sqlite3_errmsg(db);
  while (st.Step()) {
    BundleKeypose k;
    const int id = static_cast<int>(st.Int(col::kId));
    if (id != static_cast<int>(b->keyposes.size())) return "keyposes: ids are not consecutive from 0";
    k.motion = static_cast<int>(st.Int(col::kMotion));
    if (k.motion < 0 || k.motion >= static_cast<int>(b->motions.size()))
      return "keypose " + std::to_string(id) + ": unknown motion " + std::to_string(k.motion);
    BundleMotion& m = b->motions[static_cast<std::size_t>(k.motion)];
    if (m.keypose_count == 0) {
      m.first_keypose = id;
    } else if (m.first_keypose + m.keypose_count != id) {
      return "keyposes: motion " + m.name + "'s key postures are not contiguous";
    }
    ++m.keypose_count;
    k.source_frame = static_cast<int>(st.Int(col::kSourceFrame));
    k.time_s = st.Real(col::kTimeS);
    int size = 0;
    const std::uint8_t* blob = st.Blob(col::kPose, &size);
    if (size != kPoseFloats * 4)
      return "keypose " + std::to_string(id) + ": pose blob has " + std::to_string(size) +
             " bytes, expected " + std::to_string(kPoseFloats * 4);
    for (int i = 0; i < kPoseFloats; ++i) k.pose[i] = ReadFloat32LE(blob + 4 * i);
    b->keyposes.push_back(k);
  }
  return "";
}

std::string ReadPoints(sqlite3* db, Bundle* b) {
  namespace col = schema::points;
  Statement st(db, col::kSelect);
  if (!st.ok()) return std::string("no points table: ") + sqlite3_errmsg(db);
  while (st.Step()) {
    const std::int64_t id = st.Int(col::kId);
    if (id != static_cast<std::int64_t>(b->point_keypose.size()))
      return "points: ids are not consecutive from 0";
    const std::int64_t kp = st.Int(col::kKeypose), view = st.Int(col::kView);
    if (kp < 0 || kp >= static_cast<std::int64_t>(b->keyposes.size()))
      return "point " + std::to_string(id) + ": unknown keypose " + std::to_string(kp);
    if (view < 1 || view > kViewCount)
      return "point " + std::to_string(id) + ": view " + std::to_string(view) + " outside 1.." +
             std::to_string(kViewCount);
    int size = 0;
    const std::uint8_t* blob = st.Blob(col::kFeatures, &size);
    if (size != b->dims * 4)
      return "point " + std::to_string(id) + ": features blob has " + std::to_string(size) +
             " bytes, expected " + std::to_string(b->dims * 4);
    b->point_keypose.push_back(static_cast<std::int32_t>(kp));
    b->point_view.push_back(static_cast<std::uint8_t>(view));
    for (int i = 0; i < size; i += 4) b->features.push_back(ReadFloat32LE(blob + i));
  }
  if (b->point_keypose.empty()) return "the bundle has no index points";
  return "";
}

}  // namespace

Status LoadBundle(const std::string& path, Bundle* out) {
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
  std::string why = CheckFormatVersion(db);
  using Stage = std::string (*)(sqlite3*, Bundle*);
  for (Stage stage : {ReadMeta, ReadSelectedDims, ReadMotions, ReadKeyposes, ReadPoints}) {
    if (!why.empty()) break;
    why = stage(db, &b);
  }
  if (!why.empty()) return Status::Fail(path + ": " + why);
  *out = std::move(b);
  return Status::Ok();
}

}  // namespace sketchmo
