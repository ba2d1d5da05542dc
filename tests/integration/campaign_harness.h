// graspd/tests/integration/campaign_harness.h: runs the graspctl executable against real graspd
// processes, for the resume and scale tests.
//
// The campaign is small enough to finish in seconds and big enough (36 items, 72 lift trials)
// that a kill lands mid-way. Results are compared by what physics decides (key, style,
// candidate, outcome, score, slip distance), never by wall times. Every wait has a timeout and
// nothing asserts on durations.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <set>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "client/local_server.h"
#include "client/sqlite.h"
#include "tests/client/graspctl_process.h"
#include "tests/client/test_support.h"

namespace graspd::integration {

using client::testing::ReadText;
using client::testing::TempDir;

inline constexpr int kItems = 36;   // 3 objects x 6 poses x 2 styles x 1 friction
inline constexpr int kTrials = 72;  // every item yields 2 candidates (checked by the reference)

// Lift trials on closed primitives, fixed seeds: the same outcomes on every run and server.
inline const char* const kCampaign = R"(campaign: resume_test
seed: 7
mode: physics
objects:
  - {name: ball, sphere: {radius_m: 0.035}, mass_kg: 0.2}
  - {name: block, box: {size_m: [0.05, 0.07, 0.09]}, mass_kg: 0.3}
  - {name: can, cylinder: {radius_m: 0.033, height_m: 0.12}, mass_kg: 0.35}
poses: {count: 6, seed: 3, x_m: [-0.005, 0.005], y_m: [-0.005, 0.005], yaw_rad: [0, 6.283185307179586]}
styles:
  - {plugin: graspd.style.three_point, max_candidates: 2}
  - {plugin: graspd.style.base_plane, max_candidates: 2}
friction: [0.8]
protocol:
  lift: {lift_height_m: 0.1, hold_s: 1.0}
)";

using Result = client::testing::GraspctlResult;

// graspctl in `dir`; a local graspd it starts is the real one.
inline pid_t SpawnGraspctl(const TempDir& dir, const std::vector<std::string>& args) {
  return client::testing::SpawnGraspctl(GRASPCTL, GRASPD_BINARY, dir, args);
}

using client::testing::FinishGraspctl;

inline Result RunGraspctl(const TempDir& dir, const std::vector<std::string>& args) {
  return FinishGraspctl(dir, SpawnGraspctl(dir, args));
}

// The campaign command on `dir`'s campaign file and database, plus `extra`.
inline std::vector<std::string> CampaignArgs(const TempDir& dir, std::vector<std::string> extra) {
  std::vector<std::string> args = {"campaign",      dir.Write("campaign.yaml", kCampaign),
                                   "--db",          dir.File("results.sqlite"),
                                   "--no-summary",  "--progress",
                                   "lines",         "--graspd-arg=--workers",
                                   "--graspd-arg=2"};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

inline std::int64_t Count(const std::string& db, const std::string& sql) {
  client::SqliteDatabase database(db, false);
  client::SqliteStatement statement(database, sql);
  return statement.Step() ? statement.Int(0) : -1;
}

inline std::int64_t DoneItems(const std::string& db) {
  return Count(db, "SELECT COUNT(*) FROM work_items WHERE status = 'done'");
}

// Waits until `db` has at least `items` done items; false on timeout.
inline bool WaitForDone(const std::string& db, int items, double timeout_s) {
  auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < until) {
    if (std::filesystem::exists(db)) {
      try {
        if (DoneItems(db) >= items) return true;
      } catch (const client::SqliteError&) {
        // The schema may not exist yet.
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

// What physics decided for every candidate, in key order: comparable between runs.
using ResultRow = std::tuple<std::string, std::string, std::int64_t, std::string, std::string>;
inline std::vector<ResultRow> ResultSet(const std::string& db) {
  client::SqliteDatabase database(db, false);
  client::SqliteStatement select(
      database,
      "SELECT item_key, style, candidate_index, outcome, "
      "printf('%.17g %.17g', score, json_extract(metrics, '$.slip_distance_m')) "
      "FROM results ORDER BY item_key, style, candidate_index");
  std::vector<ResultRow> rows;
  while (select.Step()) {
    rows.emplace_back(select.Text(0), select.Text(1), select.Int(2), select.Text(3),
                      select.Text(4));
  }
  return rows;
}

// The keys of done items.
inline std::set<std::string> DoneKeys(const std::string& db) {
  client::SqliteDatabase database(db, false);
  client::SqliteStatement select(database, "SELECT key FROM work_items WHERE status = 'done'");
  std::set<std::string> keys;
  while (select.Step())
    keys.insert(select.Text(0));
  return keys;
}

// True once `pid` no longer runs (gone, or a zombie waiting for its reaper).
inline bool ProcessGone(pid_t pid) {
  std::string stat = ReadText("/proc/" + std::to_string(pid) + "/stat");
  if (stat.empty()) return true;
  auto close = stat.rfind(')');
  return close != std::string::npos && close + 2 < stat.size() && stat[close + 2] == 'Z';
}

inline bool WaitGone(pid_t pid, double timeout_s) {
  auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!ProcessGone(pid) && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return ProcessGone(pid);
}

// The pid graspctl prints when it starts a local graspd ("... (pid N) ..."), or -1.
inline pid_t LocalGraspdPid(const std::string& stderr_text) {
  const auto at = stderr_text.find("(pid ");
  return at == std::string::npos ? -1 : std::stoi(stderr_text.substr(at + 5));
}

// Waits until graspctl has printed the pid of the local graspd it started; -1 on timeout.
inline pid_t WaitForLocalGraspd(const TempDir& dir, double timeout_s) {
  auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < until) {
    if (pid_t pid = LocalGraspdPid(ReadText(dir.File("stderr.txt"))); pid > 0) return pid;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return -1;
}

// A real graspd on a free loopback port with `workers` workers.
inline std::unique_ptr<client::LocalServer> StartGraspd(int workers = 2) {
  client::LocalServerOptions options;
  options.binary = GRASPD_BINARY;
  options.extra_args = {"--workers", std::to_string(workers)};
  return std::make_unique<client::LocalServer>(options);
}

}  // namespace graspd::integration
