// SPDX-License-Identifier: MIT
#include "tools/builder/bundle_writer.h"

#include <fcntl.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "core/bundle/bundle.h"
#include "core/bundle/schema.h"

namespace sketchmo::builder {
namespace {

std::vector<std::uint8_t> Blob(const float* v, std::size_t n) {
  std::vector<std::uint8_t> out;
  out.reserve(n * 4);
  for (std::size_t i = 0; i < n; ++i) AppendFloat32LE(&out, v[i]);
  return out;
}

class Writer {
 public:
  explicit Writer(sqlite3* db) : db_(db) {}
  bool Exec(const char* sql) {
    char* msg = nullptr;
    if (sqlite3_exec(db_, sql, nullptr, nullptr, &msg) == SQLITE_OK) return true;
    error_ = msg ? msg : "unknown SQLite error";
    sqlite3_free(msg);
    return false;
  }
  sqlite3_stmt* Prepare(const char* sql) {
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(db_, sql, -1, &st, nullptr) != SQLITE_OK) error_ = sqlite3_errmsg(db_);
    return st;
  }
  bool Done(sqlite3_stmt* st) {
    const bool ok = sqlite3_step(st) == SQLITE_DONE;
    if (!ok) error_ = sqlite3_errmsg(db_);
    sqlite3_reset(st);
    return ok;
  }
  const std::string& error() const { return error_; }

