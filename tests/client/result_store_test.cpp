// Tests of client/result_store.h: recording, resuming after a crash, exactly-once, refusal of
// another campaign, --force adoption.
#include "client/result_store.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "client/exit_codes.h"
#include "tests/client/test_support.h"

namespace graspd::client {
namespace {

using testing::TempDir;

std::shared_ptr<CampaignPlan> PlanOf(const std::string& name, const std::string& friction) {
  const std::string text = "campaign: " + name + R"(
objects:
  - {name: ball, sphere: {radius_m: 0.04}}
  - {name: box, box: {size_m: [0.05, 0.05, 0.05]}}
poses: {count: 2, yaw_rad: [0, 1]}
styles: [a, b]
friction: )" + friction + "\n";
  auto spec = std::make_shared<CampaignSpec>(ParseCampaign(YamlValue::Parse(text, "c.yaml"), ""));
  return std::make_shared<CampaignPlan>(ExpandCampaign(spec));
}

std::vector<const WorkItem*> All(const CampaignPlan& plan) {
  std::vector<const WorkItem*> items;
  for (const WorkItem& item : plan.items)
    items.push_back(&item);
  return items;
}

// Two candidate rows per item, the second HELD.
ItemResult ResultFor(const CampaignPlan& plan, const WorkItem& item) {
  ItemResult result;
  for (int index = 0; index < 2; ++index) {
    ResultRow row;
    row.item_key = item.key;
    row.object = plan.ObjectName(item);
    row.style = plan.StyleName(item);
    row.candidate_index = index;
    row.friction = item.friction;
    row.pose_id = item.pose_index;
    row.outcome = index == 1 ? "HELD" : "SLIPPED";
    row.reason = "r";
    row.metrics = {{"slip_distance_m", 0.001 * index}};
    row.candidate_json = "{}";
    result.rows.push_back(row);
  }
  result.candidates = 2;
  result.held = 1;
  return result;
}

// A fresh database records the campaign, uses WAL, and starts with every item pending.
TEST(ResultStore, CreatesTheSchemaInWalMode) {
  TempDir dir;
  auto plan = PlanOf("c", "[0.5]");
  auto store = ResultStore::Open(dir.File("r.sqlite"));
  EXPECT_TRUE(store->AdoptCampaign(*plan, false).created);
  store->RegisterItems(*plan, All(*plan));
  EXPECT_TRUE(store->DoneKeys().empty());
  std::vector<StoredItem> items = store->LoadItems();
  ASSERT_EQ(items.size(), plan->items.size());
  EXPECT_EQ(items[0].status, "pending");
  EXPECT_EQ(items[0].key, plan->items[0].key);
  auto campaign = store->LoadCampaign();
  ASSERT_TRUE(campaign);
  EXPECT_EQ(campaign->hash, plan->hash);
  EXPECT_EQ(campaign->settings, plan->settings);
  SqliteDatabase raw(dir.File("r.sqlite"), false);
  SqliteStatement mode(raw, "PRAGMA journal_mode");
  ASSERT_TRUE(mode.Step());
  EXPECT_EQ(mode.Text(0), "wal");
}

// Opening the store while another connection is reading the file (a progress watcher, an
// export) waits for it instead of failing: switching a fresh file to WAL needs it alone for a
// moment. The reader's statement, stopped after its first row, holds its read lock for 300 ms.
TEST(ResultStore, OpensWhileAnotherConnectionReads) {
  TempDir dir;
  const std::string path = dir.File("r.sqlite");
  SqliteDatabase reader(path, /*create=*/true);
  // A read of the schema only: a table of its own would make the file another program's
  // database, which Open refuses.
  auto reading = std::make_unique<SqliteStatement>(reader, "SELECT COUNT(*) FROM sqlite_master");
  ASSERT_TRUE(reading->Step());
  std::thread release([&reading] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    reading.reset();  // finalized: the read lock goes
  });
  std::unique_ptr<ResultStore> store;
  std::string error;
  const auto start = std::chrono::steady_clock::now();
  try {
    store = ResultStore::Open(path);
  } catch (const std::exception& e) {
    error = e.what();
  }
  const auto waited = std::chrono::steady_clock::now() - start;
  release.join();
  EXPECT_TRUE(store != nullptr) << error;
  EXPECT_GE(waited, std::chrono::milliseconds(250)) << "the reader's lock did not hold it up";
}

