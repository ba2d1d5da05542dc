#include "client/result_store.h"

#include <sqlite3.h>

#include <filesystem>
#include <set>

#include "client/exit_codes.h"
#include "server/common/strings.h"

namespace graspd::client {
namespace {

using nlohmann::json;

constexpr int kSchemaVersion = 1;

constexpr std::string_view kSchema = R"sql(
CREATE TABLE IF NOT EXISTS meta (
  key TEXT PRIMARY KEY,
  value TEXT NOT NULL
);
CREATE TABLE IF NOT EXISTS campaign (
  id INTEGER PRIMARY KEY CHECK (id = 1),
  name TEXT NOT NULL,
  hash TEXT NOT NULL,
  settings TEXT NOT NULL,
  source_path TEXT,
  created_at TEXT NOT NULL,
  updated_at TEXT NOT NULL
);
CREATE TABLE IF NOT EXISTS work_items (
  key TEXT PRIMARY KEY,
  seq INTEGER NOT NULL,
  object TEXT NOT NULL,
  style TEXT NOT NULL,
  pose_id INTEGER NOT NULL,
  friction REAL NOT NULL,
  spec TEXT NOT NULL,
  status TEXT NOT NULL DEFAULT 'pending' CHECK (status IN ('pending', 'done', 'failed')),
  attempts INTEGER NOT NULL DEFAULT 0,
  error TEXT,
  endpoint TEXT,
  candidates INTEGER,
  held INTEGER,
  plan_note TEXT,
  wall_s REAL,
  finished_at TEXT
);
CREATE INDEX IF NOT EXISTS work_items_by_status ON work_items(status);
CREATE TABLE IF NOT EXISTS results (
  id INTEGER PRIMARY KEY,
  item_key TEXT NOT NULL REFERENCES work_items(key) ON DELETE CASCADE,
  object TEXT NOT NULL,
  style TEXT NOT NULL,
  candidate_index INTEGER NOT NULL,
  friction REAL NOT NULL,
  pose_id INTEGER NOT NULL,
  outcome TEXT NOT NULL,
  reason TEXT,
  score REAL,
  reachable INTEGER,
  metrics TEXT NOT NULL,
  candidate TEXT,
  trajectory TEXT,
  UNIQUE (item_key, style, candidate_index)
);
CREATE INDEX IF NOT EXISTS results_by_object_style ON results(object, style);
)sql";

constexpr std::string_view kNow = "strftime('%Y-%m-%dT%H:%M:%fZ', 'now')";

std::string ShortHash(const std::string& hash) {
  return hash.substr(0, 12);
}

std::string AnotherCampaignMessage(const std::string& db_path, const std::string& name,
                                   const std::string& hash, const CampaignPlan& plan) {
  return Cat("database '", db_path, "' holds campaign '", name, "' (", ShortHash(hash), "); '",
             plan.spec->source_path, "' is campaign '", plan.spec->name, "' (",
             ShortHash(plan.hash),
             "). Use another --db, or --force to replace it (results of work items both "
             "campaigns share are kept)");
}

using FileContents = ResultStore::FileContents;

// What a database file holds, read without writing: no tables (a new or 0-byte file), a
// results database of this schema version, or something else. @throws SqliteError for a
// file that is not SQLite, CommandError(kExitDatabase) for another schema version.
FileContents Inspect(SqliteDatabase& db, std::string* tables) {
  SqliteStatement select(db,
                         "SELECT name FROM sqlite_master WHERE type = 'table' AND name NOT LIKE "
                         "'sqlite_%' ORDER BY name");
  std::set<std::string> names;
  while (select.Step())
    names.insert(select.Text(0));
  for (const std::string& name : names)
    *tables += (tables->empty() ? "" : ", ") + name;
  if (names.empty()) return FileContents::kNoTables;
  for (const char* ours : {"meta", "campaign", "work_items", "results"}) {
    if (!names.count(ours)) return FileContents::kOther;
  }
  SqliteStatement version(db, "SELECT value FROM meta WHERE key = 'schema_version'");
  if (!version.Step()) return FileContents::kOther;
  if (version.Text(0) != std::to_string(kSchemaVersion)) {
    throw DatabaseError(Cat(db.path(), ": results schema version ", version.Text(0),
                            ", this graspctl reads version ", kSchemaVersion));
  }
  return FileContents::kResults;
}

[[noreturn]] void RefuseOtherContents(const std::string& path, const std::string& tables) {
  throw DatabaseError(Cat("'", path, "' is not a graspctl results database (it holds tables ",
                          tables, "); give a results database, or another file for a new one"));
}

bool HasCampaign(SqliteDatabase& db) {
  SqliteStatement select(db, "SELECT 1 FROM campaign WHERE id = 1");
  return select.Step();
}

}  // namespace

