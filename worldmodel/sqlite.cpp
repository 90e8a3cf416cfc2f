#include "worldmodel/sqlite.hpp"

#include <sqlite3.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "worldmodel/storage_failure.hpp"

namespace fv::sql {
namespace {

// SQLite's message alone ("database or disk is full") does not tell an
// operator what to do; these add the likely cause.
std::string hintFor(int rc) {
  switch (rc & 0xff) {
    case SQLITE_FULL: return "; the disk or the file's size limit is full";
    case SQLITE_BUSY:
    case SQLITE_LOCKED: return "; another connection held the lock past the busy timeout";
    case SQLITE_NOTADB: return "; the file is not a SQLite database (or is encrypted or corrupt)";
    case SQLITE_CORRUPT: return "; the database file is corrupt";
    case SQLITE_READONLY: return "; the file or its folder is not writable, or it was opened read-only";
    case SQLITE_CANTOPEN: return "; check that the folder exists and is writable";
    default: return "";
  }
}

/// Why `path` cannot be written, as the operating system sees it ("" when
/// it can, or when the file and its folder do not exist): SQLite says only
/// "unable to open database file" when a WAL file cannot make its -shm.
std::string notWritableBecause(const std::string& path) {
  std::error_code ignored;
  std::filesystem::path at(path);
  if (!std::filesystem::exists(at, ignored)) at = at.parent_path().empty() ? "." : at.parent_path();
  struct statvfs fs {};
  if (::statvfs(at.c_str(), &fs) == 0 && (fs.f_flag & ST_RDONLY)) return "; the file system holding it is mounted read-only";
  if (::access(at.c_str(), W_OK) != 0 && errno != ENOENT)
    return "; " + at.string() + " is not writable: " + std::strerror(errno);
  return "";
}

/// The OS's reason first, when the failure is one of writing or opening.
std::string causeOf(int rc, const std::string& path) {
  const int primary = rc & 0xff;
  if (path != ":memory:" && (primary == SQLITE_CANTOPEN || primary == SQLITE_READONLY || primary == SQLITE_IOERR)) {
    const std::string os = notWritableBecause(path);
    if (!os.empty()) return os;
  }
  return hintFor(rc);
}

}  // namespace

Connection::Connection(const std::string& path, Access access) : path_(path) {
  const int flags = access == Access::ReadOnly ? SQLITE_OPEN_READONLY
                                               : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
  const int rc = sqlite3_open_v2(path.c_str(), &db_, flags | SQLITE_OPEN_NOMUTEX, nullptr);
  if (rc != SQLITE_OK) {
    const std::string message = db_ ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
    sqlite3_close(db_);
    db_ = nullptr;
    throw StorageFailure("cannot open world model '" + path + "': " + message + causeOf(rc, path));
  }
  sqlite3_extended_result_codes(db_, 1);
}

Connection::~Connection() { sqlite3_close_v2(db_); }

void Connection::exec(const std::string& sql, const std::string& doing) {
  const int rc = sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, nullptr);
  if (rc != SQLITE_OK) fail(rc, doing);
}

void Connection::fail(int rc, const std::string& doing) const {
  // The connection's message is the detailed one when it belongs to this rc.
  const bool own = sqlite3_extended_errcode(db_) == rc;
  const std::string message = own ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
  throw StorageFailure("world model '" + path_ + "': " + doing + " failed: " + message +
                       causeOf(rc, path_));
}

std::int64_t Connection::lastInsertId() const { return sqlite3_last_insert_rowid(db_); }
bool Connection::autocommit() const { return sqlite3_get_autocommit(db_) != 0; }

Statement::Statement(Connection& connection, const char* sql) : connection_(connection) {
  const int rc = sqlite3_prepare_v2(connection.handle(), sql, -1, &stmt_, nullptr);
  if (rc != SQLITE_OK) connection.fail(rc, std::string("preparing \"") + sql + "\"");
}

Statement::~Statement() { sqlite3_finalize(stmt_); }

void Statement::check(int rc, const char* doing) const {
  if (rc != SQLITE_OK) connection_.fail(rc, doing);
}

Statement& Statement::bind(int index, std::int64_t value) {
  check(sqlite3_bind_int64(stmt_, index, value), "binding an integer");
  return *this;
}
Statement& Statement::bind(int index, double value) {
  check(sqlite3_bind_double(stmt_, index, value), "binding a number");
  return *this;
}
Statement& Statement::bind(int index, const std::string& value) {
  check(sqlite3_bind_text(stmt_, index, value.data(), static_cast<int>(value.size()),
                          SQLITE_TRANSIENT),
        "binding a text");
  return *this;
}
Statement& Statement::bind(int index, const std::vector<unsigned char>& blob) {
  check(sqlite3_bind_blob(stmt_, index, blob.data(), static_cast<int>(blob.size()), SQLITE_TRANSIENT),
        "binding a blob");
  return *this;
}
Statement& Statement::bind(int index, std::nullopt_t) {
  check(sqlite3_bind_null(stmt_, index), "binding NULL");
  return *this;
}

bool Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  connection_.fail(rc, std::string("running \"") + sqlite3_sql(stmt_) + "\"");
}

void Statement::run() {
  while (step()) {
  }
}

bool Statement::isNull(int column) const {
  return sqlite3_column_type(stmt_, column) == SQLITE_NULL;
}
std::int64_t Statement::int64(int column) const { return sqlite3_column_int64(stmt_, column); }
double Statement::real(int column) const { return sqlite3_column_double(stmt_, column); }
std::string Statement::text(int column) const {
  const auto* bytes = sqlite3_column_text(stmt_, column);
  const int size = sqlite3_column_bytes(stmt_, column);
  return bytes ? std::string(reinterpret_cast<const char*>(bytes), size) : std::string();
}
bool Statement::isBlob(int column) const { return sqlite3_column_type(stmt_, column) == SQLITE_BLOB; }
std::vector<unsigned char> Statement::blob(int column) const {
  const auto* bytes = static_cast<const unsigned char*>(sqlite3_column_blob(stmt_, column));
  const int size = sqlite3_column_bytes(stmt_, column);
  return bytes ? std::vector<unsigned char>(bytes, bytes + size) : std::vector<unsigned char>();
}
std::optional<std::int64_t> Statement::optionalInt64(int column) const {
  if (isNull(column)) return std::nullopt;
  return int64(column);
}
std::optional<double> Statement::optionalReal(int column) const {
  if (isNull(column)) return std::nullopt;
  return real(column);
}

Transaction::Transaction(Connection& connection, Kind kind) : connection_(connection) {
  // IMMEDIATE takes the write lock up front: a deferred transaction that
  // reads and then writes can hit SQLITE_BUSY without the busy handler ever
  // being called (to avoid a deadlock), which would defeat the timeout
  // that lets the Sequencer and a servant share the file.
  connection.exec(kind == Kind::Write ? "BEGIN IMMEDIATE" : "BEGIN", "beginning a transaction");
}

Transaction::~Transaction() {
  // SQLite may already have rolled back on its own (SQLITE_FULL can);
  // a second ROLLBACK would only fail.
  if (open_ && !connection_.autocommit())
    sqlite3_exec(connection_.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
}

void Transaction::commit() {
  connection_.exec("COMMIT", "committing");
  open_ = false;
}

}  // namespace fv::sql
