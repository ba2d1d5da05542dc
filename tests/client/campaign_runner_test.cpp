// Tests of client/campaign_runner.h against in-process fake servers: the stream is recorded
// whole, UNAVAILABLE is retried (elsewhere, with round_robin), partial streams never count, a
// permanent error fails the item, a stop leaves items pending, and every item is recorded
// exactly once. Also the RPC layer (grasp_client.h, health_check.h) on the same fakes.
#include "client/campaign_runner.h"

#include <gtest/gtest.h>

#include <thread>

#include "client/health_check.h"
#include "tests/client/fake_grasp_service.h"
#include "tests/client/test_support.h"

namespace graspd::client {
namespace {

using testing::FakeBehaviour;
using testing::FakeOutcome;
using testing::FakeServer;
using testing::TempDir;

constexpr const char* kCampaign = R"(campaign: runner
seed: 3
objects:
  - {name: ball, sphere: {radius_m: 0.04}}
  - {name: can, cylinder: {radius_m: 0.03, height_m: 0.1}}
  - {name: bad, surface: nonsense}
poses: {count: 2, yaw_rad: [0, 1]}
styles: [{plugin: graspd.style.three_point, max_candidates: 3}, graspd.style.parallel]
friction: [0.5]
)";

// A campaign, its database and a quiet progress sink.
struct Fixture {
  explicit Fixture(const std::string& text = kCampaign) {
    auto spec = std::make_shared<CampaignSpec>(ParseCampaign(YamlValue::Parse(text, "c.yaml"), ""));
    plan = ExpandCampaign(spec);
    store = ResultStore::Open(dir.File("r.sqlite"));
    store->AdoptCampaign(plan, false);
    for (const WorkItem& item : plan.items)
      all.push_back(&item);
    store->RegisterItems(plan, all);
  }
  std::vector<const WorkItem*> Without(const std::string& object) const {
    std::vector<const WorkItem*> items;
    for (const WorkItem* item : all) {
      if (plan.ObjectName(*item) != object) items.push_back(item);
    }
    return items;
  }
  RunStats Run(const std::string& target, const std::vector<const WorkItem*>& items,
               RunnerOptions options = {}, const std::string& token = "") {
    GraspClient client(MakeChannel(ChannelTarget{target, {target}, ""}, TlsFiles{}),
                       CallOptions{30.0, token});
    options.backoff_initial_s = 0.01;
    options.backoff_max_s = 0.05;
    return RunWorkItems(plan, items, client, *store, options, progress, stop);
  }

