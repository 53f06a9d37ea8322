// A thin RAII layer over one SQLite connection: prepared statements only (cached per connection), typed
// binds and column reads, and the pragmas of DESIGN.md ("Storage": WAL, foreign_keys=ON,
// synchronous=FULL). Values are always bound, never spliced into SQL text.
// Thread-safety: a Db and its statements belong to one thread at a time; the store hands connections
// out so that no two threads share one.
#pragma once
#include <sqlite3.h>

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace st::server::store {

// A failure of SQLite itself (I/O error, corruption, full disk), as opposed to a rejected request.
class StoreError : public std::runtime_error {
 public:
  StoreError(const std::string& what, int code) : std::runtime_error(what), code_(code) {}
  int code() const { return code_; }  // the SQLite extended result code
  bool is_constraint() const { return (code_ & 0xff) == SQLITE_CONSTRAINT; }

 private:
  int code_;
};

class Statement {
 public:
  explicit Statement(sqlite3_stmt* stmt, sqlite3* db) : stmt_(stmt), db_(db) {}
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  ~Statement() { sqlite3_finalize(stmt_); }

  // Resets and binds all parameters, in order. Optional values bind NULL when empty; NaN binds NULL.
  template <class... T>
  Statement& bind(const T&... values) {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
    int i = 1;
    (bind_one(i++, values), ...);
    return *this;
  }
  // Steps once: true while a row is available.
  bool step();
  // Runs to completion (for statements without rows).
  void run() {
    while (step()) {
    }
  }

  bool is_null(int col) const { return sqlite3_column_type(stmt_, col) == SQLITE_NULL; }
  std::int64_t integer(int col) const { return sqlite3_column_int64(stmt_, col); }
  double real(int col) const { return sqlite3_column_double(stmt_, col); }
  double real_or_nan(int col) const;
  std::string text(int col) const;
  std::optional<std::string> optional_text(int col) const;
  std::optional<std::int64_t> optional_integer(int col) const;

 private:
  void check(int rc, const char* what) const;
  void bind_one(int i, std::int64_t v) { check(sqlite3_bind_int64(stmt_, i, v), "bind"); }
  void bind_one(int i, int v) { check(sqlite3_bind_int64(stmt_, i, v), "bind"); }
  void bind_one(int i, double v);
  void bind_one(int i, std::string_view v) {
    check(sqlite3_bind_text(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT), "bind");
  }
  void bind_one(int i, const std::string& v) { bind_one(i, std::string_view(v)); }
  void bind_one(int i, const char* v) { bind_one(i, std::string_view(v)); }
  void bind_one(int i, std::nullptr_t) { check(sqlite3_bind_null(stmt_, i), "bind"); }
  template <class T>
  void bind_one(int i, const std::optional<T>& v) {
    if (v) bind_one(i, *v);
    else bind_one(i, nullptr);
  }
  sqlite3_stmt* stmt_;
  sqlite3* db_;
};

class Db {
 public:
  // Opens (creating when absent) a database. path ":memory:" gives a private in-memory database.
  // Durable connections get WAL and synchronous=FULL; every connection foreign_keys=ON.
  explicit Db(const std::string& path, bool read_only = false);
  Db(const Db&) = delete;
  Db& operator=(const Db&) = delete;
  ~Db();

  // The cached prepared statement for this SQL text (compiled once per connection).
  Statement& prepare(const std::string& sql);
  // Runs SQL without parameters (pragmas, migrations, transaction control).
  void exec(const std::string& sql);
  std::int64_t last_insert_rowid() const { return sqlite3_last_insert_rowid(db_); }
  int changes() const { return sqlite3_changes(db_); }
  sqlite3* handle() { return db_; }

 private:
  sqlite3* db_ = nullptr;
  std::map<std::string, std::unique_ptr<Statement>> cache_;
};

// Applies every embedded schema/NNNN_*.sql migration newer than PRAGMA user_version, each in its own
// transaction that also sets user_version = NNNN. Returns the resulting version.
// Throws StoreError when a migration fails (the transaction is rolled back, the version unchanged) and
// std::runtime_error when the database is newer than this binary.
int ApplyMigrations(Db& db);

// The version the embedded migrations bring a database to.
int LatestSchemaVersion();

}  // namespace st::server::store
