// End-to-end tests of the graspctl executable against fake_graspd (a GraspService stand-in
// that keeps graspd's start-up contract): exit codes, the local server, JSON output, and
// campaigns that are killed (client, then a server) and resume to the complete result set.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "client/local_server.h"
#include "client/sqlite.h"
#include "tests/client/graspctl_process.h"
#include "tests/client/test_support.h"

namespace graspd::client {
namespace {

using nlohmann::json;
using testing::ReadText;
using testing::TempDir;

const std::string kQuickstart =
    std::string(GRASPD_SOURCE_DIR) + "/examples/campaigns/quickstart.yaml";
constexpr int kQuickstartItems = 18;
constexpr int kQuickstartTrials = 36;  // 2 candidates per item from the fake

using Result = testing::GraspctlResult;

pid_t Spawn(const TempDir& dir, const std::vector<std::string>& args) {
  return testing::SpawnGraspctl(GRASPCTL, FAKE_GRASPD, dir, args);
}

Result Finish(const TempDir& dir, pid_t pid) {
  return testing::FinishGraspctl(dir, pid);
}

Result Graspctl(const TempDir& dir, const std::vector<std::string>& args) {
  return Finish(dir, Spawn(dir, args));
}

int64_t Count(const std::string& db, const std::string& sql) {
  SqliteDatabase database(db, false);
  SqliteStatement statement(database, sql);
  return statement.Step() ? statement.Int(0) : -1;
}

// Waits until `db` has at least `items` done items; false on timeout.
bool WaitForDone(const std::string& db, int items, double timeout_s) {
  auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < until) {
    if (std::filesystem::exists(db)) {
      try {
        if (Count(db, "SELECT COUNT(*) FROM work_items WHERE status = 'done'") >= items) {
          return true;
        }
      } catch (const SqliteError&) {
        // The schema may not exist yet.
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

// The CSV export without its first line, sorted: comparable between runs.
std::vector<std::string> SortedRows(const std::string& csv) {
  std::vector<std::string> lines;
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line))
    lines.push_back(line);
  std::sort(lines.begin(), lines.end());
  return lines;
}

// True once `pid` no longer runs (gone, or a zombie waiting for its reaper).
bool ProcessGone(pid_t pid) {
  std::string stat = ReadText("/proc/" + std::to_string(pid) + "/stat");
  if (stat.empty()) return true;
  auto close = stat.rfind(')');
  return close != std::string::npos && close + 2 < stat.size() && stat[close + 2] == 'Z';
}

// --help on graspctl and every subcommand exits 0 and lists the exit codes.
TEST(Graspctl, HelpForEverySubcommand) {
  TempDir dir;
  for (const char* command : {"", "health", "plugins", "upload", "plan", "evaluate", "kinematics",
                              "campaign", "export", "merge", "summary"}) {
    SCOPED_TRACE(command);
    std::vector<std::string> args;
    if (*command) args.push_back(command);
    args.push_back("--help");
    Result result = Graspctl(dir, args);
    EXPECT_EQ(result.exit_code, 0) << result.err;
    EXPECT_NE(result.out.find("Exit codes:"), std::string::npos) << result.out;
  }
}

// Usage errors exit 1: no subcommand, an unknown flag, a bad campaign file (naming the line).
TEST(Graspctl, UsageErrorsExitOne) {
  TempDir dir;
  EXPECT_EQ(Graspctl(dir, {}).exit_code, 1);
  EXPECT_EQ(Graspctl(dir, {"plugins", "--no-such-flag"}).exit_code, 1);
  EXPECT_EQ(Graspctl(dir, {"campaign"}).exit_code, 1);
  dir.Write("bad.yaml", "campaign: x\nobjects: [{sphere: {radius_m: big}}]\nstyles: [s]\n");
  Result bad = Graspctl(dir, {"campaign", "bad.yaml"});
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("bad.yaml:2:"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("objects[0].sphere.radius_m: expected a number"), std::string::npos)
      << bad.err;
  EXPECT_EQ(Graspctl(dir, {"campaign", kQuickstart, "--shard", "2/2", "--dry-run"}).exit_code, 1);
  EXPECT_EQ(Graspctl(dir, {"plan", "--primitive", "sphere:radius_m=1", "--surface", "x"}).exit_code,
            1);
}

// An unreachable server is an RPC error: exit 2 with the gRPC status printed.
TEST(Graspctl, RpcErrorsExitTwoWithTheStatus) {
  TempDir dir;
  std::string address;
  {
    LocalServerOptions options;
    options.binary = FAKE_GRASPD;
    LocalServer server(options);
    address = server.address();
  }
  Result result = Graspctl(dir, {"plugins", "--server", address, "--timeout", "2"});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("ListPlugins failed: UNAVAILABLE"), std::string::npos) << result.err;
  Result health = Graspctl(dir, {"health", "--server", address});
  EXPECT_EQ(health.exit_code, 2);
  EXPECT_NE(health.out.find("UNAVAILABLE"), std::string::npos) << health.out;
}

// A missing graspd is exit 4, naming where graspctl looked.
TEST(Graspctl, MissingLocalServerExitsFour) {
  TempDir dir;
  Result result = Graspctl(dir, {"plugins", "--graspd", "/nonexistent/graspd"});
  EXPECT_EQ(result.exit_code, 4);
  EXPECT_NE(result.err.find("/nonexistent/graspd"), std::string::npos) << result.err;
}

// With no --server graspctl starts a local graspd: health, plugins and evaluate work through it.
TEST(Graspctl, SingleRpcsThroughALocalServer) {
  TempDir dir;
  Result health = Graspctl(dir, {"health", "--json"});
  ASSERT_EQ(health.exit_code, 0) << health.err;
  json health_json = json::parse(health.out);
  EXPECT_EQ(health_json["servers"][0]["status"], "SERVING");
  EXPECT_NE(health.err.find("started a local graspd"), std::string::npos);

  Result plugins = Graspctl(dir, {"plugins", "--json"});
  ASSERT_EQ(plugins.exit_code, 0) << plugins.err;
  EXPECT_EQ(json::parse(plugins.out)["plugins"].size(), 3u);

  Result evaluate = Graspctl(dir, {"evaluate", "--primitive", "sphere:radius_m=0.04", "--style",
                                   "graspd.style.parallel:max_candidates=3", "--json", "-q"});
  ASSERT_EQ(evaluate.exit_code, 0) << evaluate.err;
  std::istringstream lines(evaluate.out);
  int outcomes = 0;
  json last;
  for (std::string line; std::getline(lines, line);) {
    last = json::parse(line);
    outcomes += last.contains("outcome");
  }
  EXPECT_EQ(outcomes, 3);
  EXPECT_EQ(last["done"]["candidates"], 3);
  EXPECT_TRUE(evaluate.err.empty()) << evaluate.err;  // -q

  Result upload = Graspctl(dir, {"upload", "--primitive", "box:size_m=[0.05,0.05,0.05]"});
  EXPECT_EQ(upload.exit_code, 0) << upload.err;
  EXPECT_NE(upload.out.find("object_id"), std::string::npos);
  Result kinematics = Graspctl(dir, {"kinematics", "--proximal", "0.1,0.2,0.3", "--json"});
  EXPECT_EQ(kinematics.exit_code, 0) << kinematics.err;
}

// The bearer token reaches the server; without it the server refuses (exit 2, UNAUTHENTICATED).
TEST(Graspctl, SendsTheToken) {
  TempDir dir;
  Result refused = Graspctl(dir, {"plugins", "--graspd-arg=--fake-token", "--graspd-arg=abc"});
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("UNAUTHENTICATED"), std::string::npos) << refused.err;
  Result served =
      Graspctl(dir, {"plugins", "--token", "abc", "--graspd-arg=--fake-token", "--graspd-arg=abc"});
  EXPECT_EQ(served.exit_code, 0) << served.err;
  dir.Write("token", "abc\n");
  Result from_file = Graspctl(dir, {"plugins", "--token-file", dir.File("token"),
                                    "--graspd-arg=--fake-token", "--graspd-arg=abc"});
  EXPECT_EQ(from_file.exit_code, 0) << from_file.err;
  EXPECT_EQ(Graspctl(dir, {"plugins", "--token", "x", "--token-file", dir.File("token")}).exit_code,
            1);
}

// The quickstart campaign runs against a local server, prints its summary and exports.
TEST(Graspctl, RunsTheQuickstartCampaign) {
  TempDir dir;
  Result result =
      Graspctl(dir, {"campaign", kQuickstart, "--csv", "out.csv", "--json", "out.json"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("table1_plane"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("graspd.style.base_plane"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("total: 18 items (0 failed"), std::string::npos) << result.out;
  EXPECT_EQ(SortedRows(ReadText(dir.File("out.csv"))).size(), size_t(kQuickstartTrials));
  json exported = json::parse(ReadText(dir.File("out.json")));
  EXPECT_EQ(exported["campaign"]["name"], "quickstart");
  EXPECT_EQ(exported["items"].size(), size_t(kQuickstartItems));
  EXPECT_EQ(exported["summary"].size(), size_t(kQuickstartItems));  // 6 objects x 3 styles
  // The default database is the file's stem in the current folder; a re-run does nothing.
  EXPECT_EQ(Count(dir.File("quickstart.sqlite"), "SELECT COUNT(*) FROM results"),
            kQuickstartTrials);
  Result again = Graspctl(dir, {"campaign", kQuickstart});
  EXPECT_EQ(again.exit_code, 0);
  EXPECT_NE(again.err.find("18 done before, 0 to run"), std::string::npos) << again.err;
  EXPECT_EQ(again.err.find("started a local graspd"), std::string::npos);  // none needed
  // export and summary read the database on their own.
  Result csv = Graspctl(dir, {"export", "quickstart.sqlite"});
  EXPECT_EQ(csv.exit_code, 0);
  EXPECT_EQ(SortedRows(csv.out), SortedRows(ReadText(dir.File("out.csv"))));
  Result summary = Graspctl(dir, {"summary", "quickstart.sqlite", "--json"});
  EXPECT_EQ(json::parse(summary.out)["summary"][0]["trials"], 2);
}

// Items the server rejects make the campaign end with exit 3, listing them.
TEST(Graspctl, FailedItemsExitThree) {
  TempDir dir;
  Result result = Graspctl(dir, {"campaign", kQuickstart, "--graspd-arg=--fake-invalid-object",
                                 "--graspd-arg=table1_plane", "--progress", "lines"});
  EXPECT_EQ(result.exit_code, 3) << result.err;
  EXPECT_NE(result.err.find("failed: table1_plane / graspd.style.three_point"), std::string::npos)
      << result.err;
  EXPECT_NE(result.err.find("INVALID_ARGUMENT"), std::string::npos);
  EXPECT_NE(result.out.find("18 items (3 failed"), std::string::npos) << result.out;
  // Re-running retries only the failed items (here against a server that accepts them).
  Result retry = Graspctl(dir, {"campaign", kQuickstart});
  EXPECT_EQ(retry.exit_code, 0) << retry.err;
  EXPECT_NE(retry.err.find("15 done before, 3 to run"), std::string::npos) << retry.err;
}

// Another campaign file against the same database is refused (exit 5) unless --force.
TEST(Graspctl, RefusesAnotherCampaignInTheDatabase) {
  TempDir dir;
  ASSERT_EQ(Graspctl(dir, {"campaign", kQuickstart, "--db", "r.sqlite", "-q"}).exit_code, 0);
  std::string other = ReadText(kQuickstart);
  other.replace(other.find("friction: [0.8]"), 15, "friction: [0.8, 0.5]");
  dir.Write("other.yaml", other);
  Result refused = Graspctl(dir, {"campaign", "other.yaml", "--db", "r.sqlite"});
  EXPECT_EQ(refused.exit_code, 5);
  EXPECT_NE(refused.err.find("holds campaign 'quickstart'"), std::string::npos) << refused.err;
  Result forced = Graspctl(dir, {"campaign", "other.yaml", "--db", "r.sqlite", "--force"});
  EXPECT_EQ(forced.exit_code, 0) << forced.err;
  // The mu 0.8 items are shared work: only the 18 new mu 0.5 items ran.
  EXPECT_NE(forced.err.find("18 done before, 18 to run"), std::string::npos) << forced.err;
}

// kill -9 of graspctl mid-campaign: the local graspd goes too, and re-running resumes to the
// same complete result set as an uninterrupted run, each item exactly once.
TEST(Graspctl, ResumesAfterTheClientIsKilled) {
  TempDir reference_dir;
  ASSERT_EQ(Graspctl(reference_dir, {"campaign", kQuickstart, "--csv", "all.csv", "-q"}).exit_code,
            0);
  const std::vector<std::string> reference = SortedRows(ReadText(reference_dir.File("all.csv")));
  ASSERT_EQ(reference.size(), size_t(kQuickstartTrials));

  TempDir dir;
  const std::string db = dir.File("quickstart.sqlite");
  pid_t client = Spawn(dir, {"campaign", kQuickstart, "--jobs", "2", "--progress", "lines",
                             "--graspd-arg=--fake-delay-ms", "--graspd-arg=100"});
  ASSERT_TRUE(WaitForDone(db, 4, 30.0)) << ReadText(dir.File("stderr.txt"));
  kill(client, SIGKILL);
  Result killed = Finish(dir, client);
  EXPECT_EQ(killed.exit_code, 128 + SIGKILL);
  const int64_t done_at_kill = Count(db, "SELECT COUNT(*) FROM work_items WHERE status='done'");
  EXPECT_LT(done_at_kill, kQuickstartItems) << "the campaign finished before the kill";
  // The local graspd was told to stop when its parent died (PR_SET_PDEATHSIG).
  auto pid_at = killed.err.find("(pid ");
  ASSERT_NE(pid_at, std::string::npos) << killed.err;
  pid_t server = std::stoi(killed.err.substr(pid_at + 5));
  auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!ProcessGone(server) && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_TRUE(ProcessGone(server)) << "graspd " << server << " outlived graspctl";

  Result resumed = Graspctl(dir, {"campaign", kQuickstart, "--csv", "all.csv"});
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find(std::to_string(done_at_kill) + " done before"), std::string::npos)
      << resumed.err;
  EXPECT_EQ(SortedRows(ReadText(dir.File("all.csv"))), reference);
  EXPECT_EQ(Count(db, "SELECT COUNT(*) FROM work_items WHERE status='done'"), kQuickstartItems);
  EXPECT_EQ(Count(db,
                  "SELECT COUNT(*) FROM (SELECT item_key FROM results GROUP BY item_key "
                  "HAVING COUNT(*) != 2)"),
            0);
}

// kill -9 of one of two servers mid-campaign: its items are retried on the other and the
// campaign completes with every item exactly once.
TEST(Graspctl, SurvivesAServerKilledMidCampaign) {
  LocalServerOptions options;
  options.binary = FAKE_GRASPD;
  options.extra_args = {"--fake-delay-ms", "40"};
  LocalServer doomed(options);
  LocalServer survivor(options);
  TempDir dir;
  const std::string db = dir.File("quickstart.sqlite");
  pid_t client =
      Spawn(dir, {"campaign", kQuickstart, "--server", doomed.address() + "," + survivor.address(),
                  "--jobs", "4", "--progress", "lines"});
  ASSERT_TRUE(WaitForDone(db, 3, 30.0)) << ReadText(dir.File("stderr.txt"));
  kill(doomed.pid(), SIGKILL);
  Result result = Finish(dir, client);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(Count(db, "SELECT COUNT(*) FROM work_items WHERE status='done'"), kQuickstartItems);
  EXPECT_EQ(Count(db, "SELECT COUNT(*) FROM results"), kQuickstartTrials);
}

// Ctrl-C stops a campaign cleanly: exit 130, finished items kept, the rest pending; a re-run
// completes it.
TEST(Graspctl, InterruptStopsCleanlyAndResumes) {
  TempDir dir;
  const std::string db = dir.File("quickstart.sqlite");
  pid_t client = Spawn(dir, {"campaign", kQuickstart, "--jobs", "2", "--graspd-arg=--fake-delay-ms",
                             "--graspd-arg=100"});
  ASSERT_TRUE(WaitForDone(db, 2, 30.0)) << ReadText(dir.File("stderr.txt"));
  kill(client, SIGINT);
  Result stopped = Finish(dir, client);
  EXPECT_EQ(stopped.exit_code, 130) << stopped.err;
  EXPECT_NE(stopped.err.find("still pending"), std::string::npos) << stopped.err;
  EXPECT_GT(Count(db, "SELECT COUNT(*) FROM work_items WHERE status = 'pending'"), 0);
  EXPECT_EQ(Count(db, "SELECT COUNT(*) FROM work_items WHERE status = 'failed'"), 0);
  Result resumed = Graspctl(dir, {"campaign", kQuickstart, "-q"});
  EXPECT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(Count(db, "SELECT COUNT(*) FROM results"), kQuickstartTrials);
}

// A dns:/// name is resolved by gRPC and balanced over every address it yields.
TEST(Graspctl, DnsTargets) {
  LocalServerOptions options;
  options.binary = FAKE_GRASPD;
  LocalServer server(options);
  const std::string port = server.address().substr(server.address().rfind(':') + 1);
  TempDir dir;
  Result result = Graspctl(dir, {"plugins", "--server", "dns:///localhost:" + port});
  EXPECT_EQ(result.exit_code, 0) << result.err;
}

// --shard i/N splits the campaign: the shards' databases together hold every item once.
TEST(Graspctl, ShardsSplitTheCampaign) {
  TempDir dir;
  std::multiset<std::string> keys;
  for (int shard = 0; shard < 3; ++shard) {
    const std::string db = "s" + std::to_string(shard) + ".sqlite";
    Result result = Graspctl(dir, {"campaign", kQuickstart, "--shard", std::to_string(shard) + "/3",
                                   "--db", db, "-q", "--no-summary"});
    ASSERT_EQ(result.exit_code, 0) << result.err;
    EXPECT_EQ(Count(dir.File(db), "SELECT COUNT(*) FROM work_items"), kQuickstartItems / 3);
    SqliteDatabase database(dir.File(db), false);
    SqliteStatement select(database, "SELECT key FROM work_items WHERE status = 'done'");
    while (select.Step())
      keys.insert(select.Text(0));
  }
  EXPECT_EQ(keys.size(), size_t(kQuickstartItems));
  EXPECT_EQ(std::set<std::string>(keys.begin(), keys.end()).size(), size_t(kQuickstartItems));
  // merge joins them into one database with every result once (a glob may catch the output).
  Result merged =
      Graspctl(dir, {"merge", "all.sqlite", "s0.sqlite", "s1.sqlite", "s2.sqlite", "all.sqlite"});
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  EXPECT_EQ(Count(dir.File("all.sqlite"), "SELECT COUNT(*) FROM results"), kQuickstartTrials);
  EXPECT_EQ(Count(dir.File("all.sqlite"), "SELECT COUNT(*) FROM work_items WHERE status='done'"),
            kQuickstartItems);
  Result dry = Graspctl(dir, {"campaign", kQuickstart, "--dry-run"});
  EXPECT_EQ(dry.exit_code, 0);
  for (const std::string& key : keys)
    EXPECT_NE(dry.out.find(key), std::string::npos);
}

constexpr const char* kOneBox = R"(campaign: c
objects: [{name: b, box: {size_m: [0.05, 0.07, 0.09]}}]
styles: [graspd.style.three_point]
)";

// A campaign refused before it runs (a misspelt style, no graspd to start) leaves no database
// behind: once the file is fixed, the same command runs, no --force needed.
TEST(Graspctl, RefusedCampaignLeavesNoDatabase) {
  TempDir dir;
  std::string typo = kOneBox;
  typo.replace(typo.find("three_point"), 11, "thre_point");
  dir.Write("c.yaml", typo);
  Result misspelt = Graspctl(dir, {"campaign", "c.yaml"});
  EXPECT_EQ(misspelt.exit_code, 1);
  EXPECT_NE(misspelt.err.find("c.yaml:3:10: styles[0]: style 'graspd.style.thre_point' is not a "
                              "grasp-style plugin of the server; it has: graspd.style.base_plane"),
            std::string::npos)
      << misspelt.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("c.sqlite")));
  dir.Write("c.yaml", kOneBox);
  Result no_graspd = Graspctl(dir, {"campaign", "c.yaml", "--graspd", "/nonexistent/graspd"});
  EXPECT_EQ(no_graspd.exit_code, 4) << no_graspd.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("c.sqlite")));
  Result fixed = Graspctl(dir, {"campaign", "c.yaml", "-q"});
  EXPECT_EQ(fixed.exit_code, 0) << fixed.err;
  EXPECT_EQ(Count(dir.File("c.sqlite"), "SELECT COUNT(*) FROM work_items WHERE status='done'"), 1);
}