  TempDir dir;
  CampaignPlan plan;
  std::unique_ptr<ResultStore> store;
  std::vector<const WorkItem*> all;
  ProgressSink progress;
  std::atomic<bool> stop{false};
};

// Number of candidates per item in kCampaign's plan: three_point asks for 3, parallel for 2.
int CandidatesOf(const CampaignPlan& plan, const WorkItem& item) {
  return plan.StyleName(item) == "graspd.style.three_point" ? 3 : 2;
}

// Every outcome of every stream is recorded with the outcome the server decided.
TEST(CampaignRunner, RecordsEveryOutcomeOfTheStream) {
  FakeServer server;
  Fixture f;
  std::vector<const WorkItem*> items = f.Without("bad");
  RunStats stats = f.Run(server.address(), items);
  EXPECT_EQ(stats.done, static_cast<int>(items.size()));
  EXPECT_EQ(stats.failed, 0);
  EXPECT_EQ(stats.retries, 0);
  std::map<std::string, const WorkItem*> by_key;
  int expected_rows = 0;
  for (const WorkItem* item : items) {
    by_key[item->key] = item;
    expected_rows += CandidatesOf(f.plan, *item);
  }
  std::vector<ResultRow> rows = f.store->LoadResults(false);
  ASSERT_EQ(static_cast<int>(rows.size()), expected_rows);
  int held = 0;
  for (const ResultRow& row : rows) {
    const WorkItem& item = *by_key.at(row.item_key);
    EXPECT_EQ(row.object, f.plan.ObjectName(item));
    EXPECT_EQ(row.style, f.plan.StyleName(item));
    EXPECT_EQ(row.pose_id, item.pose_index);
    EXPECT_EQ(row.friction, 0.5);
    const bool expect_held = FakeOutcome(item.seed, row.candidate_index) == v1::OUTCOME_HELD;
    EXPECT_EQ(row.outcome, expect_held ? "HELD" : "SLIPPED");
    held += expect_held;
    EXPECT_EQ(row.metrics["epsilon_l1"], 0.2);  // the trial's metric
    EXPECT_NEAR(row.metrics["plan.epsilon_l1"].get<double>(), 0.1 + 0.01 * row.candidate_index,
                1e-12);  // the plan's metric, prefixed
    EXPECT_FALSE(row.trajectory_json.has_value());
  }
  EXPECT_EQ(stats.held, held);
  for (const WorkItem* item : items)
    EXPECT_EQ(server.service().completed_by_seed()[item->seed], 1);
  // The request carried the item's friction, pose and seed.
  EXPECT_EQ(server.service().last_request().protocol().friction_coefficient(), 0.5);
}

// UNAVAILABLE before any event is retried with backoff until the call succeeds.
TEST(CampaignRunner, RetriesUnavailable) {
  FakeBehaviour behaviour;
  behaviour.unavailable_first_calls_per_seed = 2;
  FakeServer server(behaviour);
  Fixture f;
  std::vector<const WorkItem*> items = f.Without("bad");
  RunStats stats = f.Run(server.address(), items);
  EXPECT_EQ(stats.done, static_cast<int>(items.size()));
  EXPECT_EQ(stats.retries, 2 * static_cast<int>(items.size()));
  for (const StoredItem& item : f.store->LoadItems()) {
    if (item.object != "bad") {
      EXPECT_EQ(item.attempts, 3);
    }
  }
}

// With one replica gone (connection refused) and one refusing every call (shutting down),
// round_robin moves retries to the third: all items finish, each recorded exactly once, all
// served by the healthy replica.
TEST(CampaignRunner, RetriesElsewhereWhenReplicasAreDown) {
  std::string gone_address;
  {
    FakeServer gone;
    gone_address = gone.address();
  }
  FakeBehaviour down;
  down.always_unavailable = true;
  FakeServer refusing(down);
  FakeServer healthy;
  Fixture f;
  std::vector<const WorkItem*> items = f.Without("bad");
  RunnerOptions options;
  options.jobs = 3;
  RunStats stats = f.Run(
      "ipv4:" + gone_address + "," + refusing.address() + "," + healthy.address(), items, options);
  EXPECT_EQ(stats.done, static_cast<int>(items.size()));
  EXPECT_EQ(stats.failed, 0);
  EXPECT_GT(refusing.service().evaluate_calls(), 0);  // round_robin did send some there
  for (const WorkItem* item : items)
    EXPECT_EQ(healthy.service().completed_by_seed()[item->seed], 1);
  for (const StoredItem& item : f.store->LoadItems()) {
    if (item.status == "done") {
      EXPECT_NE(item.attempts, 0);
    }
  }
}

// A stream broken after one outcome is retried whole; its partial outcome is not recorded.
TEST(CampaignRunner, BrokenStreamsAreNeverRecordedTwice) {
  FakeBehaviour behaviour;
  behaviour.break_stream_after_outcomes = 1;
  FakeServer server(behaviour);
  Fixture f;
  std::vector<const WorkItem*> items = f.Without("bad");
  RunStats stats = f.Run(server.address(), items);
  EXPECT_EQ(stats.done, static_cast<int>(items.size()));
  EXPECT_EQ(stats.retries, static_cast<int>(items.size()));
  std::map<std::string, int> rows_per_item;
  for (const ResultRow& row : f.store->LoadResults(false))
    ++rows_per_item[row.item_key];
  for (const WorkItem* item : items) {
    EXPECT_EQ(rows_per_item[item->key], CandidatesOf(f.plan, *item)) << item->key;
  }
}

// INVALID_ARGUMENT is not retried: the item fails with the status, the others finish.
TEST(CampaignRunner, PermanentErrorsFailTheItem) {
  FakeBehaviour behaviour;
  behaviour.invalid_objects = {"bad"};
  FakeServer server(behaviour);
  Fixture f;
  RunStats stats = f.Run(server.address(), f.all);
  const int bad_items = 4;  // 2 poses x 2 styles
  EXPECT_EQ(stats.failed, bad_items);
  EXPECT_EQ(stats.done, static_cast<int>(f.all.size()) - bad_items);
  EXPECT_EQ(server.service().evaluate_calls(), static_cast<int>(f.all.size()));  // no retries
  ASSERT_EQ(stats.failures.size(), static_cast<std::size_t>(bad_items));
  EXPECT_EQ(stats.failures[0].object, "bad");
  EXPECT_NE(stats.failures[0].error.find("INVALID_ARGUMENT: object.parametric"), std::string::npos)
      << stats.failures[0].error;
  for (const StoredItem& item : f.store->LoadItems()) {
    EXPECT_EQ(item.status, item.object == "bad" ? "failed" : "done");
  }
}

// A server that never comes back: at most max_attempts calls per item, then failed.
TEST(CampaignRunner, GivesUpAfterMaxAttempts) {
  FakeBehaviour down;
  down.always_unavailable = true;
  FakeServer server(down);
  Fixture f;
  std::vector<const WorkItem*> items = {f.all[0], f.all[1]};
  RunnerOptions options;
  options.max_attempts = 3;
  RunStats stats = f.Run(server.address(), items, options);
  EXPECT_EQ(stats.failed, 2);
  EXPECT_EQ(server.service().evaluate_calls(), 6);
  EXPECT_EQ(f.store->LoadItems()[0].status, "failed");
  EXPECT_EQ(f.store->LoadItems()[0].attempts, 3);
  EXPECT_NE(f.store->LoadItems()[0].error.find("UNAVAILABLE"), std::string::npos);
}

// Resuming runs only what is not done; in the end every item was completed exactly once.
TEST(CampaignRunner, ResumeRunsOnlyWhatIsLeft) {
  FakeServer server;
  Fixture f;
  std::vector<const WorkItem*> items = f.Without("bad");
  std::vector<const WorkItem*> first_half(items.begin(), items.begin() + items.size() / 2);
  f.Run(server.address(), first_half);
  std::set<std::string> done = f.store->DoneKeys();
  EXPECT_EQ(done.size(), first_half.size());
  std::vector<const WorkItem*> rest;
  for (const WorkItem* item : items) {
    if (!done.count(item->key)) rest.push_back(item);
  }
  RunStats second = f.Run(server.address(), rest);
  EXPECT_EQ(second.done, static_cast<int>(rest.size()));
  for (const WorkItem* item : items)
    EXPECT_EQ(server.service().completed_by_seed()[item->seed], 1);
}

// A stop request cancels calls in flight and leaves their items pending, with no rows.
TEST(CampaignRunner, StopLeavesUnfinishedItemsPending) {
  FakeBehaviour slow;
  slow.delay_ms_per_candidate = 150;
  FakeServer server(slow);
  Fixture f;
  std::vector<const WorkItem*> items = f.Without("bad");
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    f.stop = true;
  });
  RunnerOptions options;
  options.jobs = 2;
  auto start = std::chrono::steady_clock::now();
  RunStats stats = f.Run(server.address(), items, options);
  stopper.join();
  EXPECT_TRUE(stats.interrupted);
  // Each item takes >= 300 ms, so none finished before the stop at 200 ms.
  EXPECT_LT(stats.done, static_cast<int>(items.size()));
  EXPECT_EQ(stats.failed, 0);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
  int pending = 0;
  for (const StoredItem& item : f.store->LoadItems())
    pending += item.status == "pending";
  EXPECT_GT(pending, 0);
  std::set<std::string> done = f.store->DoneKeys();
  for (const ResultRow& row : f.store->LoadResults(false))
    EXPECT_TRUE(done.count(row.item_key));
}

