#include "server/store/sqlite_db.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "server/embedded.h"

namespace st::server::store {

namespace {

[[noreturn]] void fail(sqlite3* db, int rc, const std::string& what) {
  throw StoreError("sqlite: " + what + ": " + (db ? sqlite3_errmsg(db) : sqlite3_errstr(rc)),
                   db ? sqlite3_extended_errcode(db) : rc);
}

struct Migration {
  int version;
  std::string name;
  std::string_view sql;
};

std::vector<Migration> EmbeddedMigrations() {
  std::vector<Migration> out;
  std::size_t n = 0;
  const EmbeddedFile* files = embedded_files(&n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::string path = files[i].path;
    if (path.size() < 9 || path.substr(path.size() - 4) != ".sql" || path[4] != '_') continue;
    int version = 0;
    for (int k = 0; k < 4; ++k) {
      if (path[k] < '0' || path[k] > '9') throw std::logic_error("migration name must start NNNN_: " + path);
      version = version * 10 + (path[k] - '0');
    }
    out.push_back({version, path, std::string_view(files[i].data, files[i].size)});
  }
  // embedded_files() is sorted by path, hence by version; equal numbers would be a build mistake.
  for (std::size_t i = 1; i < out.size(); ++i)
    if (out[i].version <= out[i - 1].version) throw std::logic_error("duplicate migration number: " + out[i].name);
  return out;
}

// SQLite reads a file shorter than its header's page count as far as it goes and fails only when a
// query reaches a missing page, long after the service said it was up. Refuse such a file at open.
// Header (sqlite.org/fileformat.html): magic at 0, page size at 16 (BE16, 1 = 65536), file change counter
// at 24, database size in pages at 28 (valid when "version-valid-for" at 92 equals the counter).
void CheckFileHeader(const std::string& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec || size == 0) return;  // absent or new: SQLite creates it
  if (size < 100)
    throw StoreError("sqlite: '" + path + "' is not a SQLite database (" + std::to_string(size) +
                         " bytes, shorter than a database header); restore it from a backup",
                     SQLITE_NOTADB);
  unsigned char h[100];
  std::FILE* f = std::fopen(path.c_str(), "rb");
  const bool read = f && std::fread(h, 1, sizeof h, f) == sizeof h;
  if (f) std::fclose(f);
  if (!read) return;  // unreadable: SQLite's own open reports why
  if (std::memcmp(h, "SQLite format 3", 16) != 0)
    throw StoreError("sqlite: '" + path + "' is not a SQLite database (wrong header)", SQLITE_NOTADB);
  auto be32 = [&h](int at) {
    return (std::uint32_t{h[at]} << 24) | (std::uint32_t{h[at + 1]} << 16) | (std::uint32_t{h[at + 2]} << 8) | h[at + 3];
  };
  const std::uint32_t page_size = h[16] == 0 && h[17] == 1 ? 65536u : (std::uint32_t{h[16]} << 8) | h[17];
  const std::uint32_t pages = be32(28);
  if (be32(92) != be32(24) || pages == 0) return;  // size field not maintained (very old writers)
  // A crash during a checkpoint may leave the header ahead of the file's length, with the WAL that
  // completes it beside: SQLite's recovery owns that case.
  const auto wal = std::filesystem::file_size(path + "-wal", ec);
  if (!ec && wal > 0) return;
  const std::uintmax_t expected = std::uintmax_t{pages} * page_size;
  if (size < expected)
    throw StoreError("sqlite: database '" + path + "' is truncated: " + std::to_string(size) + " bytes, its header says " +
                         std::to_string(pages) + " pages of " + std::to_string(page_size) + " (" +
                         std::to_string(expected) + " bytes); refusing to open it, restore it from a backup",
                     SQLITE_CORRUPT);
}

}  // namespace

bool Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  // Reset so that the statement does not hold a read lock after an error.
  const int code = sqlite3_extended_errcode(db_);
  const std::string msg = sqlite3_errmsg(db_);
  sqlite3_reset(stmt_);
  throw StoreError("sqlite: " + msg, code);
}