// An option the plugin does not have is refused up front (it would fail every item), naming
// the key, where it is and the options the plugin has.
TEST(Graspctl, RefusesUnknownPluginOptions) {
  TempDir dir;
  dir.Write("c.yaml", R"(campaign: c
objects: [{name: b, box: {size_m: [0.05, 0.07, 0.09]}}]
styles:
  - {plugin: graspd.style.parallel, options: {clearance_m: 0.02, clearence_m: 0.01}}
)");
  Result refused = Graspctl(dir, {"campaign", "c.yaml"});
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.err.find("c.yaml:4:79: styles[0].options.clearence_m: graspd.style.parallel "
                             "has no option 'clearence_m'; it has: clearance_m"),
            std::string::npos)
      << refused.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("c.sqlite")));
  dir.Write("c.yaml", R"(campaign: c
objects: [{name: b, box: {size_m: [0.05, 0.07, 0.09]}}]
styles:
  - {plugin: graspd.style.parallel, options: {clearance_m: 0.02}}
)");
  EXPECT_EQ(Graspctl(dir, {"campaign", "c.yaml", "-q"}).exit_code, 0);
}

// Ctrl-C on a re-run that only retries earlier failures ends as a stop (130, resumable), not
// as a campaign with failures; the stale errors are listed as the earlier run's.
TEST(Graspctl, InterruptedRetryOfFailuresExitsInterrupted) {
  TempDir dir;
  const std::string db = dir.File("quickstart.sqlite");
  Result first = Graspctl(dir, {"campaign", kQuickstart, "-q", "--graspd-arg=--fake-invalid-object",
                                "--graspd-arg=table1_plane"});
  ASSERT_EQ(first.exit_code, 3) << first.err;
  const int done_before = kQuickstartItems - 3;
  pid_t client = Spawn(dir, {"campaign", kQuickstart, "--jobs", "1", "--progress", "none",
                             "--graspd-arg=--fake-delay-ms", "--graspd-arg=300"});
  ASSERT_TRUE(WaitForDone(db, done_before + 1, 30.0)) << ReadText(dir.File("stderr.txt"));
  kill(client, SIGINT);
  Result stopped = Finish(dir, client);
  ASSERT_LT(Count(db, "SELECT COUNT(*) FROM work_items WHERE status = 'done'"), kQuickstartItems)
      << "the re-run finished before the stop";
  EXPECT_EQ(stopped.exit_code, 130) << stopped.err;
  EXPECT_NE(stopped.err.find("run the same command again to resume"), std::string::npos)
      << stopped.err;
  EXPECT_NE(stopped.err.find("failed in an earlier run, not retried in this one: table1_plane"),
            std::string::npos)
      << stopped.err;
  EXPECT_EQ(stopped.err.find("graspctl: failed: "), std::string::npos) << stopped.err;
  Result resumed = Graspctl(dir, {"campaign", kQuickstart, "-q"});
  EXPECT_EQ(resumed.exit_code, 0) << resumed.err;
}