std::unique_ptr<ResultStore> ResultStore::Open(const std::string& path) {
  try {
    std::unique_ptr<ResultStore> store(new ResultStore(path, SqliteOpenMode::kCreate));
    store->PrepareForWriting();
    return store;
  } catch (const SqliteError& e) {
    throw DatabaseError(e.what());
  }
}

std::unique_ptr<ResultStore> ResultStore::OpenReadOnly(const std::string& path,
                                                       bool require_campaign) {
  std::error_code error;
  if (!std::filesystem::exists(path, error)) {
    if (!require_campaign) return nullptr;
    throw DatabaseError(Cat("no results database at '", path, "'"));
  }
  try {
    std::string tables;
    FileContents contents = FileContents::kOther;
    std::unique_ptr<ResultStore> store = OpenInspected(path, &contents, &tables);
    if (contents == FileContents::kOther) RefuseOtherContents(path, tables);
    const bool has_campaign = contents == FileContents::kResults && HasCampaign(store->db_);
    if (require_campaign && !has_campaign) {
      throw DatabaseError(
          Cat("'", path, "' holds no graspd campaign (",
              contents == FileContents::kNoTables ? "it is empty" : "no campaign was stored",
              "); run graspctl campaign into it first"));
    }
    if (contents == FileContents::kNoTables) return nullptr;
    return store;
  } catch (const SqliteError& e) {
    throw DatabaseError(e.what());
  }
}

std::unique_ptr<ResultStore> ResultStore::OpenInspected(const std::string& path,
                                                        FileContents* contents,
                                                        std::string* tables) {
  std::error_code ignored;
  const bool had_wal = std::filesystem::exists(path + "-wal", ignored);
  std::unique_ptr<ResultStore> store(new ResultStore(path, SqliteOpenMode::kReadOnly));
  if (!had_wal) store->wal_cleanup_.path = path;
  try {
    *contents = Inspect(store->db_, tables);
    return store;
  } catch (const SqliteError&) {
    const int code = store->db_.extended_error_code() & 0xFF;
    const std::string message = sqlite3_errmsg(store->db_.handle());
    // A WAL database whose folder does not take a -shm file (a read-only share). Without a
    // -wal file no writer has anything the main file lacks, so it can be read as it is.
    if (had_wal || (code != SQLITE_READONLY && code != SQLITE_CANTOPEN)) {
      throw DatabaseError(Cat("'", path, "' is not a usable results database (", message, ")"));
    }
  }
  store.reset(new ResultStore(path, SqliteOpenMode::kReadOnlyImmutable));
  try {
    *contents = Inspect(store->db_, tables);
  } catch (const SqliteError&) {
    throw DatabaseError(Cat("'", path, "' is not a usable results database (",
                            sqlite3_errmsg(store->db_.handle()), ")"));
  }
  return store;
}

ResultStore::ResultStore(const std::string& path, SqliteOpenMode mode) : db_(path, mode) {}

ResultStore::WalCompanionCleanup::~WalCompanionCleanup() {
  std::error_code ignored;
  if (path.empty() || !std::filesystem::exists(path + "-wal", ignored)) return;
  try {
    SqliteDatabase closing(path, SqliteOpenMode::kReadWrite);
    SqliteStatement(closing, "PRAGMA schema_version").Step();  // opens the WAL, to close it
  } catch (const SqliteError&) {
    // A read-only file: the companions stay, as with any read-only SQLite reader.
  }
}