// Recording an item twice counts it once: the second write is refused and changes nothing.
TEST(ResultStore, RecordsAnItemOnlyOnce) {
  TempDir dir;
  auto plan = PlanOf("c", "[0.5]");
  auto store = ResultStore::Open(dir.File("r.sqlite"));
  store->AdoptCampaign(*plan, false);
  store->RegisterItems(*plan, All(*plan));
  const WorkItem& item = plan->items[0];
  EXPECT_TRUE(store->RecordDone(item.key, ResultFor(*plan, item)));
  EXPECT_FALSE(store->RecordDone(item.key, ResultFor(*plan, item)));
  EXPECT_EQ(store->CountResults(), 2);
  EXPECT_EQ(store->DoneKeys(), std::set<std::string>{item.key});
}

// A process killed mid-campaign (half the items committed, one transaction open) leaves
// exactly the committed items; resuming records the rest, and the totals are exact.
TEST(ResultStore, ResumesAfterACrashWithNothingLostOrDoubled) {
  TempDir dir;
  const std::string path = dir.File("r.sqlite");
  auto plan = PlanOf("c", "[0.5, 0.8]");
  const std::size_t half = plan->items.size() / 2;
  pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // Nothing may escape into gtest here: the child must end in _exit.
    try {
      auto store = ResultStore::Open(path);
      store->AdoptCampaign(*plan, false);
      store->RegisterItems(*plan, All(*plan));
      for (std::size_t i = 0; i < half; ++i) {
        store->RecordDone(plan->items[i].key, ResultFor(*plan, plan->items[i]));
      }
      // The next item's transaction is open with rows written when the process dies.
      SqliteDatabase raw(path, false);
      raw.Execute("BEGIN IMMEDIATE");
      raw.Execute("UPDATE work_items SET status = 'done' WHERE seq = " + std::to_string(half));
      raw.Execute(
          "INSERT INTO results(item_key, object, style, candidate_index, friction, "
          "pose_id, outcome, metrics) VALUES ('" +
          plan->items[half].key + "', 'x', 'y', 0, 0.5, 0, 'HELD', '{}')");
      _exit(0);  // no COMMIT, no destructors: as if killed
    } catch (...) {
      _exit(1);
    }
  }
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;

  auto store = ResultStore::Open(path);
  store->AdoptCampaign(*plan, false);  // same campaign: accepted
  store->RegisterItems(*plan, All(*plan));
  std::set<std::string> done = store->DoneKeys();
  EXPECT_EQ(done.size(), half);
  EXPECT_EQ(store->CountResults(), static_cast<int64_t>(2 * half));
  for (const WorkItem& item : plan->items) {
    if (!done.count(item.key)) store->RecordDone(item.key, ResultFor(*plan, item));
  }
  EXPECT_EQ(store->DoneKeys().size(), plan->items.size());
  EXPECT_EQ(store->CountResults(), static_cast<int64_t>(2 * plan->items.size()));
  std::map<std::string, int> rows_per_item;
  for (const ResultRow& row : store->LoadResults(false))
    ++rows_per_item[row.item_key];
  EXPECT_EQ(rows_per_item.size(), plan->items.size());
  for (const auto& [key, rows] : rows_per_item)
    EXPECT_EQ(rows, 2) << key;
}

// A failed item is not done; a later run can still record it.
TEST(ResultStore, FailedItemsStayRetryable) {
  TempDir dir;
  auto plan = PlanOf("c", "[0.5]");
  auto store = ResultStore::Open(dir.File("r.sqlite"));
  store->AdoptCampaign(*plan, false);
  store->RegisterItems(*plan, All(*plan));
  const WorkItem& item = plan->items[1];
  store->RecordFailure(item.key, 3, "UNAVAILABLE: gone");
  StoredItem stored = store->LoadItems()[1];
  EXPECT_EQ(stored.status, "failed");
  EXPECT_EQ(stored.attempts, 3);
  EXPECT_EQ(stored.error, "UNAVAILABLE: gone");
  EXPECT_TRUE(store->DoneKeys().empty());
  EXPECT_TRUE(store->RecordDone(item.key, ResultFor(*plan, item)));
  EXPECT_EQ(store->LoadItems()[1].status, "done");
  EXPECT_TRUE(store->LoadItems()[1].error.empty());
}

// Another campaign in the same database is refused, naming both; nothing is changed.
TEST(ResultStore, RefusesAnotherCampaign) {
  TempDir dir;
  auto first = PlanOf("first", "[0.5]");
  auto second = PlanOf("second", "[0.5]");
  auto store = ResultStore::Open(dir.File("r.sqlite"));
  store->AdoptCampaign(*first, false);
  try {
    store->AdoptCampaign(*second, false);
    ADD_FAILURE() << "no error";
  } catch (const CommandError& e) {
    EXPECT_EQ(e.exit_code(), kExitDatabase);
    const std::string message = e.what();
    EXPECT_NE(message.find("holds campaign 'first'"), std::string::npos) << message;
    EXPECT_NE(message.find("campaign 'second'"), std::string::npos) << message;
    EXPECT_NE(message.find("--force"), std::string::npos) << message;
  }
  EXPECT_EQ(store->LoadCampaign()->name, "first");
}