// summary, export and report only read: another program's SQLite file or an empty file is
// refused (exit 5) and left exactly as it was, and a results database too.
TEST(Graspctl, ReadOnlyCommandsChangeNoFile) {
  TempDir dir;
  {
    SqliteDatabase other(dir.File("other.sqlite"), true);
    other.Execute("CREATE TABLE birds(name TEXT); INSERT INTO birds VALUES ('robin');");
  }
  dir.Write("empty.sqlite", "");
  const std::string other_before = ReadText(dir.File("other.sqlite"));
  for (const char* command : {"summary", "export", "report"}) {
    SCOPED_TRACE(command);
    Result other = Graspctl(dir, {command, "other.sqlite"});
    EXPECT_EQ(other.exit_code, 5);
    EXPECT_NE(other.err.find("'other.sqlite' is not a graspctl results database"),
              std::string::npos)
        << other.err;
    Result empty = Graspctl(dir, {command, "empty.sqlite"});
    EXPECT_EQ(empty.exit_code, 5);
    EXPECT_NE(empty.err.find("'empty.sqlite' holds no graspd campaign"), std::string::npos)
        << empty.err;
  }
  EXPECT_EQ(ReadText(dir.File("other.sqlite")), other_before);
  EXPECT_EQ(ReadText(dir.File("empty.sqlite")), "");
  Result into_other = Graspctl(dir, {"campaign", kQuickstart, "--db", "other.sqlite"});
  EXPECT_EQ(into_other.exit_code, 5) << into_other.err;
  EXPECT_EQ(ReadText(dir.File("other.sqlite")), other_before);

  ASSERT_EQ(Graspctl(dir, {"campaign", kQuickstart, "-q", "--no-report"}).exit_code, 0);
  const std::string results_before = ReadText(dir.File("quickstart.sqlite"));
  for (const char* command : {"summary", "export", "report"}) {
    EXPECT_EQ(Graspctl(dir, {command, "quickstart.sqlite"}).exit_code, 0) << command;
  }
  EXPECT_EQ(ReadText(dir.File("quickstart.sqlite")), results_before);
  EXPECT_FALSE(std::filesystem::exists(dir.File("quickstart.sqlite-wal")));
}

