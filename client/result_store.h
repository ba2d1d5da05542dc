// graspd/client/result_store.h: a campaign's results in an embedded SQLite database.
//
// Schema (version 1; WAL journal, so readers never block the writer and a killed process
// leaves the file consistent):
//   meta(key PRIMARY KEY, value)                 schema_version
//   campaign(id = 1, name, hash, settings JSON, source_path, created_at, updated_at)
//   work_items(key PRIMARY KEY, seq, object, style, pose_id, friction, spec JSON,
//              status pending|done|failed, attempts, error, endpoint, candidates, held,
//              plan_note, wall_s, finished_at)
//   results(id, item_key -> work_items.key, object, style, candidate_index, friction, pose_id,
//           outcome, reason, score, reachable, metrics JSON, candidate JSON, trajectory JSON|NULL,
//           UNIQUE(item_key, style, candidate_index))
// Exactly once: an item's result rows and its status 'done' are written in one transaction,
// which also checks the item is not done yet. A crash before COMMIT leaves the item pending
// with no rows, so a re-run does it again; a crash after leaves it done, so a re-run skips it.
// One database holds one campaign (by hash); AdoptCampaign refuses another unless forced.
// All methods are thread-safe (one connection behind a mutex: writes are short).
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "client/campaign_plan.h"
#include "client/sqlite.h"

namespace graspd::client {

// One candidate's outcome, a row of `results`.
struct ResultRow {
  std::string item_key;
  std::string object;
  std::string style;
  int candidate_index = 0;
  double friction = 0.0;
  int pose_id = 0;
  std::string outcome;  // HELD, SLIPPED, DROPPED, NOT_REACHED, UNSTABLE_SIMULATION, ...
  std::string reason;
  double score = 0.0;
  bool reachable = false;
  nlohmann::json metrics = nlohmann::json::object();  // flat {name: value}
  std::string candidate_json;                         // the GraspCandidate, JSON
  std::optional<std::string> trajectory_json;         // the Trajectory, JSON, if recorded
};

// Removes a database file and its -wal, -shm and -journal companions (a database this
// graspctl created and must not leave behind). No error if they are missing.
void RemoveDatabaseFiles(const std::string& path);

// Runs `body`; if it throws and `path` did not exist before, removes the database files it
// left (RemoveDatabaseFiles) and rethrows. `body` must have closed its store by then.
template <typename Body>
auto RemovingNewDatabaseOnFailure(const std::string& path, Body&& body) {
  std::error_code ignored;
  const bool existed = std::filesystem::exists(path, ignored);
  try {
    return body();
  } catch (...) {
    if (!existed) RemoveDatabaseFiles(path);
    throw;
  }
}

// Why `path` (campaign `name`, `hash`) cannot be merged with `other_path` (`other_name`,
// `other_hash`): they hold different campaigns.
std::string ShardMismatchMessage(const std::string& path, const std::string& name,
                                 const std::string& hash, const std::string& other_path,
                                 const std::string& other_name, const std::string& other_hash);

// Whether a trial counts as a successful grasp: a physics trial that HELD the object, or a
// kinematic closure whose real contacts are in force closure (kinematic mode has no "held").
bool IsSuccessfulGrasp(const ResultRow& row);

// A finished work item.
struct ItemResult {
  std::vector<ResultRow> rows;
  int candidates = 0;
  int held = 0;
  double wall_s = 0.0;
  int attempts = 1;
  std::string endpoint;   // the server's peer address as gRPC reports it
  std::string plan_note;  // why a style found nothing, if it did not
};

struct StoredItem {
  std::string key;
  int64_t seq = 0;
  std::string object;
  std::string style;
  int pose_id = 0;
  double friction = 0.0;
  std::string status;  // pending, done, failed
  int attempts = 0;
  std::string error;
  int candidates = 0;
  int held = 0;
  std::string plan_note;
};

struct CampaignRecord {
  std::string name;
  std::string hash;
  nlohmann::json settings;
  std::string source_path;
  std::string created_at;
};

struct AdoptOutcome {
  bool created = false;       // the database was empty
  bool replaced = false;      // --force replaced another campaign
  int64_t items_dropped = 0;  // work items of the old campaign that are not in the new one
  int64_t results_dropped = 0;
};

struct MergeOutcome {
  int64_t items_taken = 0;  // done in the source and not yet done here
  int64_t results_taken = 0;
  int64_t items_added = 0;  // new here, in any status
};

class ResultStore {
 public:
  // What a database file holds: no tables yet (a new or 0-byte file), a results database, or
  // another program's tables.
  enum class FileContents { kNoTables, kResults, kOther };

