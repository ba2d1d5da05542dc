// graspd/client/sqlite.h: a thin RAII wrapper over the SQLite C API (connection, statement,
// transaction) that turns every error into a SqliteError naming the SQL that failed.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

struct sqlite3;
struct sqlite3_stmt;

namespace graspd::client {

class SqliteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class SqliteOpenMode {
  kReadOnly,  // never writes the file (works on read-only files)
  // kReadOnly taking no locks and no -shm: for a read-only WAL database in a folder where the
  // -shm cannot be created. Only safe while nothing writes the file (no -wal file exists).
  kReadOnlyImmutable,
  kReadWrite,  // the file must exist
  kCreate,     // read-write, created if missing
};

class SqliteDatabase {
 public:
  // How long a statement waits for another connection's lock before it fails (ms); set on
  // every connection as it opens.
  static constexpr int kBusyTimeout_ms = 10000;

  // @throws SqliteError if the file cannot be opened (or, unless kCreate, does not exist).
  SqliteDatabase(const std::string& path, SqliteOpenMode mode);
  SqliteDatabase(const std::string& path, bool create)
      : SqliteDatabase(path, create ? SqliteOpenMode::kCreate : SqliteOpenMode::kReadWrite) {}
  ~SqliteDatabase();
  SqliteDatabase(const SqliteDatabase&) = delete;
  SqliteDatabase& operator=(const SqliteDatabase&) = delete;

  // Runs one or more statements without results. @throws SqliteError.
  void Execute(std::string_view sql);
  int64_t changes() const;
  int extended_error_code() const;
  sqlite3* handle() const { return db_; }
  const std::string& path() const { return path_; }

 private:
  sqlite3* db_ = nullptr;
  std::string path_;
};

class SqliteStatement {
 public:
  // @throws SqliteError if `sql` does not compile.
  SqliteStatement(SqliteDatabase& db, std::string_view sql);
  ~SqliteStatement();
  SqliteStatement(const SqliteStatement&) = delete;
  SqliteStatement& operator=(const SqliteStatement&) = delete;

  // Parameters count from 1, as in SQLite. Bind(i, std::nullopt) binds NULL.
  SqliteStatement& Bind(int index, int64_t value);
  SqliteStatement& Bind(int index, double value);
  SqliteStatement& Bind(int index, std::string_view text);
  SqliteStatement& Bind(int index, const std::optional<std::string>& text);
  // True while a row is available. @throws SqliteError.
  bool Step();
  // Step() expecting no rows (INSERT, UPDATE, ...). @throws SqliteError.
  void Run();
  void Reset();

  // Columns count from 0.
  bool IsNull(int column) const;
  int64_t Int(int column) const;
  double Double(int column) const;
  std::string Text(int column) const;

 private:
  void Check(int code, std::string_view what) const;
  SqliteDatabase& db_;
  sqlite3_stmt* statement_ = nullptr;
  std::string sql_;
};

// BEGIN IMMEDIATE (the write lock at once, so two writers never deadlock upgrading a read lock);
// rolls back unless Commit() was called.
class SqliteTransaction {
 public:
  explicit SqliteTransaction(SqliteDatabase& db);
  ~SqliteTransaction();
  SqliteTransaction(const SqliteTransaction&) = delete;
  SqliteTransaction& operator=(const SqliteTransaction&) = delete;
  void Commit();

 private:
  SqliteDatabase& db_;
  bool open_ = true;
};

}  // namespace graspd::client
