#pragma once
// A thin RAII layer over SQLite's C API: a connection, prepared statements
// with positional binding, and transactions that roll back unless
// committed. Every error becomes a StorageFailure that names the file,
// what was being done, and SQLite's own message. Values only ever reach
// SQL through bind(): there is no way to splice them into the text.
//
// Public so that tests and tools can build files by hand (an old schema, an
// injected fault); the World Model itself is the normal way in.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

namespace fv::sql {

class Connection {
 public:
  enum class Access { ReadWrite, ReadOnly };
  /// Opens (ReadWrite also creates) `path`; ":memory:" is a private
  /// in-memory database. StorageFailure when it cannot be opened.
  Connection(const std::string& path, Access access);
  ~Connection();
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  /// Runs SQL text that carries no values (DDL, PRAGMA, BEGIN ...).
  void exec(const std::string& sql, const std::string& doing);
  /// Throws the StorageFailure for SQLite result code `rc`.
  [[noreturn]] void fail(int rc, const std::string& doing) const;
  std::int64_t lastInsertId() const;
  /// True outside any transaction (SQLite's autocommit mode).
  bool autocommit() const;
  sqlite3* handle() const { return db_; }
  const std::string& path() const { return path_; }

 private:
  sqlite3* db_ = nullptr;
  std::string path_;
};

class Statement {
 public:
  Statement(Connection& connection, const char* sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  /// Binds the parameters ?1, ?2, ... in order.
  template <class... Values>
  Statement& bindAll(const Values&... values) {
    int index = 0;
    (bind(++index, values), ...);
    return *this;
  }
  Statement& bind(int index, std::int64_t value);
  Statement& bind(int index, int value) { return bind(index, std::int64_t{value}); }
  Statement& bind(int index, double value);
  Statement& bind(int index, const std::string& value);
  Statement& bind(int index, std::nullopt_t);
  Statement& bind(int index, const std::vector<unsigned char>& blob);
  template <class T>
  Statement& bind(int index, const std::optional<T>& value) {
    return value ? bind(index, *value) : bind(index, std::nullopt);
  }

  /// Next row: true while there is one, false when done.
  bool step();
  /// Runs a statement that returns no rows.
  void run();

  bool isNull(int column) const;
  std::int64_t int64(int column) const;
  int integer(int column) const { return static_cast<int>(int64(column)); }
  double real(int column) const;
  std::string text(int column) const;  ///< empty for NULL
  bool isBlob(int column) const;
  std::vector<unsigned char> blob(int column) const;  ///< empty for NULL
  std::optional<std::int64_t> optionalInt64(int column) const;
  std::optional<double> optionalReal(int column) const;

 private:
  void check(int rc, const char* doing) const;
  Connection& connection_;
  sqlite3_stmt* stmt_ = nullptr;
};

/// BEGIN IMMEDIATE (write) or BEGIN (read) ... COMMIT; the destructor rolls
/// back a transaction that was not committed, so an exception anywhere in
/// an operation leaves the file as it was.
class Transaction {
 public:
  enum class Kind { Read, Write };
  Transaction(Connection& connection, Kind kind);
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void commit();

 private:
  Connection& connection_;
  bool open_ = true;
};

}  // namespace fv::sql
