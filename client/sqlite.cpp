#include "client/sqlite.h"

#include <sqlite3.h>

#include "server/common/strings.h"

namespace graspd::client {

namespace {

// "file:PATH?immutable=1", PATH with the characters a URI gives a meaning escaped.
std::string ImmutableUri(const std::string& path) {
  std::string uri = "file:";
  for (char c : path) {
    if (c == '%') {
      uri += "%25";
    } else if (c == '?') {
      uri += "%3f";
    } else if (c == '#') {
      uri += "%23";
    } else {
      uri += c;
    }
  }
  return uri + "?immutable=1";
}

}  // namespace

SqliteDatabase::SqliteDatabase(const std::string& path, SqliteOpenMode mode) : path_(path) {
  const bool read_only =
      mode == SqliteOpenMode::kReadOnly || mode == SqliteOpenMode::kReadOnlyImmutable;
  int flags = read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE;
  if (mode == SqliteOpenMode::kCreate) flags |= SQLITE_OPEN_CREATE;
  std::string name = path;
  if (mode == SqliteOpenMode::kReadOnlyImmutable) {
    flags |= SQLITE_OPEN_URI;
    name = ImmutableUri(path);
  }
  int code = sqlite3_open_v2(name.c_str(), &db_, flags, nullptr);
  if (code != SQLITE_OK) {
    std::string message = db_ ? sqlite3_errmsg(db_) : sqlite3_errstr(code);
    sqlite3_close(db_);
    db_ = nullptr;
    throw SqliteError(Cat("cannot open database '", path, "': ", message));
  }
  sqlite3_extended_result_codes(db_, 1);
  // Several processes share a results database (a campaign writing, an export or a progress
  // watcher reading): a statement that meets another's lock waits for it instead of failing
  // with "database is locked", from the very first statement (switching to WAL included).
  sqlite3_busy_timeout(db_, kBusyTimeout_ms);
}

SqliteDatabase::~SqliteDatabase() {
  sqlite3_close(db_);
}

void SqliteDatabase::Execute(std::string_view sql) {
  std::string text(sql);
  char* error = nullptr;
  if (sqlite3_exec(db_, text.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
    std::string message = error ? error : "unknown error";
    sqlite3_free(error);
    throw SqliteError(Cat(path_, ": ", message, " (in: ", text.substr(0, 120), ")"));
  }
}

int64_t SqliteDatabase::changes() const {
  return sqlite3_changes(db_);
}

int SqliteDatabase::extended_error_code() const {
  return sqlite3_extended_errcode(db_);
}

SqliteStatement::SqliteStatement(SqliteDatabase& db, std::string_view sql) : db_(db), sql_(sql) {
  Check(sqlite3_prepare_v2(db_.handle(), sql_.c_str(), static_cast<int>(sql_.size()), &statement_,
                           nullptr),
        "prepare");
}

SqliteStatement::~SqliteStatement() {
  sqlite3_finalize(statement_);
}

void SqliteStatement::Check(int code, std::string_view what) const {
  if (code == SQLITE_OK || code == SQLITE_ROW || code == SQLITE_DONE) return;
  throw SqliteError(Cat(db_.path(), ": ", what, " failed: ", sqlite3_errmsg(db_.handle()),
                        " (in: ", sql_.substr(0, 120), ")"));
}

SqliteStatement& SqliteStatement::Bind(int index, int64_t value) {
  Check(sqlite3_bind_int64(statement_, index, value), "bind");
  return *this;
}

SqliteStatement& SqliteStatement::Bind(int index, double value) {
  Check(sqlite3_bind_double(statement_, index, value), "bind");
  return *this;
}

SqliteStatement& SqliteStatement::Bind(int index, std::string_view text) {
  Check(sqlite3_bind_text(statement_, index, text.data(), static_cast<int>(text.size()),
                          SQLITE_TRANSIENT),
        "bind");
  return *this;
}

SqliteStatement& SqliteStatement::Bind(int index, const std::optional<std::string>& text) {
  if (!text) {
    Check(sqlite3_bind_null(statement_, index), "bind");
    return *this;
  }
  return Bind(index, std::string_view(*text));
}

bool SqliteStatement::Step() {
  int code = sqlite3_step(statement_);
  Check(code, "step");
  return code == SQLITE_ROW;
}

void SqliteStatement::Run() {
  while (Step()) {
  }
  Reset();
}

void SqliteStatement::Reset() {
  sqlite3_reset(statement_);
  sqlite3_clear_bindings(statement_);
}

bool SqliteStatement::IsNull(int column) const {
  return sqlite3_column_type(statement_, column) == SQLITE_NULL;
}

int64_t SqliteStatement::Int(int column) const {
  return sqlite3_column_int64(statement_, column);
}

double SqliteStatement::Double(int column) const {
  return sqlite3_column_double(statement_, column);
}

std::string SqliteStatement::Text(int column) const {
  const unsigned char* text = sqlite3_column_text(statement_, column);
  if (!text) return {};
  return std::string(reinterpret_cast<const char*>(text),
                     static_cast<std::size_t>(sqlite3_column_bytes(statement_, column)));
}

SqliteTransaction::SqliteTransaction(SqliteDatabase& db) : db_(db) {
  db_.Execute("BEGIN IMMEDIATE");
}

SqliteTransaction::~SqliteTransaction() {
  if (!open_) return;
  try {
    db_.Execute("ROLLBACK");
  } catch (const SqliteError&) {
    // Nothing more to do: SQLite already rolled back if the connection is unusable.
  }
}

void SqliteTransaction::Commit() {
  db_.Execute("COMMIT");
  open_ = false;
}

}  // namespace graspd::client