// --force replaces the campaign, keeps results of items both share and drops the others.
TEST(ResultStore, ForceKeepsSharedItemsAndDropsTheRest) {
  TempDir dir;
  auto old_plan = PlanOf("c", "[0.5, 0.8]");
  auto new_plan = PlanOf("c", "[0.5, 0.6]");  // the mu 0.5 items are the same work
  auto store = ResultStore::Open(dir.File("r.sqlite"));
  store->AdoptCampaign(*old_plan, false);
  store->RegisterItems(*old_plan, All(*old_plan));
  for (const WorkItem& item : old_plan->items)
    store->RecordDone(item.key, ResultFor(*old_plan, item));
  AdoptOutcome outcome = store->AdoptCampaign(*new_plan, true);
  EXPECT_TRUE(outcome.replaced);
  EXPECT_EQ(outcome.items_dropped, int64_t(old_plan->items.size() / 2));
  EXPECT_EQ(outcome.results_dropped, int64_t(old_plan->items.size()));  // 2 rows per item
  store->RegisterItems(*new_plan, All(*new_plan));
  std::set<std::string> done = store->DoneKeys();
  for (const WorkItem& item : new_plan->items) {
    EXPECT_EQ(done.count(item.key) == 1, item.friction == 0.5);
  }
  EXPECT_EQ(store->LoadCampaign()->hash, new_plan->hash);
}

// Merging shards takes each one's done items with their results, once, and refuses another
// campaign.
TEST(ResultStore, MergesShardsOfOneCampaign) {
  TempDir dir;
  auto plan = PlanOf("c", "[0.5, 0.8]");
  for (int shard = 0; shard < 2; ++shard) {
    auto store = ResultStore::Open(dir.File("shard" + std::to_string(shard) + ".sqlite"));
    store->AdoptCampaign(*plan, false);
    std::vector<const WorkItem*> items = SelectShard(*plan, Shard{shard, 2});
    store->RegisterItems(*plan, items);
    // Shard 1 leaves its last item pending, as if its pod had not finished yet.
    for (std::size_t i = 0; i + (shard == 1 ? 1 : 0) < items.size(); ++i) {
      store->RecordDone(items[i]->key, ResultFor(*plan, *items[i]));
    }
  }
  auto merged = ResultStore::Open(dir.File("merged.sqlite"));
  MergeOutcome first = merged->MergeFrom(dir.File("shard0.sqlite"));
  EXPECT_EQ(first.items_taken, int64_t(plan->items.size() / 2));
  EXPECT_EQ(first.results_taken, 2 * first.items_taken);
  MergeOutcome second = merged->MergeFrom(dir.File("shard1.sqlite"));
  EXPECT_EQ(second.items_taken, int64_t(plan->items.size() / 2 - 1));
  EXPECT_EQ(second.items_added, 1);  // the pending one
  MergeOutcome again = merged->MergeFrom(dir.File("shard0.sqlite"));
  EXPECT_EQ(again.items_taken, 0);  // merging twice counts nothing twice
  EXPECT_EQ(merged->LoadCampaign()->hash, plan->hash);
  EXPECT_EQ(merged->DoneKeys().size(), plan->items.size() - 1);
  EXPECT_EQ(merged->CountResults(), int64_t(2 * (plan->items.size() - 1)));
  EXPECT_EQ(merged->LoadItems().size(), plan->items.size());

  auto other = ResultStore::Open(dir.File("other.sqlite"));
  other->AdoptCampaign(*PlanOf("other", "[0.5]"), false);
  try {
    merged->MergeFrom(dir.File("other.sqlite"));
    ADD_FAILURE() << "no error";
  } catch (const CommandError& e) {
    EXPECT_EQ(e.exit_code(), kExitDatabase);
    EXPECT_NE(std::string(e.what()).find("only shards of one campaign"), std::string::npos);
  }
  EXPECT_EQ(merged->CountResults(), int64_t(2 * (plan->items.size() - 1)));
}