// Styles that find nothing are a finished item with no rows and the server's reason.
TEST(CampaignRunner, EmptyPlansAreDoneWithTheirReason) {
  FakeBehaviour behaviour;
  behaviour.empty_plan_objects = {"ball"};
  FakeServer server(behaviour);
  Fixture f;
  f.Run(server.address(), {f.all[0]});
  StoredItem item = f.store->LoadItems()[0];
  EXPECT_EQ(item.status, "done");
  EXPECT_EQ(item.candidates, 0);
  EXPECT_EQ(item.plan_note, "fake: no antipodal pair on this object");
  EXPECT_EQ(f.store->CountResults(), 0);
}

// Trajectories are stored when the campaign asks for them.
TEST(CampaignRunner, StoresTrajectoriesWhenAsked) {
  FakeServer server;
  Fixture f(std::string(kCampaign) + "trajectory: {rate_hz: 50}\n");
  f.Run(server.address(), {f.all[0]});
  std::vector<ResultRow> rows = f.store->LoadResults(true);
  ASSERT_FALSE(rows.empty());
  ASSERT_TRUE(rows[0].trajectory_json.has_value());
  EXPECT_NE(rows[0].trajectory_json->find("\"contact_count\":3"), std::string::npos);
  EXPECT_EQ(server.service().last_request().trajectory_rate_hz(), 50.0);
}