 private:
  sqlite3* db_;
  std::string error_;
};

void BindText(sqlite3_stmt* st, int i, const std::string& s) {
  sqlite3_bind_text(st, i, s.c_str(), static_cast<int>(s.size()), SQLITE_TRANSIENT);
}
void BindBlob(sqlite3_stmt* st, int i, const std::vector<std::uint8_t>& b) {
  sqlite3_bind_blob(st, i, b.data(), static_cast<int>(b.size()), SQLITE_TRANSIENT);
}

// The content hash stored.
Result<std::string> FillDatabase(sqlite3* db, const Bundle& b) {
  using Hash = Result<std::string>;
  Writer w(db);
  auto fail = [&](const std::string& what) { return Hash::Fail(what + ": " + w.error()); };
  // No journal and no syncs while filling: the file is a private temporary until renamed, and
  // it is synced once at the end.
  if (!w.Exec("PRAGMA journal_mode=OFF; PRAGMA synchronous=OFF; PRAGMA page_size=8192;"))
    return fail("pragmas");
  if (!w.Exec(schema::kCreateTables)) return fail("schema");
  if (!w.Exec(("PRAGMA user_version=" + std::to_string(kBundleFormatVersion)).c_str()))
    return fail("user_version");
  if (!w.Exec("BEGIN")) return fail("begin");

  sqlite3_stmt* meta = w.Prepare(schema::meta::kInsert);
  for (const auto& [k, v] : b.meta) {
    BindText(meta, schema::meta::kKey + 1, k);
    BindText(meta, schema::meta::kValue + 1, v);
    if (!w.Done(meta)) return fail("meta " + k);
  }
  namespace dc = schema::dims;
  sqlite3_stmt* dims = w.Prepare(dc::kInsert);
  for (std::size_t i = 0; i < b.selected_dims.size(); ++i) {
    sqlite3_bind_int64(dims, dc::kRank + 1, static_cast<sqlite3_int64>(i));
    sqlite3_bind_int(dims, dc::kDim + 1, b.selected_dims[i]);
    BindText(dims, dc::kName + 1, b.selected_names[i]);
    // SQLite has no NaN (it would store NULL anyway): a dimension without a score is NULL.
    if (std::isnan(b.selected_scores[i])) {
      sqlite3_bind_null(dims, dc::kScore + 1);
    } else {
      sqlite3_bind_double(dims, dc::kScore + 1, b.selected_scores[i]);
    }
    if (!w.Done(dims)) return fail("selected_dims");
  }
  namespace mc = schema::motions;
  sqlite3_stmt* mo = w.Prepare(mc::kInsert);
  std::size_t frame = 0;  // motions' playback frames are stored back to back
  for (std::size_t i = 0; i < b.motions.size(); ++i) {
    const BundleMotion& m = b.motions[i];
    sqlite3_bind_int64(mo, mc::kId + 1, static_cast<sqlite3_int64>(i));
    BindText(mo, mc::kName + 1, m.name);
    sqlite3_bind_int(mo, mc::kSubject + 1, m.subject);
    sqlite3_bind_int(mo, mc::kTrial + 1, m.trial);
    BindText(mo, mc::kDescription + 1, m.description);
    BindText(mo, mc::kCategories + 1, m.categories);
    BindText(mo, mc::kSourceFile + 1, m.source_file);
    BindText(mo, mc::kSourceFormat + 1, m.source_format);
    sqlite3_bind_double(mo, mc::kSourceFps + 1, m.source_fps);
    sqlite3_bind_int(mo, mc::kSourceFrameOffset + 1, m.source_frame_offset);
    sqlite3_bind_int(mo, mc::kSourceFrames + 1, m.source_frames);
    sqlite3_bind_double(mo, mc::kPlaybackFps + 1, m.playback_fps);
    sqlite3_bind_int(mo, mc::kPlaybackFrames + 1, m.playback_frames);
    const std::size_t floats = static_cast<std::size_t>(m.playback_frames) * kPoseFloats;
    if ((frame * kPoseFloats) + floats > b.playback.size()) {
      return Hash::Fail("motion " + m.name + ": playback frames beyond Bundle::playback");
    }
    BindBlob(mo, mc::kJoints + 1, Blob(&b.playback[frame * kPoseFloats], floats));
    frame += static_cast<std::size_t>(m.playback_frames);
    if (!w.Done(mo)) return fail("motion " + m.name);
  }
  namespace kc = schema::keyposes;
  sqlite3_stmt* kp = w.Prepare(kc::kInsert);
  for (std::size_t i = 0; i < b.keyposes.size(); ++i) {
    const BundleKeypose& k = b.keyposes[i];
    sqlite3_bind_int64(kp, kc::kId + 1, static_cast<sqlite3_int64>(i));
    sqlite3_bind_int(kp, kc::kMotion + 1, k.motion);
    sqlite3_bind_int(kp, kc::kSourceFrame + 1, k.source_frame);
    sqlite3_bind_double(kp, kc::kTimeS + 1, k.time_s);
    BindBlob(kp, kc::kPose + 1, Blob(k.pose.data(), k.pose.size()));
    if (!w.Done(kp)) return fail("keypose");
  }
  namespace pc = schema::points;
  sqlite3_stmt* pt = w.Prepare(pc::kInsert);
  const std::size_t d = b.selected_dims.size();
  for (std::size_t i = 0; i < b.point_keypose.size(); ++i) {
    sqlite3_bind_int64(pt, pc::kId + 1, static_cast<sqlite3_int64>(i));
    sqlite3_bind_int(pt, pc::kKeypose + 1, b.point_keypose[i]);
    sqlite3_bind_int(pt, pc::kView + 1, b.point_view[i]);
    BindBlob(pt, pc::kFeatures + 1, Blob(&b.features[i * d], d));
    if (!w.Done(pt)) return fail("point");
  }
  namespace tc = schema::titles;
  sqlite3_stmt* ti = w.Prepare(tc::kInsert);
  for (std::size_t i = 0; i < b.motions.size(); ++i) {
    const BundleMotion& m = b.motions[i];
    if (!m.curated_title) continue;
    sqlite3_bind_int64(ti, tc::kMotion + 1, static_cast<sqlite3_int64>(i));
    BindText(ti, tc::kTitle + 1, m.title);
    BindText(ti, tc::kSubtitle + 1, m.subtitle);
    if (!w.Done(ti)) return fail("title of " + m.name);
  }
  for (sqlite3_stmt* st : {meta, dims, mo, kp, pt, ti}) sqlite3_finalize(st);
  if (!w.Exec("COMMIT")) return fail("commit");

  Hash hashed = ComputeBundleContentHash(db);
  if (!hashed.ok()) return hashed;
  const std::string& hash = *hashed.value;
  sqlite3_stmt* h = w.Prepare(schema::meta::kInsert);
  BindText(h, schema::meta::kKey + 1, schema::key::kContentHash);
  BindText(h, schema::meta::kValue + 1, hash);
  const bool stored = w.Done(h);
  sqlite3_finalize(h);
  if (!stored) return fail("content_hash");
  // The search index last: it names the content hash it was made for.
  if (!b.search) return hashed;
  namespace sc = schema::search_index;
  if (!w.Exec("BEGIN")) return fail("begin");
  sqlite3_stmt* si = w.Prepare(sc::kInsert);
  const std::vector<SearchIndexPart> parts = EncodeSearchIndex(*b.search, hash);
  for (std::size_t i = 0; i < parts.size(); ++i) {
    sqlite3_bind_int64(si, sc::kPart + 1, static_cast<sqlite3_int64>(i));
    BindText(si, sc::kName + 1, parts[i].name);
    // Bound in place (SQLITE_STATIC: the part outlives the step); an empty part's data() may
    // be null, which would bind NULL.
    if (parts[i].data.empty())
      sqlite3_bind_zeroblob(si, sc::kData + 1, 0);
    else
      sqlite3_bind_blob64(si, sc::kData + 1, parts[i].data.data(), parts[i].data.size(),
                          SQLITE_STATIC);
    if (!w.Done(si)) {
      sqlite3_finalize(si);
      return fail("search index part " + parts[i].name);
    }
  }
  sqlite3_finalize(si);
  if (!w.Exec("COMMIT")) return fail("commit");
  return hashed;
}

bool SyncPath(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  ::close(fd);
  return ok;
}

}  // namespace

std::string BundleTempPath(const std::string& path) {
  return path + ".tmp-" + std::to_string(::getpid());
}

Result<std::string> WriteBundle(const std::string& path, const Bundle& bundle) {
  const std::string tmp = BundleTempPath(path);
  std::remove(tmp.c_str());
  auto fail = [&](const std::string& what) {
    std::remove(tmp.c_str());
    return Result<std::string>::Fail(tmp + ": " + what);
  };
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(tmp.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) !=
      SQLITE_OK) {
    const std::string msg = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    return fail("cannot create: " + msg);
  }
  Result<std::string> filled = FillDatabase(db, bundle);
  if (sqlite3_close(db) != SQLITE_OK && filled.ok()) return fail("cannot close");
  if (!filled.ok()) return fail(filled.error);
  if (!SyncPath(tmp)) return fail("cannot sync to disk");
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    return fail(std::string("cannot rename to ") + path + ": " + std::strerror(errno));
  // Make the rename itself durable.
  const std::filesystem::path dir = std::filesystem::absolute(path).parent_path();
  SyncPath(dir.string());
  return filled;
}

}  // namespace sketchmo::builder
