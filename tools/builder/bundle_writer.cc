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

namespace sketchmo::builder {
namespace {

char g_temp_path[4096] = "";

const char* kSchema = R"sql(
CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE selected_dims(rank INTEGER PRIMARY KEY, dim INTEGER NOT NULL, name TEXT NOT NULL,
                           score REAL);
CREATE TABLE motions(id INTEGER PRIMARY KEY, name TEXT NOT NULL UNIQUE, subject INTEGER NOT NULL,
                     trial INTEGER NOT NULL, description TEXT NOT NULL, categories TEXT NOT NULL,
                     source_file TEXT NOT NULL, source_format TEXT NOT NULL,
                     source_fps REAL NOT NULL, source_frame_offset INTEGER NOT NULL,
                     source_frames INTEGER NOT NULL, playback_fps REAL NOT NULL,
                     playback_frames INTEGER NOT NULL, joints BLOB NOT NULL);
CREATE TABLE keyposes(id INTEGER PRIMARY KEY, motion INTEGER NOT NULL, source_frame INTEGER NOT NULL,
                      time_s REAL NOT NULL, pose BLOB NOT NULL);
CREATE TABLE points(id INTEGER PRIMARY KEY, keypose INTEGER NOT NULL, view INTEGER NOT NULL,
                    features BLOB NOT NULL);
)sql";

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

bool FillDatabase(sqlite3* db, const BundleContents& c, std::string* hash, std::string* error) {
  Writer w(db);
  auto fail = [&](const std::string& what) {
    *error = what + ": " + w.error();
    return false;
  };
  // No journal and no syncs while filling: the file is a private temporary until renamed, and
  // it is synced once at the end.
  if (!w.Exec("PRAGMA journal_mode=OFF; PRAGMA synchronous=OFF; PRAGMA page_size=8192;"))
    return fail("pragmas");
  if (!w.Exec(kSchema)) return fail("schema");
  if (!w.Exec(("PRAGMA user_version=" + std::to_string(kBundleFormatVersion)).c_str()))
    return fail("user_version");
  if (!w.Exec("BEGIN")) return fail("begin");

  sqlite3_stmt* meta = w.Prepare("INSERT INTO meta VALUES (?, ?)");
  for (const auto& [k, v] : c.meta) {
    BindText(meta, 1, k);
    BindText(meta, 2, v);
    if (!w.Done(meta)) return fail("meta " + k);
  }
  sqlite3_stmt* dims = w.Prepare("INSERT INTO selected_dims VALUES (?, ?, ?, ?)");
  for (std::size_t i = 0; i < c.dims.size(); ++i) {
    sqlite3_bind_int64(dims, 1, static_cast<sqlite3_int64>(i));
    sqlite3_bind_int(dims, 2, c.dims[i].dim);
    BindText(dims, 3, c.dims[i].name);
    // SQLite has no NaN (it would store NULL anyway): a dimension without a score is NULL.
    if (std::isnan(c.dims[i].score)) {
      sqlite3_bind_null(dims, 4);
    } else {
      sqlite3_bind_double(dims, 4, c.dims[i].score);
    }
    if (!w.Done(dims)) return fail("selected_dims");
  }
  sqlite3_stmt* mo = w.Prepare(
      "INSERT INTO motions VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  for (std::size_t i = 0; i < c.motions.size(); ++i) {
    const WriterMotion& m = c.motions[i];
    sqlite3_bind_int64(mo, 1, static_cast<sqlite3_int64>(i));
    BindText(mo, 2, m.name);
    sqlite3_bind_int(mo, 3, m.subject);
    sqlite3_bind_int(mo, 4, m.trial);
    BindText(mo, 5, m.description);
    BindText(mo, 6, m.categories);
    BindText(mo, 7, m.source_file);
    BindText(mo, 8, m.source_format);
    sqlite3_bind_double(mo, 9, m.source_fps);
    sqlite3_bind_int(mo, 10, m.source_frame_offset);
    sqlite3_bind_int(mo, 11, m.source_frames);
    sqlite3_bind_double(mo, 12, m.playback_fps);
    sqlite3_bind_int64(mo, 13, static_cast<sqlite3_int64>(m.playback.size() / (kJointCount * 3)));
    BindBlob(mo, 14, Blob(m.playback.data(), m.playback.size()));
    if (!w.Done(mo)) return fail("motion " + m.name);
  }
  sqlite3_stmt* kp = w.Prepare("INSERT INTO keyposes VALUES (?, ?, ?, ?, ?)");
  for (std::size_t i = 0; i < c.keyposes.size(); ++i) {
    const WriterKeypose& k = c.keyposes[i];
    sqlite3_bind_int64(kp, 1, static_cast<sqlite3_int64>(i));
    sqlite3_bind_int(kp, 2, k.motion);
    sqlite3_bind_int(kp, 3, k.source_frame);
    sqlite3_bind_double(kp, 4, k.time_s);
    BindBlob(kp, 5, Blob(k.pose.data(), k.pose.size()));
    if (!w.Done(kp)) return fail("keypose");
  }
  sqlite3_stmt* pt = w.Prepare("INSERT INTO points VALUES (?, ?, ?, ?)");
  const std::size_t d = c.dims.size();
  for (std::size_t i = 0; i < c.point_keypose.size(); ++i) {
    sqlite3_bind_int64(pt, 1, static_cast<sqlite3_int64>(i));
    sqlite3_bind_int(pt, 2, c.point_keypose[i]);
    sqlite3_bind_int(pt, 3, c.point_view[i]);
    BindBlob(pt, 4, Blob(&c.features[i * d], d));
    if (!w.Done(pt)) return fail("point");
  }
  for (sqlite3_stmt* st : {meta, dims, mo, kp, pt}) sqlite3_finalize(st);
  if (!w.Exec("COMMIT")) return fail("commit");

  std::string hash_error;
  *hash = ComputeBundleContentHash(db, &hash_error);
  if (hash->empty()) {
    *error = hash_error;
    return false;
  }
  if (!w.Exec(("INSERT INTO meta VALUES ('content_hash', '" + *hash + "')").c_str()))
    return fail("content_hash");
  return true;
}

bool SyncPath(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  ::close(fd);
  return ok;
}

}  // namespace

const char* BundleTempPathInProgress() { return g_temp_path; }

bool WriteBundle(const std::string& path, const BundleContents& contents,
                 std::string* content_hash, std::string* error) {
  const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
  std::snprintf(g_temp_path, sizeof g_temp_path, "%s", tmp.c_str());
  std::remove(tmp.c_str());
  auto fail = [&](const std::string& what) {
    *error = tmp + ": " + what;
    std::remove(tmp.c_str());
    g_temp_path[0] = '\0';
    return false;
  };
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(tmp.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) !=
      SQLITE_OK) {
    const std::string msg = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    return fail("cannot create: " + msg);
  }
  std::string fill_error;
  const bool filled = FillDatabase(db, contents, content_hash, &fill_error);
  if (sqlite3_close(db) != SQLITE_OK && filled) return fail("cannot close");
  if (!filled) return fail(fill_error);
  if (!SyncPath(tmp)) return fail("cannot sync to disk");
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    return fail(std::string("cannot rename to ") + path + ": " + std::strerror(errno));
  g_temp_path[0] = '\0';
  // Make the rename itself durable.
  const std::filesystem::path dir = std::filesystem::absolute(path).parent_path();
  SyncPath(dir.string());
  return true;
}

}  // namespace sketchmo::builder