void ResultStore::PrepareForWriting() {
  // Looked at first, before the switch to WAL rewrites the file's header: another program's
  // database must be left exactly as it was.
  std::string tables;
  if (Inspect(db_, &tables) == FileContents::kOther) RefuseOtherContents(db_.path(), tables);
  // WAL: a crash cannot corrupt committed transactions, and exports can read while a campaign
  // writes. synchronous=NORMAL keeps every commit across a process kill (only a power loss may
  // drop the last ones, never corrupt them).
  {
    SqliteStatement journal(db_, "PRAGMA journal_mode=WAL");
    if (!journal.Step() || journal.Text(0) != "wal") {
      throw SqliteError(Cat(db_.path(), ": cannot switch the database to WAL mode"));
    }
  }
  db_.Execute("PRAGMA synchronous=NORMAL; PRAGMA foreign_keys=ON;");  // busy timeout: sqlite.h
  CreateSchema();
}

void ResultStore::CreateSchema() {
  db_.Execute(Cat("BEGIN IMMEDIATE;", kSchema, "COMMIT;"));
  SqliteStatement read(db_, "SELECT value FROM meta WHERE key = 'schema_version'");
  if (read.Step()) {
    int stored = std::stoi(read.Text(0));
    if (stored != kSchemaVersion) {
      throw SqliteError(Cat(db_.path(), ": results schema version ", stored,
                            ", this graspctl reads version ", kSchemaVersion));
    }
  } else {
    SqliteStatement write(db_, "INSERT INTO meta(key, value) VALUES ('schema_version', ?)");
    write.Bind(1, std::string_view(std::to_string(kSchemaVersion))).Run();
  }
}

bool ResultStore::HoldsCampaignOf(const CampaignPlan& plan, bool force) {
  std::lock_guard lock(mutex_);
  try {
    SqliteStatement current(db_, "SELECT name, hash FROM campaign WHERE id = 1");
    if (!current.Step()) return false;
    if (current.Text(1) == plan.hash) return true;
    if (!force) {
      throw DatabaseError(
          AnotherCampaignMessage(db_.path(), current.Text(0), current.Text(1), plan));
    }
    return false;
  } catch (const SqliteError& e) {
    throw DatabaseError(e.what());
  }
}

AdoptOutcome ResultStore::AdoptCampaign(const CampaignPlan& plan, bool force) {
  std::lock_guard lock(mutex_);
  AdoptOutcome outcome;
  try {
    SqliteTransaction transaction(db_);
    SqliteStatement current(db_, "SELECT name, hash FROM campaign WHERE id = 1");
    const std::string settings = plan.settings.dump();
    if (!current.Step()) {
      SqliteStatement insert(
          db_, Cat("INSERT INTO campaign(id, name, hash, settings, source_path, created_at, "
                   "updated_at) VALUES (1, ?, ?, ?, ?, ",
                   kNow, ", ", kNow, ")"));
      insert.Bind(1, std::string_view(plan.spec->name))
          .Bind(2, std::string_view(plan.hash))
          .Bind(3, std::string_view(settings))
          .Bind(4, std::string_view(plan.spec->absolute_source_path))
          .Run();
      outcome.created = true;
      transaction.Commit();
      return outcome;
    }
    const std::string name = current.Text(0);
    const std::string hash = current.Text(1);
    current.Reset();
    if (hash == plan.hash) return outcome;
    if (!force) throw DatabaseError(AnotherCampaignMessage(db_.path(), name, hash, plan));
    db_.Execute(
        "CREATE TEMP TABLE IF NOT EXISTS adopted_keys(key TEXT PRIMARY KEY);"
        "DELETE FROM adopted_keys;");
    SqliteStatement add(db_, "INSERT INTO adopted_keys(key) VALUES (?)");
    for (const WorkItem& item : plan.items)
      add.Bind(1, std::string_view(item.key)).Run();
    db_.Execute("DELETE FROM results WHERE item_key NOT IN (SELECT key FROM adopted_keys)");
    outcome.results_dropped = db_.changes();
    db_.Execute("DELETE FROM work_items WHERE key NOT IN (SELECT key FROM adopted_keys)");
    outcome.items_dropped = db_.changes();
    db_.Execute("DROP TABLE adopted_keys");
    SqliteStatement update(db_, Cat("UPDATE campaign SET name = ?, hash = ?, settings = ?, "
                                    "source_path = ?, updated_at = ",
                                    kNow, " WHERE id = 1"));
    update.Bind(1, std::string_view(plan.spec->name))
        .Bind(2, std::string_view(plan.hash))
        .Bind(3, std::string_view(settings))
        .Bind(4, std::string_view(plan.spec->absolute_source_path))
        .Run();
    outcome.replaced = true;
    transaction.Commit();
    return outcome;
  } catch (const SqliteError& e) {
    throw DatabaseError(e.what());
  }
}

