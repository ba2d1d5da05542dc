// A campaign against the real graspd, killed mid-way (kill -9 of graspctl, or of the server,
// with an explicit --server and with the local server), resumes to the same complete result
// set as an uninterrupted run: same keys, same outcomes, every work item exactly once.
#include <gtest/gtest.h>
#include <signal.h>

#include "tests/integration/campaign_harness.h"

namespace graspd::integration {
namespace {

// Enough items done to be mid-way, few enough that the campaign cannot have finished.
constexpr int kKillAfterItems = 5;
constexpr double kWaitS = 120.0;

class CampaignResume : public ::testing::Test {
 protected:
  // The uninterrupted run, once for the suite.
  static void SetUpTestSuite() {
    reference_dir_ = new TempDir();
    Result run = RunGraspctl(*reference_dir_, CampaignArgs(*reference_dir_, {"-q"}));
    ASSERT_EQ(run.exit_code, 0) << run.err;
    reference_ = new std::vector<ResultRow>(ResultSet(reference_dir_->File("results.sqlite")));
  }
  static void TearDownTestSuite() {
    delete reference_;
    delete reference_dir_;
  }
  static const std::vector<ResultRow>& reference() { return *reference_; }

  // The database after a resumed run is the reference: every item done once, same physics.
  static void ExpectComplete(const std::string& db) {
    EXPECT_EQ(DoneItems(db), kItems);
    EXPECT_EQ(Count(db, "SELECT COUNT(*) FROM work_items"), kItems);
    EXPECT_EQ(Count(db, "SELECT COUNT(*) FROM results"), kTrials);
    // Each done item holds exactly the candidates its done event counted, no more.
    EXPECT_EQ(Count(db,
                    "SELECT COUNT(*) FROM work_items w WHERE candidates != (SELECT COUNT(*) "
                    "FROM results r WHERE r.item_key = w.key)"),
              0);
    EXPECT_EQ(ResultSet(db), reference());
  }

 private:
  static TempDir* reference_dir_;
  static std::vector<ResultRow>* reference_;
};
TempDir* CampaignResume::reference_dir_ = nullptr;
std::vector<ResultRow>* CampaignResume::reference_ = nullptr;

// The reference itself is what the harness promises: 36 items, 72 trials, more than one outcome.
TEST_F(CampaignResume, ReferenceRunIsComplete) {
  ASSERT_EQ(reference().size(), std::size_t(kTrials));
  std::set<std::string> outcomes;
  for (const ResultRow& row : reference())
    outcomes.insert(std::get<3>(row));
  EXPECT_GE(outcomes.size(), 2u) << "a campaign with one outcome would hide mix-ups";
}

// kill -9 of graspctl running its own local graspd: graspd goes too; re-running resumes.
TEST_F(CampaignResume, ClientKilledWithLocalServer) {
  TempDir dir;
  const std::string db = dir.File("results.sqlite");
  pid_t client = SpawnGraspctl(dir, CampaignArgs(dir, {"--jobs", "2"}));
  ASSERT_TRUE(WaitForDone(db, kKillAfterItems, kWaitS)) << ReadText(dir.File("stderr.txt"));
  kill(client, SIGKILL);
  Result killed = FinishGraspctl(dir, client);
  ASSERT_EQ(killed.exit_code, 128 + SIGKILL);
  const std::set<std::string> done_at_kill = DoneKeys(db);
  ASSERT_LT(done_at_kill.size(), std::size_t(kItems)) << "finished before the kill";
  const pid_t server = LocalGraspdPid(killed.err);
  ASSERT_GT(server, 0) << killed.err;
  EXPECT_TRUE(WaitGone(server, 30.0)) << "graspd " << server << " outlived graspctl";

  Result resumed = RunGraspctl(dir, CampaignArgs(dir, {"--jobs", "2"}));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find(std::to_string(done_at_kill.size()) + " done before"),
            std::string::npos)
      << resumed.err;
  ExpectComplete(db);
  // Items finished before the kill were not run again (one call each).
  for (const std::string& key : done_at_kill) {
    EXPECT_EQ(Count(db, "SELECT attempts FROM work_items WHERE key = '" + key + "'"), 1) << key;
  }
}

// kill -9 of graspctl pointed at an explicit server: the server keeps serving, the re-run
// completes against it.
TEST_F(CampaignResume, ClientKilledWithExplicitServer) {
  auto server = StartGraspd();
  TempDir dir;
  const std::string db = dir.File("results.sqlite");
  pid_t client =
      SpawnGraspctl(dir, CampaignArgs(dir, {"--server", server->address(), "--jobs", "2"}));
  ASSERT_TRUE(WaitForDone(db, kKillAfterItems, kWaitS)) << ReadText(dir.File("stderr.txt"));
  kill(client, SIGKILL);
  ASSERT_EQ(FinishGraspctl(dir, client).exit_code, 128 + SIGKILL);
  const std::int64_t done_at_kill = DoneItems(db);
  ASSERT_LT(done_at_kill, kItems) << "finished before the kill";

  Result resumed = RunGraspctl(dir, CampaignArgs(dir, {"--server", server->address()}));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find(std::to_string(done_at_kill) + " done before"), std::string::npos)
      << resumed.err;
  ExpectComplete(db);
}