// The bearer token travels as `authorization: Bearer TOKEN`; without it the item fails.
TEST(CampaignRunner, SendsTheBearerToken) {
  FakeBehaviour behaviour;
  behaviour.required_token = "s3cret";
  FakeServer server(behaviour);
  Fixture f;
  RunStats refused = f.Run(server.address(), {f.all[0]});
  EXPECT_EQ(refused.failed, 1);
  EXPECT_NE(refused.failures[0].error.find("UNAUTHENTICATED"), std::string::npos);
  RunStats served = f.Run(server.address(), {f.all[0]}, {}, "s3cret");
  EXPECT_EQ(served.done, 1);
  EXPECT_EQ(server.service().last_authorization(), "Bearer s3cret");
}

// grpc.health.v1 through the hand-encoded client: SERVING, NOT_SERVING, and a dead port.
TEST(HealthCheck, ReadsServingStatus) {
  FakeServer server;
  auto channel = MakeChannel(ChannelTarget{server.address(), {}, ""}, TlsFiles{});
  HealthReport report = CheckHealth(channel, CallOptions{5.0, ""});
  EXPECT_TRUE(report.status.ok()) << FormatStatus(report.status);
  EXPECT_EQ(report.serving, ServingStatus::kServing);
  server.SetServing(false);
  EXPECT_EQ(CheckHealth(channel, CallOptions{5.0, ""}).serving, ServingStatus::kNotServing);
  EXPECT_EQ(CheckHealth(channel, CallOptions{5.0, ""}, "no.such.Service").status.error_code(),
            grpc::StatusCode::NOT_FOUND);
  const std::string address = server.address();
  server.Shutdown();
  auto dead = MakeChannel(ChannelTarget{address, {}, ""}, TlsFiles{});
  EXPECT_EQ(CheckHealth(dead, CallOptions{2.0, ""}).status.error_code(),
            grpc::StatusCode::UNAVAILABLE);
}

// The unary RPCs pass requests and statuses through unchanged.
TEST(GraspClient, UnaryCalls) {
  FakeServer server;
  GraspClient client(MakeChannel(ChannelTarget{server.address(), {}, ""}, TlsFiles{}),
                     CallOptions{5.0, ""});
  v1::ListPluginsResponse plugins;
  ASSERT_TRUE(client.ListPlugins(&plugins).ok());
  EXPECT_EQ(plugins.plugins_size(), 3);
  v1::PlanGraspsRequest plan_request;
  v1::PlanGraspsResponse plan_response;
  grpc::Status status = client.PlanGrasps(plan_request, &plan_response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(FormatStatus(status), "INVALID_ARGUMENT: styles: at least one");
  v1::GetHandKinematicsRequest kinematics;
  for (int i = 0; i < 3; ++i)
    kinematics.mutable_joints()->add_proximal_rad(0.1);
  v1::GetHandKinematicsResponse fingers;
  ASSERT_TRUE(client.GetHandKinematics(kinematics, &fingers).ok());
  EXPECT_EQ(fingers.fingers_size(), 3);
}

}  // namespace
}  // namespace graspd::client