void ResultStore::RegisterItems(const CampaignPlan& plan,
                                const std::vector<const WorkItem*>& items) {
  std::lock_guard lock(mutex_);
  try {
    SqliteTransaction transaction(db_);
    // seq follows the current plan (a --force adoption may have renumbered the work list), and
    // so does the style label (presentation only: a new label: key keeps the item's results).
    SqliteStatement insert(
        db_,
        "INSERT INTO work_items(key, seq, object, style, pose_id, friction, spec) "
        "VALUES (?, ?, ?, ?, ?, ?, ?) "
        "ON CONFLICT(key) DO UPDATE SET seq = excluded.seq, style = excluded.style");
    for (const WorkItem* item : items) {
      insert.Bind(1, std::string_view(item->key))
          .Bind(2, item->seq)
          .Bind(3, std::string_view(plan.ObjectName(*item)))
          .Bind(4, std::string_view(plan.StyleName(*item)))
          .Bind(5, static_cast<int64_t>(plan.poses[item->pose_index].id))
          .Bind(6, item->friction)
          .Bind(7, std::string_view(item->canonical.dump()))
          .Run();
    }
    transaction.Commit();
  } catch (const SqliteError& e) {
    throw DatabaseError(e.what());
  }
}

std::set<std::string> ResultStore::DoneKeys() {
  std::lock_guard lock(mutex_);
  std::set<std::string> keys;
  SqliteStatement select(db_, "SELECT key FROM work_items WHERE status = 'done'");
  while (select.Step())
    keys.insert(select.Text(0));
  return keys;
}

bool ResultStore::RecordDone(const std::string& key, const ItemResult& result) {
  std::lock_guard lock(mutex_);
  try {
    SqliteTransaction transaction(db_);
    SqliteStatement mark(db_,
                         Cat("UPDATE work_items SET status = 'done', attempts = ?, error = NULL, "
                             "endpoint = ?, candidates = ?, held = ?, plan_note = ?, wall_s = ?, "
                             "finished_at = ",
                             kNow, " WHERE key = ? AND status != 'done'"));
    mark.Bind(1, static_cast<int64_t>(result.attempts))
        .Bind(2, std::string_view(result.endpoint))
        .Bind(3, static_cast<int64_t>(result.candidates))
        .Bind(4, static_cast<int64_t>(result.held))
        .Bind(5, std::string_view(result.plan_note))
        .Bind(6, result.wall_s)
        .Bind(7, std::string_view(key))
        .Run();
    if (db_.changes() == 0) {
      SqliteStatement exists(db_, "SELECT status FROM work_items WHERE key = ?");
      exists.Bind(1, std::string_view(key));
      if (!exists.Step()) throw SqliteError(Cat("work item ", key, " is not registered"));
      return false;  // done already: the transaction rolls back, nothing counted twice
    }
    SqliteStatement insert(
        db_,
        "INSERT INTO results(item_key, object, style, candidate_index, friction, pose_id, "
        "outcome, reason, score, reachable, metrics, candidate, trajectory) "
        "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    for (const ResultRow& row : result.rows) {
      insert.Bind(1, std::string_view(key))
          .Bind(2, std::string_view(row.object))
          .Bind(3, std::string_view(row.style))
          .Bind(4, static_cast<int64_t>(row.candidate_index))
          .Bind(5, row.friction)
          .Bind(6, static_cast<int64_t>(row.pose_id))
          .Bind(7, std::string_view(row.outcome))
          .Bind(8, std::string_view(row.reason))
          .Bind(9, row.score)
          .Bind(10, static_cast<int64_t>(row.reachable ? 1 : 0))
          .Bind(11, std::string_view(row.metrics.dump()))
          .Bind(12, std::string_view(row.candidate_json))
          .Bind(13, row.trajectory_json)
          .Run();
    }
    transaction.Commit();
    return true;
  } catch (const SqliteError& e) {
    throw DatabaseError(e.what());
  }
}