// kill -9 of the only server named by --server: the calls in flight and after fail (the
// campaign ends with exit 3, nothing half-recorded); a re-run against a new server retries
// exactly the unfinished items and completes.
TEST_F(CampaignResume, ExplicitServerKilled) {
  auto doomed = StartGraspd();
  TempDir dir;
  const std::string db = dir.File("results.sqlite");
  pid_t client = SpawnGraspctl(
      dir, CampaignArgs(dir, {"--server", doomed->address(), "--jobs", "2", "--attempts", "2"}));
  ASSERT_TRUE(WaitForDone(db, kKillAfterItems, kWaitS)) << ReadText(dir.File("stderr.txt"));
  kill(doomed->pid(), SIGKILL);
  Result broken = FinishGraspctl(dir, client);
  EXPECT_EQ(broken.exit_code, 3) << broken.err;
  const std::int64_t done_at_kill = DoneItems(db);
  ASSERT_LT(done_at_kill, kItems) << "finished before the kill";
  EXPECT_GT(Count(db, "SELECT COUNT(*) FROM work_items WHERE status = 'failed'"), 0);
  // A failed item keeps no results: partial streams are never written.
  EXPECT_EQ(Count(db,
                  "SELECT COUNT(*) FROM results r JOIN work_items w ON w.key = r.item_key "
                  "WHERE w.status != 'done'"),
            0);
  doomed->Stop();

  auto fresh = StartGraspd();
  Result resumed = RunGraspctl(dir, CampaignArgs(dir, {"--server", fresh->address()}));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find(std::to_string(done_at_kill) + " done before"), std::string::npos)
      << resumed.err;
  ExpectComplete(db);
}

// kill -9 of the local graspd that graspctl started: graspctl reports the failure instead of
// hanging; the next run starts a new local graspd and completes.
TEST_F(CampaignResume, LocalServerKilled) {
  TempDir dir;
  const std::string db = dir.File("results.sqlite");
  pid_t client = SpawnGraspctl(dir, CampaignArgs(dir, {"--jobs", "2", "--attempts", "2"}));
  const pid_t server = WaitForLocalGraspd(dir, kWaitS);
  ASSERT_GT(server, 0) << ReadText(dir.File("stderr.txt"));
  ASSERT_TRUE(WaitForDone(db, kKillAfterItems, kWaitS)) << ReadText(dir.File("stderr.txt"));
  kill(server, SIGKILL);
  Result broken = FinishGraspctl(dir, client);
  EXPECT_NE(broken.exit_code, 0) << broken.err;
  EXPECT_NE(broken.exit_code, 128 + SIGKILL) << "graspctl died with its server";
  const std::int64_t done_at_kill = DoneItems(db);
  ASSERT_LT(done_at_kill, kItems) << "finished before the kill";

  Result resumed = RunGraspctl(dir, CampaignArgs(dir, {"--jobs", "2"}));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find(std::to_string(done_at_kill) + " done before"), std::string::npos)
      << resumed.err;
  ExpectComplete(db);
}

}  // namespace
}  // namespace graspd::integration
