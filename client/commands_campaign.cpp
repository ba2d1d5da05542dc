// The campaign subcommands: campaign, export, merge, summary.
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <set>

#include "client/campaign_plan.h"
#include "client/campaign_runner.h"
#include "client/commands.h"
#include "client/console_progress.h"
#include "client/exit_codes.h"
#include "client/output_file.h"
#include "client/report/report_command.h"
#include "client/result_export.h"
#include "client/result_store.h"
#include "client/summary.h"
#include "server/common/strings.h"

namespace graspd::client {
namespace {

constexpr double kItemTimeout_s = 600.0;
constexpr std::size_t kFailuresShown = 10;

std::atomic<bool> g_stop_requested{false};
static_assert(std::atomic<bool>::is_always_lock_free, "set from a signal handler");

extern "C" void OnStopSignal(int) {
  g_stop_requested = true;
}

// SIGINT/SIGTERM end the campaign cleanly (finished items kept) instead of killing graspctl;
// a second signal kills it as usual.
class StopSignals {
 public:
  StopSignals() {
    struct sigaction action {};
    action.sa_handler = OnStopSignal;
    action.sa_flags = SA_RESETHAND;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

std::string DefaultDbPath(const std::string& campaign_file) {
  return std::filesystem::path(campaign_file).stem().string() + ".sqlite";
}

// Both exports on stdout would interleave into something neither a CSV nor a JSON reader takes.
void CheckExportTargets(const std::string& csv, const std::string& json) {
  if (csv == "-" && json == "-") {
    throw UsageError("--csv - and --json - both write to stdout: give one of them a file");
  }
}

void CheckCampaignFlags(const CampaignFlags& flags) {
  if (flags.jobs < 1 || flags.jobs > 1024) throw UsageError("--jobs: expected 1 to 1024");
  if (flags.max_attempts < 1) throw UsageError("--attempts: expected at least 1");
  CheckExportTargets(flags.csv, flags.json);
}

Shard ShardFromFlag(const std::string& text) {
  try {
    return ParseShard(text);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

int PrintWorkList(const CampaignPlan& plan, Shard shard,
                  const std::vector<const WorkItem*>& shard_items) {
  std::printf("campaign %s (%s): %zu work items, shard %d/%d has %zu\n", plan.spec->name.c_str(),
              plan.hash.substr(0, 12).c_str(), plan.items.size(), shard.index, shard.count,
              shard_items.size());
  for (const WorkItem* item : shard_items) {
    std::printf("%6lld  %s  %-24s %-28s pose %-3d mu %g\n", static_cast<long long>(item->seq),
                item->key.c_str(), plan.ObjectName(*item).c_str(), plan.StyleName(*item).c_str(),
                plan.poses[item->pose_index].id, item->friction);
  }
  return kExitOk;
}

// Every file the campaign writes at its end, checked before it runs: finding a bad path only
// after hours of work would lose the export or the report.
void CheckCampaignOutputs(const CampaignFlags& flags, const std::string& db_path,
                          const std::string& report_path) {
  std::error_code ignored;
  if (!std::filesystem::exists(db_path, ignored))
    CheckOutputWritable(db_path, "--db", kExitDatabase);
  CheckOutputWritable(flags.csv, "--csv");
  CheckOutputWritable(flags.json, "--json");
  CheckOutputWritable(report_path, "--report");
}

// What the database holds already, read without writing to it.
struct DatabaseLook {
  bool holds_campaign = false;  // bound to this campaign already
  std::set<std::string> done;   // keys of its done items
};

// @throws CommandError(kExitDatabase) if the file holds another campaign (unless --force) or
// is not a results database.
DatabaseLook LookAtDatabase(const std::string& db_path, const CampaignPlan& plan, bool force) {
  DatabaseLook look;
  std::unique_ptr<ResultStore> store =
      ResultStore::OpenReadOnly(db_path, /*require_campaign=*/false);
  if (!store) return look;  // no file yet, or an empty one
  look.holds_campaign = store->HoldsCampaignOf(plan, force);
  look.done = store->DoneKeys();
  return look;
}

std::vector<const WorkItem*> NotDone(const std::vector<const WorkItem*>& items,
                                     const std::set<std::string>& done) {
  std::vector<const WorkItem*> todo;
  for (const WorkItem* item : items) {
    if (!done.count(item->key)) todo.push_back(item);
  }
  return todo;
}

template <typename Map>
std::string JoinNames(const Map& by_name) {
  std::string names;
  for (const auto& [name, value] : by_name)
    names += (names.empty() ? "" : ", ") + name;
  return names;
}

// The campaign's styles against the server's plugins, before anything is stored: an unknown
// plugin or option name would fail every item. Also sends a `2` for a number option as a
// number (types only; the work-item keys come from the file and do not change).
// @throws YamlError naming the file, line and key.
void CheckStylesAgainstServer(CampaignSpec* spec, const v1::ListPluginsResponse& plugins) {
  std::map<std::string, const v1::PluginDescription*> styles;
  for (const v1::PluginDescription& plugin : plugins.plugins()) {
    if (plugin.kind() != v1::PLUGIN_KIND_CONTROLLER) styles[plugin.name()] = &plugin;
  }
  for (StyleEntry& style : spec->styles) {
    const std::string& plugin_name = style.selection.plugin();
    auto found = styles.find(plugin_name);
    if (found == styles.end()) {
      throw YamlError(
          Cat(style.location, ": style '", plugin_name,
              "' is not a grasp-style plugin of the server; it has: ", JoinNames(styles)));
    }
    std::map<std::string, const v1::OptionDescription*> declared;
    for (const v1::OptionDescription& option : found->second->options())
      declared[option.name()] = &option;
    for (const auto& [name, location] : style.option_locations) {
      if (!declared.count(name)) {
        throw YamlError(Cat(location, ": ", plugin_name, " has no option '", name, "'; it has: ",
                            declared.empty() ? std::string("none") : JoinNames(declared)));
      }
    }
    for (auto& [name, value] : *style.selection.mutable_options()) {
      if (declared.at(name)->type() == "number" &&
          value.value_case() == v1::OptionValue::kInteger) {
        value.set_number(static_cast<double>(value.integer()));
      }
    }
  }
}

// A server for the campaign, checked to know its styles. @throws CommandError (kExitRpc,
// kExitLocalServer) or YamlError.
std::unique_ptr<ServerSession> StartCheckedSession(const GlobalOptions& global,
                                                   CampaignSpec* spec) {
  auto session = std::make_unique<ServerSession>(global, kItemTimeout_s);
  v1::ListPluginsResponse plugins;
  grpc::Status listed = session->client().ListPlugins(&plugins);
  if (!listed.ok()) {
    throw CommandError(kExitRpc, Cat("ListPlugins (checking the campaign's styles) failed: ",
                                     FormatStatus(listed)));
  }
  CheckStylesAgainstServer(spec, plugins);
  return session;
}

// Creates the database or binds it to the campaign, and registers the shard's items: only
// once every check passed. A file this call created is removed again if that fails, so a
// refused campaign leaves no database behind for the next attempt to trip over.
std::unique_ptr<ResultStore> BindDatabase(const std::string& db_path, const CampaignPlan& plan,
                                          const std::vector<const WorkItem*>& items, bool force) {
  // The store is closed by the time a failure removes the file it created.
  return RemovingNewDatabaseOnFailure(db_path, [&] {
    std::unique_ptr<ResultStore> store = ResultStore::Open(db_path);
    AdoptOutcome adopted = store->AdoptCampaign(plan, force);
    if (adopted.replaced) {
      std::fprintf(stderr,
                   "graspctl: --force: replaced the campaign in %s; dropped %lld work items and "
                   "%lld results it does not share with '%s'\n",
                   db_path.c_str(), static_cast<long long>(adopted.items_dropped),
                   static_cast<long long>(adopted.results_dropped), plan.spec->name.c_str());
    }
    store->RegisterItems(plan, items);
    return store;
  });
}

RunStats RunTodo(const GlobalOptions& global, const CampaignFlags& flags, const CampaignPlan& plan,
                 const std::vector<const WorkItem*>& todo, int shard_size, ServerSession& session,
                 ResultStore& store) {
  RunnerOptions options;
  options.jobs = flags.jobs;
  options.max_attempts = flags.max_attempts;
  ProgressStyle style = ChooseProgressStyle(flags.progress, isatty(STDERR_FILENO) == 1);
  if (global.quiet && flags.progress == "auto") style = ProgressStyle::kNone;
  ConsoleProgress progress(plan, style, shard_size, shard_size - static_cast<int>(todo.size()));
  g_stop_requested = false;
  RunStats stats;
  {
    StopSignals signals;
    stats = RunWorkItems(plan, todo, session.client(), store, options, progress, g_stop_requested);
  }
  progress.Finish();
  return stats;
}

// The shard's items after the run, apart by when they failed: a stopped run leaves failures
// of earlier runs that it did not get to retry, whose errors are stale.
struct ShardOutcome {
  int pending = 0;
  std::vector<StoredItem> failed_this_run;
  std::vector<StoredItem> failed_before;
};

ShardOutcome CollectOutcome(const std::vector<StoredItem>& all_items,
                            const std::vector<const WorkItem*>& shard_items,
                            const RunStats& stats) {
  std::set<std::string> in_shard, failed_now;
  for (const WorkItem* item : shard_items)
    in_shard.insert(item->key);
  for (const ItemFailure& failure : stats.failures)
    failed_now.insert(failure.key);
  ShardOutcome outcome;
  for (const StoredItem& item : all_items) {
    if (!in_shard.count(item.key)) continue;
    if (item.status == "pending") ++outcome.pending;
    if (item.status != "failed") continue;
    (failed_now.count(item.key) ? outcome.failed_this_run : outcome.failed_before).push_back(item);
  }
  return outcome;
}

void PrintFailures(const std::vector<StoredItem>& failures, const char* what,
                   const std::string& db_path) {
  for (std::size_t i = 0; i < failures.size() && i < kFailuresShown; ++i) {
    std::fprintf(stderr, "graspctl: %s: %s / %s pose %d mu %g [%s]: %s\n", what,
                 failures[i].object.c_str(), failures[i].style.c_str(), failures[i].pose_id,
                 failures[i].friction, failures[i].key.substr(0, 12).c_str(),
                 failures[i].error.c_str());
  }
  if (failures.size() > kFailuresShown) {
    std::fprintf(stderr, "graspctl: ... and %zu more (%s; graspctl export %s --json -)\n",
                 failures.size() - kFailuresShown, what, db_path.c_str());
  }
}

// Exports and the report. Each is tried on its own: a CSV that cannot be written must not
// cost the JSON or the report. Returns false if an export failed (the report is only a note).
bool WriteCampaignOutputs(const GlobalOptions& global, const CampaignFlags& flags,
                          ResultStore& store, const std::string& report_path) {
  bool exported = true;
  std::optional<std::vector<ResultRow>> rows;  // loaded once, for whichever export comes first
  const auto attempt = [&](const std::string& path, const auto& write) {
    if (path.empty()) return;
    try {
      if (!rows) rows = store.LoadResults(flags.with_trajectories);
      write(path, *rows);
    } catch (const CommandError& error) {
      std::fprintf(stderr, "graspctl: export: %s\n", error.what());
      exported = false;
    }
  };
  attempt(flags.csv, [](const std::string& path, const std::vector<ResultRow>& loaded) {
    WriteCsvExport(path, loaded);
  });
  attempt(flags.json, [&](const std::string& path, const std::vector<ResultRow>& loaded) {
    WriteJsonExport(path, store, loaded);
  });
  if (report_path.empty()) return exported;
  try {
    report::WriteReport(store, report_path, report::ReportOptions{});
    if (!global.quiet) std::fprintf(stderr, "graspctl: report: %s\n", report_path.c_str());
  } catch (const std::exception& error) {
    std::fprintf(stderr, "graspctl: no report written (%s): %s\n", report_path.c_str(),
                 error.what());
  }
  return exported;
}

}  // namespace

int RunCampaign(const GlobalOptions& global, const CampaignFlags& flags) {
  auto spec = std::make_shared<CampaignSpec>(LoadCampaignFile(flags.file));
  const CampaignPlan plan = ExpandCampaign(spec);
  const Shard shard = ShardFromFlag(flags.shard);
  CheckCampaignFlags(flags);
  const std::vector<const WorkItem*> shard_items = SelectShard(plan, shard);
  if (flags.dry_run) return PrintWorkList(plan, shard, shard_items);

  // Everything is checked before the database is created or bound: a refused campaign
  // (a misspelt style, no server, a bad output path) leaves the database as it was.
  const std::string db_path = flags.db.empty() ? DefaultDbPath(flags.file) : flags.db;
  const std::string report_path =
      flags.no_report ? ""
                      : (flags.report.empty() ? report::DefaultReportPath(db_path) : flags.report);
  CheckCampaignOutputs(flags, db_path, report_path);
  const DatabaseLook look = LookAtDatabase(db_path, plan, flags.force);
  std::unique_ptr<ServerSession> session;
  if (!look.holds_campaign || !NotDone(shard_items, look.done).empty()) {
    session = StartCheckedSession(global, spec.get());
  }

  std::unique_ptr<ResultStore> store = BindDatabase(db_path, plan, shard_items, flags.force);
  // Counted again once bound: another process may have finished items since the look.
  const std::vector<const WorkItem*> todo = NotDone(shard_items, store->DoneKeys());
  const int shard_size = static_cast<int>(shard_items.size());
  if (!global.quiet) {
    std::fprintf(stderr,
                 "graspctl: campaign %s (%s): %d items%s, %d done before, %zu to run; "
                 "results in %s\n",
                 spec->name.c_str(), plan.hash.substr(0, 12).c_str(), shard_size,
                 shard.count > 1 ? Cat(" in shard ", shard.index, "/", shard.count).c_str() : "",
                 shard_size - static_cast<int>(todo.size()), todo.size(), db_path.c_str());
  }

  RunStats stats;
  if (!todo.empty()) {
    // Only if another process changed the database since the look.
    if (!session) session = StartCheckedSession(global, spec.get());
    stats = RunTodo(global, flags, plan, todo, shard_size, *session, *store);
  }
  if (session) session->StopLocal();

  const std::vector<StoredItem> all_items = store->LoadItems();
  const ShardOutcome outcome = CollectOutcome(all_items, shard_items, stats);
  PrintFailures(outcome.failed_this_run, "failed", db_path);
  PrintFailures(outcome.failed_before, "failed in an earlier run, not retried in this one",
                db_path);

  const bool export_to_stdout = flags.csv == "-" || flags.json == "-";
  if (!flags.no_summary) {
    std::string table = FormatSummaryTable(Summarize(all_items, store->LoadResults(false)));
    std::fputs(table.c_str(), export_to_stdout ? stderr : stdout);
  }
  const bool exported = WriteCampaignOutputs(global, flags, *store, report_path);
  if (!global.quiet) {
    std::fprintf(stderr, "graspctl: this run: %d items done, %d failed, %d retries\n", stats.done,
                 stats.failed, stats.retries);
  }

  // A stop leaves items pending, and earlier failures it did not retry: both are resumed.
  if (stats.interrupted || outcome.pending > 0) {
    std::fprintf(stderr,
                 "graspctl: stopped with %d items still pending%s; run the same command again "
                 "to resume\n",
                 outcome.pending,
                 outcome.failed_before.empty() ? ""
                                               : Cat(" and ", outcome.failed_before.size(),
                                                     " failed in an earlier run, not retried")
                                                     .c_str());
    return kExitInterrupted;
  }
  if (!outcome.failed_this_run.empty() || !outcome.failed_before.empty()) {
    return kExitCampaignFailures;
  }
  // The results are safe in the database, but a requested export is missing.
  return exported ? kExitOk : kExitUsage;
}

int RunExport(const ExportFlags& flags) {
  CheckExportTargets(flags.csv, flags.json);
  std::unique_ptr<ResultStore> store = ResultStore::OpenReadOnly(flags.db);
  const std::string csv = flags.csv.empty() && flags.json.empty() ? "-" : flags.csv;
  ExportResults(*store, csv, flags.json, flags.with_trajectories);
  return kExitOk;
}

namespace {

bool SameFile(const std::string& a, const std::string& b) {
  namespace fs = std::filesystem;
  std::error_code ignored;
  if (fs::equivalent(a, b, ignored)) return true;
  // An output not created yet: equivalent() needs both files to exist.
  std::error_code error_a, error_b;
  const fs::path canonical_a = fs::weakly_canonical(a, error_a);
  const fs::path canonical_b = fs::weakly_canonical(b, error_b);
  return !error_a && !error_b && canonical_a == canonical_b;
}

// The inputs of a merge other than its output (a shell glob may catch the output too).
std::vector<std::string> MergeInputs(const MergeFlags& flags) {
  std::vector<std::string> inputs;
  for (const std::string& input : flags.inputs) {
    if (!SameFile(input, flags.output)) inputs.push_back(input);
  }
  return inputs;
}

// Every input readable and of one campaign, checked before the output is created or changed:
// a missing or foreign shard must not leave an empty or half-merged database behind.
void CheckMergeInputs(const std::vector<std::string>& inputs) {
  std::string first_path, first_name, first_hash;
  for (const std::string& input : inputs) {
    std::unique_ptr<ResultStore> store = ResultStore::OpenReadOnly(input);
    const std::optional<CampaignRecord> campaign = store->LoadCampaign();
    if (first_path.empty()) {
      first_path = input;
      first_name = campaign->name;
      first_hash = campaign->hash;
    } else if (campaign->hash != first_hash) {
      throw DatabaseError(ShardMismatchMessage(input, campaign->name, campaign->hash, first_path,
                                               first_name, first_hash));
    }
  }
}

void MergeInto(const std::string& output, const std::vector<std::string>& inputs) {
  std::unique_ptr<ResultStore> store = ResultStore::Open(output);
  for (const std::string& input : inputs) {
    MergeOutcome merged = store->MergeFrom(input);
    std::fprintf(stderr, "graspctl: merged %s: %lld done items (%lld results), %lld other items\n",
                 input.c_str(), static_cast<long long>(merged.items_taken),
                 static_cast<long long>(merged.results_taken),
                 static_cast<long long>(merged.items_added));
  }
  int done = 0, total = 0;
  for (const StoredItem& item : store->LoadItems()) {
    ++total;
    done += item.status == "done";
  }
  std::fprintf(stderr, "graspctl: %s has %d of %d work items done, %lld results\n", output.c_str(),
               done, total, static_cast<long long>(store->CountResults()));
}

}  // namespace

int RunMerge(const MergeFlags& flags) {
  const std::vector<std::string> inputs = MergeInputs(flags);
  CheckMergeInputs(inputs);
  RemovingNewDatabaseOnFailure(flags.output, [&] { MergeInto(flags.output, inputs); });
  return kExitOk;
}

int RunSummary(const SummaryFlags& flags) {
  std::unique_ptr<ResultStore> store = ResultStore::OpenReadOnly(flags.db);
  std::vector<SummaryRow> rows = Summarize(store->LoadItems(), store->LoadResults(false));
  if (flags.json) {
    nlohmann::json out = {{"summary", SummaryToJson(rows)}};
    if (auto campaign = store->LoadCampaign()) {
      out["campaign"] = {{"name", campaign->name}, {"hash", campaign->hash}};
    }
    std::printf("%s\n", out.dump(2).c_str());
  } else {
    if (auto campaign = store->LoadCampaign()) {
      std::printf("campaign %s (%s)\n", campaign->name.c_str(),
                  campaign->hash.substr(0, 12).c_str());
    }
    std::fputs(FormatSummaryTable(rows).c_str(), stdout);
  }
  return kExitOk;
}

}  // namespace graspd::client