  // Read-write, the file created if missing (campaign, merge). A file that holds tables of
  // something else is refused and left as it was. @throws CommandError(kExitDatabase).
  static std::unique_ptr<ResultStore> Open(const std::string& path);
  // For reading only (export, summary, report, view, render; campaign's look before it binds a
  // database): nothing is created or changed (no schema, no switch to WAL), so a foreign file
  // stays as it was and a read-only file can be read. @throws CommandError(kExitDatabase) if
  // the file is missing, not SQLite, holds something else, has another schema version or,
  // with require_campaign, holds no campaign. Without require_campaign a missing file or one
  // without tables yet (0 bytes) is nullptr: there is nothing in it to read.
  static std::unique_ptr<ResultStore> OpenReadOnly(const std::string& path,
                                                   bool require_campaign = true);

  // True if the database holds `plan`'s campaign, false if it holds none. @throws
  // CommandError(kExitDatabase) as AdoptCampaign does when it holds another one and !force.
  // Writes nothing: campaign checks it before anything is validated or run.
  bool HoldsCampaignOf(const CampaignPlan& plan, bool force);

  // Binds the database to `plan`'s campaign. A database holding another campaign is refused
  // (CommandError kExitDatabase naming both) unless `force`: then the campaign is replaced and
  // the old work items not in `plan` are deleted with their results; items with the same key
  // are the same work (campaign_plan.h) and keep their results.
  AdoptOutcome AdoptCampaign(const CampaignPlan& plan, bool force);
  // Adds `items` as pending unless present (present ones take the plan's seq and style
  // label); one transaction.
  void RegisterItems(const CampaignPlan& plan, const std::vector<const WorkItem*>& items);

  std::set<std::string> DoneKeys();
  // Writes the item's rows and marks it done, atomically. Returns false and writes nothing if
  // it is already done (another process finished it first).
  bool RecordDone(const std::string& key, const ItemResult& result);
  // Marks a not-done item failed with the error; a later run tries it again.
  void RecordFailure(const std::string& key, int attempts, const std::string& error);

  // Joins another database of the same campaign (a shard) into this one, in one transaction:
  // its done items not done here are taken with their results; its other items are added if
  // unknown here. An empty database takes the source's campaign. @throws
  // CommandError(kExitDatabase) if the source is missing or holds another campaign.
  MergeOutcome MergeFrom(const std::string& source_path);

  std::optional<CampaignRecord> LoadCampaign();
  std::vector<StoredItem> LoadItems();  // in seq order
  // By item seq and candidate index; `style` is the item's current label (work_items.style).
  std::vector<ResultRow> LoadResults(bool with_trajectories);
  int64_t CountResults();
  const std::string& path() const { return db_.path(); }

 private:
  ResultStore(const std::string& path, SqliteOpenMode mode);
  // A read-only store of `path` and what it holds. @throws CommandError(kExitDatabase).
  static std::unique_ptr<ResultStore> OpenInspected(const std::string& path, FileContents* contents,
                                                    std::string* tables);
  void PrepareForWriting();
  void CreateSchema();

  // A read-only connection to a WAL database creates its -wal and -shm files but, unable to
  // checkpoint, cannot delete them as the last connection's close does. If this store's
  // connection brought them, one read-write open and close once it has closed lets SQLite
  // decide as usual (removed unless another connection still uses them); the main file's
  // content is not changed. Declared before db_, so it runs after db_ has closed.
  struct WalCompanionCleanup {
    std::string path;  // empty: nothing to clean
    ~WalCompanionCleanup();
  };

  std::mutex mutex_;
  WalCompanionCleanup wal_cleanup_;
  SqliteDatabase db_;
};

}  // namespace graspd::client