// Results read back as written, in work-list order.
TEST(ResultStore, LoadsResultsAsWritten) {
  TempDir dir;
  auto plan = PlanOf("c", "[0.5]");
  auto store = ResultStore::Open(dir.File("r.sqlite"));
  store->AdoptCampaign(*plan, false);
  store->RegisterItems(*plan, All(*plan));
  ItemResult result = ResultFor(*plan, plan->items[2]);
  result.rows[1].trajectory_json = R"({"samples":[]})";
  store->RecordDone(plan->items[2].key, result);
  store->RecordDone(plan->items[0].key, ResultFor(*plan, plan->items[0]));
  std::vector<ResultRow> rows = store->LoadResults(true);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0].item_key, plan->items[0].key);
  EXPECT_EQ(rows[3].item_key, plan->items[2].key);
  EXPECT_EQ(rows[3].outcome, "HELD");
  EXPECT_EQ(rows[3].metrics["slip_distance_m"], 0.001);
  EXPECT_EQ(rows[3].trajectory_json, std::optional<std::string>(R"({"samples":[]})"));
  EXPECT_FALSE(store->LoadResults(false)[3].trajectory_json.has_value());
}

// Opening a database that does not exist without create is a database error.
// Physics trials succeed when held; kinematic closures only when their contacts close in force.
TEST(ResultStore, SuccessMeansHeldOrAForceClosedKinematicGrasp) {
  ResultRow row;
  row.outcome = "HELD";
  EXPECT_TRUE(IsSuccessfulGrasp(row));
  row.outcome = "SLIPPED";
  EXPECT_FALSE(IsSuccessfulGrasp(row));
  row.outcome = "KINEMATIC_CLOSED";
  EXPECT_FALSE(IsSuccessfulGrasp(row));  // no force_closure metric recorded
  row.metrics["force_closure"] = 0.0;
  EXPECT_FALSE(IsSuccessfulGrasp(row));
  row.metrics["force_closure"] = 1.0;
  EXPECT_TRUE(IsSuccessfulGrasp(row));
  row.outcome = "NOT_REACHED";
  EXPECT_FALSE(IsSuccessfulGrasp(row));
}

// Another program's SQLite file (tables of its own) is refused by every kind of open and left
// byte for byte as it was: no graspd tables, no switch to WAL.
TEST(ResultStore, LeavesAnotherProgramsDatabaseAlone) {
  TempDir dir;
  const std::string path = dir.File("birds.sqlite");
  {
    SqliteDatabase other(path, /*create=*/true);
    other.Execute("CREATE TABLE birds(name TEXT); INSERT INTO birds VALUES ('robin');");
  }
  const std::string before = testing::ReadText(path);
  for (bool read_only : {true, false}) {
    SCOPED_TRACE(read_only ? "read-only" : "read-write");
    try {
      if (read_only) {
        ResultStore::OpenReadOnly(path);
      } else {
        ResultStore::Open(path);
      }
      ADD_FAILURE() << "no error";
    } catch (const CommandError& e) {
      EXPECT_EQ(e.exit_code(), kExitDatabase);
      EXPECT_NE(std::string(e.what()).find("is not a graspctl results database (it holds tables "
                                           "birds)"),
                std::string::npos)
          << e.what();
    }
  }
  EXPECT_EQ(testing::ReadText(path), before);
  EXPECT_FALSE(std::filesystem::exists(path + "-wal"));
}

