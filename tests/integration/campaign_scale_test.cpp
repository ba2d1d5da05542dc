// One campaign across three real graspd on loopback ports (graspctl --server A,B,C, gRPC
// round_robin), one of them killed mid-campaign: the campaign completes, every work item is
// recorded exactly once, and the two survivors took the load (work_items.endpoint).
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <map>
#include <thread>

#include "tests/integration/campaign_harness.h"

namespace graspd::integration {
namespace {

constexpr int kJobs = 6;  // two calls in flight per server

// The endpoint column's spelling of a server's address ("ipv4:127.0.0.1:PORT").
std::string EndpointOf(const client::LocalServer& server) {
  return "ipv4:" + server.address();
}

std::map<std::string, std::int64_t> ItemsPerEndpoint(const std::string& db) {
  client::SqliteDatabase database(db, false);
  client::SqliteStatement select(
      database, "SELECT endpoint, COUNT(*) FROM work_items WHERE status = 'done' GROUP BY 1");
  std::map<std::string, std::int64_t> counts;
  while (select.Step())
    counts[select.Text(0)] = select.Int(1);
  return counts;
}

// Waits until `db` has `items` done items, or until the count has not moved for `stall_s`;
// false only if neither happens within `timeout_s`.
bool WaitForDoneOrStall(const std::string& db, std::int64_t items, double stall_s,
                        double timeout_s) {
  using Clock = std::chrono::steady_clock;
  const auto until = Clock::now() + std::chrono::duration<double>(timeout_s);
  std::int64_t last = DoneItems(db);
  auto last_change = Clock::now();
  while (Clock::now() < until) {
    const std::int64_t done = DoneItems(db);
    if (done >= items) return true;
    if (done != last) {
      last = done;
      last_change = Clock::now();
    } else if (Clock::now() - last_change > std::chrono::duration<double>(stall_s)) {
      return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

// Three servers, one killed after a few items: the campaign completes on the other two.
TEST(CampaignScale, SurvivesOneOfThreeServersKilled) {
  auto a = StartGraspd(1), b = StartGraspd(1), c = StartGraspd(1);
  TempDir dir;
  const std::string db = dir.File("results.sqlite");
  const std::string servers = a->address() + "," + b->address() + "," + c->address();
  pid_t client =
      SpawnGraspctl(dir, CampaignArgs(dir, {"--server", servers, "--jobs", std::to_string(kJobs)}));
  ASSERT_TRUE(WaitForDone(db, 6, 120.0)) << ReadText(dir.File("stderr.txt"));
  // b freezes first: the calls it holds, and those round robin still hands it, hang. The test
  // then waits until six more items are done elsewhere, or until no item has been done for 3 s
  // (every job then waits on b); either way new calls went out after the freeze (a job sends
  // its next call as soon as it has recorded one) and round robin gave one of every three to b,
  // or b held calls from the start. So b is killed holding calls. (Killed at a random moment it
  // could be between calls, with nothing to retry.)
  ASSERT_EQ(kill(b->pid(), SIGSTOP), 0);
  // Items that b finished before it stopped.
  const std::int64_t b_done_at_stop = ItemsPerEndpoint(db)[EndpointOf(*b)];
  const std::int64_t done_at_stop = DoneItems(db);
  ASSERT_TRUE(WaitForDoneOrStall(db, done_at_stop + 6, 3.0, 120.0))
      << ReadText(dir.File("stderr.txt"));
  const std::int64_t done_at_kill = DoneItems(db);
  kill(b->pid(), SIGKILL);
  Result result = FinishGraspctl(dir, client);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_LT(done_at_kill, kItems) << "the campaign finished before the kill";

  // Every item exactly once, with all its trials.
  EXPECT_EQ(DoneItems(db), kItems);
  EXPECT_EQ(Count(db, "SELECT COUNT(*) FROM work_items"), kItems);
  EXPECT_EQ(Count(db, "SELECT COUNT(*) FROM results"), kTrials);
  EXPECT_EQ(Count(db,
                  "SELECT COUNT(*) FROM work_items w WHERE candidates != (SELECT COUNT(*) "
                  "FROM results r WHERE r.item_key = w.key)"),
            0);

  // The load spread: all three served before the kill, the survivors took the rest.
  std::map<std::string, std::int64_t> per_endpoint = ItemsPerEndpoint(db);
  std::int64_t total = 0;
  for (const auto& [endpoint, items] : per_endpoint) {
    EXPECT_TRUE(endpoint == EndpointOf(*a) || endpoint == EndpointOf(*b) ||
                endpoint == EndpointOf(*c))
        << "unknown endpoint " << endpoint;
    total += items;
  }
  EXPECT_EQ(total, kItems);
  // b can gain only items whose whole stream it had sent before stopping and that graspctl was
  // still recording when the count above was read: at most one per job.
  EXPECT_GE(per_endpoint[EndpointOf(*b)], b_done_at_stop);
  EXPECT_LE(per_endpoint[EndpointOf(*b)], b_done_at_stop + kJobs)
      << "a stopped server kept working";
  EXPECT_GT(per_endpoint[EndpointOf(*a)], 0);
  EXPECT_GT(per_endpoint[EndpointOf(*c)], 0);
  // The calls b held when it died were retried on the survivors.
  EXPECT_GT(Count(db, "SELECT COUNT(*) FROM work_items WHERE attempts > 1"), 0) << result.err;
}

}  // namespace
}  // namespace graspd::integration