// Output paths are checked before the campaign runs (not after it), and two exports cannot
// share stdout.
TEST(Graspctl, ChecksOutputsBeforeRunning) {
  TempDir dir;
  Result bad_csv = Graspctl(
      dir, {"campaign", kQuickstart, "--csv", "/nonexistent/out.csv", "--report", "r.html"});
  EXPECT_EQ(bad_csv.exit_code, 1);
  EXPECT_NE(bad_csv.err.find("--csv '/nonexistent/out.csv': the folder '/nonexistent' does not "
                             "exist"),
            std::string::npos)
      << bad_csv.err;
  EXPECT_EQ(bad_csv.err.find("started a local graspd"), std::string::npos) << bad_csv.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("quickstart.sqlite")));
  Result bad_report = Graspctl(dir, {"campaign", kQuickstart, "--report", "/nonexistent/r.html"});
  EXPECT_EQ(bad_report.exit_code, 1);
  EXPECT_NE(bad_report.err.find("--report '/nonexistent/r.html'"), std::string::npos)
      << bad_report.err;
  Result both = Graspctl(dir, {"campaign", kQuickstart, "--csv", "-", "--json", "-"});
  EXPECT_EQ(both.exit_code, 1);
  EXPECT_NE(both.err.find("both write to stdout"), std::string::npos) << both.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("quickstart.sqlite")));

  ASSERT_EQ(Graspctl(dir, {"campaign", kQuickstart, "-q"}).exit_code, 0);
  Result export_both = Graspctl(dir, {"export", "quickstart.sqlite", "--csv", "-", "--json", "-"});
  EXPECT_EQ(export_both.exit_code, 1);
  EXPECT_NE(export_both.err.find("both write to stdout"), std::string::npos) << export_both.err;
  EXPECT_TRUE(export_both.out.empty());
}