void ResultStore::RecordFailure(const std::string& key, int attempts, const std::string& error) {
  std::lock_guard lock(mutex_);
  try {
    SqliteStatement mark(db_, Cat("UPDATE work_items SET status = 'failed', attempts = ?, "
                                  "error = ?, finished_at = ",
                                  kNow, " WHERE key = ? AND status != 'done'"));
    mark.Bind(1, static_cast<int64_t>(attempts))
        .Bind(2, std::string_view(error))
        .Bind(3, std::string_view(key))
        .Run();
  } catch (const SqliteError& e) {
    throw DatabaseError(e.what());
  }
}

MergeOutcome ResultStore::MergeFrom(const std::string& source_path) {
  std::lock_guard lock(mutex_);
  if (!std::filesystem::exists(source_path)) {
    throw DatabaseError(Cat("no results database at '", source_path, "'"));
  }
  constexpr std::string_view kItemColumns =
      "key, seq, object, style, pose_id, friction, spec, status, attempts, error, endpoint, "
      "candidates, held, plan_note, wall_s, finished_at";
  constexpr std::string_view kResultColumns =
      "item_key, object, style, candidate_index, friction, pose_id, outcome, reason, score, "
      "reachable, metrics, candidate, trajectory";
  MergeOutcome outcome;
  try {
    SqliteStatement attach(db_, "ATTACH DATABASE ? AS source");
    attach.Bind(1, std::string_view(source_path)).Run();
    struct Detach {
      SqliteDatabase& db;
      ~Detach() {
        try {
          db.Execute("DETACH DATABASE source");
        } catch (const SqliteError&) {
          // Only fails inside a transaction, which the SqliteTransaction below has ended.
        }
      }
    } detach{db_};
    SqliteTransaction transaction(db_);
    SqliteStatement theirs(db_, "SELECT name, hash FROM source.campaign WHERE id = 1");
    if (!theirs.Step()) throw DatabaseError(Cat("'", source_path, "' holds no campaign"));
    const std::string their_name = theirs.Text(0), their_hash = theirs.Text(1);
    theirs.Reset();
    SqliteStatement ours(db_, "SELECT name, hash FROM main.campaign WHERE id = 1");
    if (ours.Step()) {
      if (ours.Text(1) != their_hash) {
        throw DatabaseError(ShardMismatchMessage(source_path, their_name, their_hash, db_.path(),
                                                 ours.Text(0), ours.Text(1)));
      }
    } else {
      db_.Execute("INSERT INTO main.campaign SELECT * FROM source.campaign");
    }
    ours.Reset();
    db_.Execute(
        "CREATE TEMP TABLE IF NOT EXISTS merge_taken(key TEXT PRIMARY KEY); DELETE FROM "
        "merge_taken; INSERT INTO merge_taken SELECT s.key FROM source.work_items s WHERE "
        "s.status = 'done' AND NOT EXISTS (SELECT 1 FROM main.work_items m WHERE m.key = s.key "
        "AND m.status = 'done')");
    outcome.items_taken = db_.changes();
    db_.Execute(
        "DELETE FROM main.results WHERE item_key IN (SELECT key FROM merge_taken);"
        "DELETE FROM main.work_items WHERE key IN (SELECT key FROM merge_taken)");
    SqliteStatement count(db_, "SELECT COUNT(*) FROM main.work_items");
    count.Step();
    const int64_t before = count.Int(0);
    count.Reset();
    db_.Execute(Cat("INSERT OR IGNORE INTO main.work_items(", kItemColumns, ") SELECT ",
                    kItemColumns, " FROM source.work_items"));
    count.Step();
    outcome.items_added = count.Int(0) - before - outcome.items_taken;
    count.Reset();
    db_.Execute(Cat("INSERT INTO main.results(", kResultColumns, ") SELECT ", kResultColumns,
                    " FROM source.results WHERE item_key IN (SELECT key FROM merge_taken)"));
    outcome.results_taken = db_.changes();
    db_.Execute("DROP TABLE merge_taken");
    transaction.Commit();
  } catch (const SqliteError& e) {
    throw DatabaseError(e.what());
  }
  return outcome;
}