// Reading an empty (0-byte) file or a text file finds no campaign and writes nothing.
TEST(ResultStore, ReadOnlyOpenOfEmptyOrTextFiles) {
  TempDir dir;
  const std::string empty = dir.Write("empty.sqlite", "");
  const std::string text = dir.Write("text.sqlite", "hello world\n");
  struct Case {
    std::string path;
    std::string message;
  };
  for (const Case& c : {Case{empty, "holds no graspd campaign (it is empty)"},
                        Case{text, "is not a usable results database (file is not a database)"}}) {
    SCOPED_TRACE(c.path);
    try {
      ResultStore::OpenReadOnly(c.path);
      ADD_FAILURE() << "no error";
    } catch (const CommandError& e) {
      EXPECT_EQ(e.exit_code(), kExitDatabase);
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(std::filesystem::file_size(empty), 0u);
  EXPECT_EQ(testing::ReadText(text), "hello world\n");
  // campaign's look before it binds a database: an empty file is simply nothing yet.
  EXPECT_EQ(ResultStore::OpenReadOnly(empty, /*require_campaign=*/false), nullptr);
  EXPECT_EQ(ResultStore::OpenReadOnly(dir.File("missing.sqlite"), false), nullptr);
}

// A results database read read-only is unchanged afterwards, its WAL companions included.
TEST(ResultStore, ReadOnlyOpenChangesNothing) {
  TempDir dir;
  const std::string path = dir.File("r.sqlite");
  auto plan = PlanOf("c", "[0.5]");
  {
    auto store = ResultStore::Open(path);
    store->AdoptCampaign(*plan, false);
    store->RegisterItems(*plan, All(*plan));
    store->RecordDone(plan->items[0].key, ResultFor(*plan, plan->items[0]));
  }
  ASSERT_FALSE(std::filesystem::exists(path + "-wal"));
  const std::string before = testing::ReadText(path);
  {
    auto store = ResultStore::OpenReadOnly(path);
    EXPECT_EQ(store->LoadCampaign()->name, "c");
    EXPECT_EQ(store->LoadResults(false).size(), 2u);
    EXPECT_TRUE(store->HoldsCampaignOf(*plan, false));
    EXPECT_THROW(store->RecordFailure(plan->items[1].key, 1, "x"), CommandError);  // read-only
  }
  EXPECT_EQ(testing::ReadText(path), before);
  EXPECT_FALSE(std::filesystem::exists(path + "-wal"));
  EXPECT_FALSE(std::filesystem::exists(path + "-shm"));
  // A database with the schema but no campaign (an interrupted merge) holds nothing to read.
  ResultStore::Open(dir.File("bare.sqlite"));
  EXPECT_THROW(ResultStore::OpenReadOnly(dir.File("bare.sqlite")), CommandError);
}

// The check campaign makes before it touches a database: refuses another campaign without
// --force, writes nothing either way.
TEST(ResultStore, HoldsCampaignOfRefusesAnotherWithoutForce) {
  TempDir dir;
  auto store = ResultStore::Open(dir.File("r.sqlite"));
  auto first = PlanOf("one", "[0.5]");
  auto second = PlanOf("two", "[0.5]");
  EXPECT_FALSE(store->HoldsCampaignOf(*first, false));
  store->AdoptCampaign(*first, false);
  EXPECT_TRUE(store->HoldsCampaignOf(*first, false));
  EXPECT_FALSE(store->HoldsCampaignOf(*second, true));
  try {
    store->HoldsCampaignOf(*second, false);
    ADD_FAILURE() << "no error";
  } catch (const CommandError& e) {
    EXPECT_EQ(e.exit_code(), kExitDatabase);
    EXPECT_NE(std::string(e.what()).find("holds campaign 'one'"), std::string::npos) << e.what();
  }
  EXPECT_EQ(store->LoadCampaign()->name, "one");
}

// A style's label is presentation: relabelling the entry (same work, same keys) relabels the
// item and its stored results.
TEST(ResultStore, ResultsTakeTheItemsCurrentLabel) {
  TempDir dir;
  auto plan = PlanOf("c", "[0.5]");
  auto store = ResultStore::Open(dir.File("r.sqlite"));
  store->AdoptCampaign(*plan, false);
  store->RegisterItems(*plan, All(*plan));
  store->RecordDone(plan->items[0].key, ResultFor(*plan, plan->items[0]));
  auto relabelled = std::make_shared<CampaignSpec>(*plan->spec);
  relabelled->styles[plan->items[0].style_index].label = "renamed";
  CampaignPlan renamed = ExpandCampaign(relabelled);
  ASSERT_EQ(renamed.hash, plan->hash);
  store->RegisterItems(renamed, All(renamed));
  EXPECT_EQ(store->LoadResults(false)[0].style, "renamed");
  EXPECT_EQ(store->LoadItems()[0].style, "renamed");
}

// A campaign read from a file stores the file's absolute path, so a report run from another
// folder finds it (and its meshes).
TEST(ResultStore, StoresTheCampaignFilesAbsolutePath) {
  TempDir dir;
  const std::string file =
      dir.Write("c.yaml", "campaign: c\nobjects: [{sphere: {radius_m: 0.04}}]\nstyles: [s]\n");
  auto spec = std::make_shared<CampaignSpec>(
      LoadCampaignFile(std::filesystem::relative(file, std::filesystem::current_path()).string()));
  CampaignPlan plan = ExpandCampaign(spec);
  auto store = ResultStore::Open(dir.File("r.sqlite"));
  store->AdoptCampaign(plan, false);
  EXPECT_EQ(store->LoadCampaign()->source_path,
            std::filesystem::path(file).lexically_normal().string());
}

TEST(ResultStore, OpenExistingRequiresTheFile) {
  TempDir dir;
  try {
    ResultStore::OpenReadOnly(dir.File("missing.sqlite"));
    ADD_FAILURE() << "no error";
  } catch (const CommandError& e) {
    EXPECT_EQ(e.exit_code(), kExitDatabase);
    EXPECT_NE(std::string(e.what()).find("no results database"), std::string::npos);
  }
}

}  // namespace
}  // namespace graspd::client