// Two entries of one plugin with different settings stay apart in the CSV and the summary.
TEST(Graspctl, StyleEntriesOfOnePluginStayApart) {
  TempDir dir;
  dir.Write("c.yaml", R"(campaign: c
objects: [{name: b, box: {size_m: [0.05, 0.07, 0.09]}}]
styles:
  - {plugin: graspd.style.three_point, max_candidates: 1}
  - {plugin: graspd.style.three_point, max_candidates: 3}
  - {plugin: graspd.style.parallel, max_candidates: 2, label: side}
)");
  Result run = Graspctl(dir, {"campaign", "c.yaml", "--csv", "out.csv", "-q"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  std::multiset<std::string> styles;
  for (const std::string& row : SortedRows(ReadText(dir.File("out.csv")))) {
    std::vector<std::string> fields;
    std::stringstream split(row);
    for (std::string field; std::getline(split, field, ',');)
      fields.push_back(field);
    ASSERT_GT(fields.size(), 2u);
    styles.insert(fields[2]);
  }
  EXPECT_EQ(styles.count("graspd.style.three_point[max_candidates=1]"), 1u);
  EXPECT_EQ(styles.count("graspd.style.three_point[max_candidates=3]"), 3u);
  EXPECT_EQ(styles.count("side"), 2u);
  json summary = json::parse(Graspctl(dir, {"summary", "c.sqlite", "--json"}).out)["summary"];
  ASSERT_EQ(summary.size(), 3u);
  EXPECT_EQ(summary[0]["trials"], 1);
  EXPECT_EQ(summary[1]["trials"], 3);
}

// An ASCII STL cube of `edge` metres: 12 triangles, outward normals.
std::string CubeStl(double edge) {
  const double h = edge / 2;
  const double v[8][3] = {{-h, -h, -h}, {h, -h, -h}, {h, h, -h}, {-h, h, -h},
                          {-h, -h, h},  {h, -h, h},  {h, h, h},  {-h, h, h}};
  const int faces[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                            {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  std::ostringstream stl;
  stl << "solid cube\n";
  for (const auto& face : faces) {
    stl << "facet normal 0 0 0\nouter loop\n";
    for (int corner : face)
      stl << "vertex " << v[corner][0] << ' ' << v[corner][1] << ' ' << v[corner][2] << '\n';
    stl << "endloop\nendfacet\n";
  }
  stl << "endsolid cube\n";
  return stl.str();
}

// The report finds a campaign's mesh from any folder: the database names the campaign file
// by its absolute path, and mesh paths are relative to that file.
TEST(Graspctl, ReportFromAnotherFolderDrawsMeshes) {
  TempDir dir;
  std::filesystem::create_directories(dir.path() / "campaigns" / "meshes");
  dir.Write("campaigns/meshes/cube.stl", CubeStl(0.06));
  dir.Write("campaigns/c.yaml", R"(campaign: c
objects: [{name: cube, mesh: {file: meshes/cube.stl}, mass_kg: 0.2}]
styles: [{plugin: graspd.style.parallel, max_candidates: 1}]
trajectory: {rate_hz: 30}
)");
  ASSERT_EQ(Graspctl(dir, {"campaign", "campaigns/c.yaml", "--db", "r.sqlite", "-q", "--no-report"})
                .exit_code,
            0);
  TempDir elsewhere;
  Result report = Graspctl(elsewhere, {"report", dir.File("r.sqlite"), "-o", "r.html"});
  ASSERT_EQ(report.exit_code, 0) << report.err;
  const std::string html = ReadText(elsewhere.File("r.html"));
  EXPECT_NE(html.find("\"meshes\":{\"cube\":"), std::string::npos);
  EXPECT_NE(html.find("\"missing_meshes\":{}"), std::string::npos);
  EXPECT_EQ(html.find("is not beside the campaign file"), std::string::npos);
}

// merge checks its inputs before it creates the output: nothing is left behind on a refusal.
TEST(Graspctl, MergeLeavesNoOutputWhenAnInputIsMissing) {
  TempDir dir;
  Result merged = Graspctl(dir, {"merge", "m.sqlite", "nothere.sqlite"});
  EXPECT_EQ(merged.exit_code, 5);
  EXPECT_NE(merged.err.find("no results database at 'nothere.sqlite'"), std::string::npos)
      << merged.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("m.sqlite")));
}

// A misspelt subcommand is named as one.
TEST(Graspctl, NamesAnUnknownSubcommand) {
  TempDir dir;
  Result result = Graspctl(dir, {"bogus"});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.err.find("unknown subcommand 'bogus'"), std::string::npos) << result.err;
}

}  // namespace
}  // namespace graspd::client
