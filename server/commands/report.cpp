// smart-trocar report --session ID --format json|csv|html|pdf --out FILE [--db FILE]: one session's report
// read straight from the service's database, as GET /api/v1/sessions/{id}/report?format= answers it.
//
// The database is opened read-only by SQLite itself (a "file:...?mode=ro" URI), so the command cannot
// modify it even by mistake, and it may run beside a serving `smart-trocar serve` (WAL readers do not
// block the writer). A database of another schema version is refused rather than migrated. The output is
// written to a temporary file beside FILE and renamed over it, so FILE is either the old file or the
// whole new report, never a part.
#include <sqlite3.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "server/cli/args.h"
#include "server/cli/registry.h"
#include "server/report/report_format.h"
#include "server/store/sqlite_db.h"

namespace {

namespace fs = std::filesystem;
using namespace st::server;

// A read-only SQLite URI for a file path (RFC 3986 escapes for the characters URIs reserve).
std::string ReadOnlyUri(const fs::path& file) {
  std::string uri = "file:";
  for (unsigned char c : fs::absolute(file).string()) {
    if (c == '%' || c == '?' || c == '#' || c < 0x20 || c == 0x7f) {
      char buf[4];
      std::snprintf(buf, sizeof buf, "%%%02X", c);
      uri += buf;
    } else {
      uri += static_cast<char>(c);
    }
  }
  return uri + "?mode=ro";
}

// URI file names are off in SQLite's default build; they must be turned on before its first use.
void EnableSqliteUris() {
  sqlite3_shutdown();
  if (sqlite3_config(SQLITE_CONFIG_URI, 1) != SQLITE_OK) throw std::runtime_error("sqlite: cannot enable URI file names");
  sqlite3_initialize();
}

void CheckSchema(const std::string& uri, const std::string& db_file) {
  store::Db db(uri, /*read_only=*/true);
  auto& s = db.prepare("PRAGMA user_version");
  s.bind();
  const int version = s.step() ? static_cast<int>(s.integer(0)) : 0;
  s.run();
  const int latest = store::LatestSchemaVersion();
  if (version == 0) throw std::invalid_argument(db_file + ": not a smart-trocar database (schema version 0)");
  if (version != latest)
    throw std::invalid_argument(db_file + ": schema version " + std::to_string(version) + ", this build reads " +
                                std::to_string(latest) + (version < latest ? "; start `smart-trocar serve --db` on it once to migrate it"
                                                                           : "; use a newer smart-trocar"));
}

void WriteAtomically(const fs::path& out, const std::string& bytes) {
  const fs::path dir = out.has_parent_path() ? out.parent_path() : fs::path(".");
  if (!fs::is_directory(dir)) throw std::invalid_argument(out.string() + ": folder '" + dir.string() + "' does not exist");
  if (fs::is_directory(out)) throw std::invalid_argument(out.string() + ": is a folder");
  std::string tmp_name = out.filename().string();
  tmp_name.insert(tmp_name.begin(), '.');
  tmp_name += ".tmp-";
  tmp_name += std::to_string(::getpid());
  const fs::path tmp = dir / tmp_name;
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw std::invalid_argument(out.string() + ": cannot write in '" + dir.string() + "': " + std::strerror(errno));
  const bool written = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size() && std::fflush(f) == 0 &&
                       ::fsync(::fileno(f)) == 0;
  const int write_errno = errno;
  if (std::fclose(f) != 0 || !written) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw std::runtime_error(out.string() + ": write failed: " + std::strerror(write_errno));
  }
  std::error_code ec;
  fs::rename(tmp, out, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw std::runtime_error(out.string() + ": cannot replace: " + ec.message());
  }
}

int Report(const std::vector<std::string>& argv) {
  st::cli::Args args("smart-trocar report --session ID --format json|csv|html|pdf --out FILE [--db FILE]",
                     "Writes one session's report from the service database, read-only (layouts: server/report/).");
  args.option("session", "ID", "session id", std::nullopt, /*required=*/true)
      .option("format", "F", "json, csv, html or pdf", std::nullopt, /*required=*/true)
      .option("out", "FILE", "where to write the report (replaced atomically)", std::nullopt, /*required=*/true)
      .option("db", "FILE", "the service's SQLite database", "smart-trocar.db");
  args.parse(argv);
  const long long id = args.get_int("session");
  if (id < 1) throw st::cli::UsageError("--session must be a positive session id, got " + std::to_string(id));
  const auto format = report::ParseFormat(args.get("format"));
  if (!format) throw st::cli::UsageError("--format must be json, csv, html or pdf, got '" + args.get("format") + "'");
  const fs::path out = args.get("out");
  const std::string db_file = args.get("db");
  if (!fs::is_regular_file(db_file)) throw std::invalid_argument(db_file + ": no such database file");

  EnableSqliteUris();
  const std::string uri = ReadOnlyUri(db_file);
  CheckSchema(uri, db_file);
  const auto gathered = [&] {
    const auto store = store::OpenSqliteStore(uri);
    return report::GatherSessionReport(*store, id, report::NeedsOf(*format));
  }();
  if (!gathered) throw std::invalid_argument(db_file + ": no session " + std::to_string(id));
  const std::string bytes = report::RenderReport(*gathered, *format);
  WriteAtomically(out, bytes);
  std::cerr << "wrote " << out.string() << " (" << report::FormatName(*format) << ", " << bytes.size() << " bytes, session "
            << id << ")\n";
  return 0;
}

const st::cli::RegisterCommand kReport("", "report", "one session's report (json, csv, html, pdf) from the database, read-only",
                                       Report);

}  // namespace