std::optional<CampaignRecord> ResultStore::LoadCampaign() {
  std::lock_guard lock(mutex_);
  SqliteStatement select(
      db_, "SELECT name, hash, settings, source_path, created_at FROM campaign WHERE id = 1");
  if (!select.Step()) return std::nullopt;
  CampaignRecord record;
  record.name = select.Text(0);
  record.hash = select.Text(1);
  record.settings = json::parse(select.Text(2), nullptr, /*allow_exceptions=*/false);
  record.source_path = select.Text(3);
  record.created_at = select.Text(4);
  return record;
}

std::vector<StoredItem> ResultStore::LoadItems() {
  std::lock_guard lock(mutex_);
  std::vector<StoredItem> items;
  SqliteStatement select(db_,
                         "SELECT key, seq, object, style, pose_id, friction, status, attempts, "
                         "error, candidates, held, plan_note FROM work_items ORDER BY seq");
  while (select.Step()) {
    StoredItem item;
    item.key = select.Text(0);
    item.seq = select.Int(1);
    item.object = select.Text(2);
    item.style = select.Text(3);
    item.pose_id = static_cast<int>(select.Int(4));
    item.friction = select.Double(5);
    item.status = select.Text(6);
    item.attempts = static_cast<int>(select.Int(7));
    item.error = select.Text(8);
    item.candidates = static_cast<int>(select.Int(9));
    item.held = static_cast<int>(select.Int(10));
    item.plan_note = select.Text(11);
    items.push_back(std::move(item));
  }
  return items;
}

std::vector<ResultRow> ResultStore::LoadResults(bool with_trajectories) {
  std::lock_guard lock(mutex_);
  std::vector<ResultRow> rows;
  SqliteStatement select(
      db_, Cat("SELECT r.item_key, r.object, w.style, r.candidate_index, r.friction, r.pose_id, "
               "r.outcome, r.reason, r.score, r.reachable, r.metrics, r.candidate, ",
               with_trajectories ? "r.trajectory" : "NULL",
               " FROM results r JOIN work_items w ON w.key = r.item_key "
               "ORDER BY w.seq, r.style, r.candidate_index"));
  while (select.Step()) {
    ResultRow row;
    row.item_key = select.Text(0);
    row.object = select.Text(1);
    row.style = select.Text(2);
    row.candidate_index = static_cast<int>(select.Int(3));
    row.friction = select.Double(4);
    row.pose_id = static_cast<int>(select.Int(5));
    row.outcome = select.Text(6);
    row.reason = select.Text(7);
    row.score = select.Double(8);
    row.reachable = select.Int(9) != 0;
    row.metrics = json::parse(select.Text(10), nullptr, /*allow_exceptions=*/false);
    if (row.metrics.is_discarded()) row.metrics = json::object();
    row.candidate_json = select.Text(11);
    if (!select.IsNull(12)) row.trajectory_json = select.Text(12);
    rows.push_back(std::move(row));
  }
  return rows;
}

int64_t ResultStore::CountResults() {
  std::lock_guard lock(mutex_);
  SqliteStatement count(db_, "SELECT COUNT(*) FROM results");
  count.Step();
  return count.Int(0);
}

std::string ShardMismatchMessage(const std::string& path, const std::string& name,
                                 const std::string& hash, const std::string& other_path,
                                 const std::string& other_name, const std::string& other_hash) {
  return Cat("'", path, "' holds campaign '", name, "' (", ShortHash(hash), "), '", other_path,
             "' holds '", other_name, "' (", ShortHash(other_hash),
             "): only shards of one campaign can be merged");
}

void RemoveDatabaseFiles(const std::string& path) {
  std::error_code ignored;
  for (const char* suffix : {"", "-wal", "-shm", "-journal"})
    std::filesystem::remove(path + suffix, ignored);
}

bool IsSuccessfulGrasp(const ResultRow& row) {
  if (row.outcome == "HELD") return true;
  if (row.outcome != "KINEMATIC_CLOSED") return false;
  const auto closure = row.metrics.find("force_closure");
  return closure != row.metrics.end() && closure->is_number() && closure->get<double>() > 0.5;
}

}  // namespace graspd::client