void Statement::check(int rc, const char* what) const {
  if (rc != SQLITE_OK) fail(db_, rc, what);
}

void Statement::bind_one(int i, double v) {
  if (std::isnan(v)) check(sqlite3_bind_null(stmt_, i), "bind");
  else check(sqlite3_bind_double(stmt_, i, v), "bind");
}

double Statement::real_or_nan(int col) const {
  return is_null(col) ? std::nan("") : sqlite3_column_double(stmt_, col);
}

std::string Statement::text(int col) const {
  const auto* p = sqlite3_column_text(stmt_, col);
  if (!p) return {};
  return std::string(reinterpret_cast<const char*>(p), static_cast<std::size_t>(sqlite3_column_bytes(stmt_, col)));
}

std::optional<std::string> Statement::optional_text(int col) const {
  if (is_null(col)) return std::nullopt;
  return text(col);
}

std::optional<std::int64_t> Statement::optional_integer(int col) const {
  if (is_null(col)) return std::nullopt;
  return integer(col);
}

Db::Db(const std::string& path, bool read_only) {
  if (path != ":memory:") CheckFileHeader(path);
  const int flags = (read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE) |
                    SQLITE_OPEN_NOMUTEX;
  const int rc = sqlite3_open_v2(path.c_str(), &db_, flags, nullptr);
  if (rc != SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
    sqlite3_close(db_);
    db_ = nullptr;
    throw StoreError("sqlite: cannot open '" + path + "': " + msg, rc);
  }
  sqlite3_extended_result_codes(db_, 1);
  sqlite3_busy_timeout(db_, 5000);
  exec("PRAGMA foreign_keys = ON");
  if (path != ":memory:") {
    if (!read_only) exec("PRAGMA journal_mode = WAL");
    exec("PRAGMA synchronous = FULL");
  }
}

Db::~Db() {
  cache_.clear();  // statements before the connection
  sqlite3_close(db_);
}

Statement& Db::prepare(const std::string& sql) {
  auto it = cache_.find(sql);
  if (it != cache_.end()) return *it->second;
  sqlite3_stmt* stmt = nullptr;
  const int rc = sqlite3_prepare_v3(db_, sql.c_str(), static_cast<int>(sql.size()), SQLITE_PREPARE_PERSISTENT,
                                    &stmt, nullptr);
  if (rc != SQLITE_OK) fail(db_, rc, "prepare '" + sql + "'");
  auto [pos, _] = cache_.emplace(sql, std::make_unique<Statement>(stmt, db_));
  return *pos->second;
}

void Db::exec(const std::string& sql) {
  char* err = nullptr;
  const int rc = sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err);
  if (rc != SQLITE_OK) {
    const std::string msg = err ? err : sqlite3_errstr(rc);
    sqlite3_free(err);
    throw StoreError("sqlite: " + msg, sqlite3_extended_errcode(db_));
  }
}

int LatestSchemaVersion() {
  const auto migrations = EmbeddedMigrations();
  return migrations.empty() ? 0 : migrations.back().version;
}

int ApplyMigrations(Db& db) {
  Statement& version_stmt = db.prepare("PRAGMA user_version");
  version_stmt.bind();
  int version = version_stmt.step() ? static_cast<int>(version_stmt.integer(0)) : 0;
  version_stmt.run();
  const int latest = LatestSchemaVersion();
  if (version > latest)
    throw std::runtime_error("database schema version " + std::to_string(version) +
                             " is newer than this build's " + std::to_string(latest));
  for (const Migration& m : EmbeddedMigrations()) {
    if (m.version <= version) continue;
    db.exec("BEGIN IMMEDIATE");
    try {
      db.exec(std::string(m.sql));
      db.exec("PRAGMA user_version = " + std::to_string(m.version));
      db.exec("COMMIT");
    } catch (const StoreError& e) {
      db.exec("ROLLBACK");
      throw StoreError("migration " + m.name + " failed: " + e.what(), e.code());
    }
    version = m.version;
  }
  return version;
}

}  // namespace st::server::store
