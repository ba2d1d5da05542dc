// The campaign subcommands: campaign, export, merge, summary.
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>

#include "client/campaign_plan.h"
#include "client/campaign_runner.h"
#include "client/commands.h"
#include "client/console_progress.h"
#include "client/exit_codes.h"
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

// Option types as the server declares them: a campaign's `2` for a number option is sent as a
// number. Types only; the work-item keys (from the file) do not change.
void MatchOptionTypes(CampaignSpec* spec, const v1::ListPluginsResponse& plugins) {
  std::map<std::string, const v1::PluginDescription*> by_name;
  for (const v1::PluginDescription& plugin : plugins.plugins())
    by_name[plugin.name()] = &plugin;
  for (StyleEntry& style : spec->styles) {
    auto found = by_name.find(style.selection.plugin());
    if (found == by_name.end()) {
      std::string names;
      for (const auto& [name, plugin] : by_name)
        names += (names.empty() ? "" : ", ") + name;
      throw UsageError(Cat(spec->source_path, ": style '", style.selection.plugin(),
                           "' is not a plugin of the server; it has: ", names));
    }
    for (auto& [name, value] : *style.selection.mutable_options()) {
      for (const v1::OptionDescription& option : found->second->options()) {
        if (option.name() == name && option.type() == "number" &&
            value.value_case() == v1::OptionValue::kInteger) {
          value.set_number(static_cast<double>(value.integer()));
        }
      }
    }
  }
}

std::string DefaultDbPath(const std::string& campaign_file) {
  return std::filesystem::path(campaign_file).stem().string() + ".sqlite";
}

}  // namespace

int RunCampaign(const GlobalOptions& global, const CampaignFlags& flags) {
  auto spec = std::make_shared<CampaignSpec>(LoadCampaignFile(flags.file));
  const CampaignPlan plan = ExpandCampaign(spec);
  Shard shard;
  try {
    shard = ParseShard(flags.shard);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  if (flags.jobs < 1 || flags.jobs > 1024) throw UsageError("--jobs: expected 1 to 1024");
  if (flags.max_attempts < 1) throw UsageError("--attempts: expected at least 1");
  const std::vector<const WorkItem*> shard_items = SelectShard(plan, shard);

  if (flags.dry_run) {
    std::printf("campaign %s (%s): %zu work items, shard %d/%d has %zu\n", spec->name.c_str(),
                plan.hash.substr(0, 12).c_str(), plan.items.size(), shard.index, shard.count,
                shard_items.size());
    for (const WorkItem* item : shard_items) {
      std::printf("%6lld  %s  %-24s %-28s pose %-3d mu %g\n", static_cast<long long>(item->seq),
                  item->key.c_str(), plan.ObjectName(*item).c_str(), plan.StyleName(*item).c_str(),
                  plan.poses[item->pose_index].id, item->friction);
    }
    return kExitOk;
  }

  const std::string db_path = flags.db.empty() ? DefaultDbPath(flags.file) : flags.db;
  std::unique_ptr<ResultStore> store = ResultStore::Open(db_path);
  AdoptOutcome adopted = store->AdoptCampaign(plan, flags.force);
  if (adopted.replaced) {
    std::fprintf(stderr,
                 "graspctl: --force: replaced the campaign in %s; dropped %lld work items and "
                 "%lld results it does not share with '%s'\n",
                 db_path.c_str(), static_cast<long long>(adopted.items_dropped),
                 static_cast<long long>(adopted.results_dropped), spec->name.c_str());
  }
  store->RegisterItems(plan, shard_items);
  const std::set<std::string> done_before = store->DoneKeys();
  std::vector<const WorkItem*> todo;
  for (const WorkItem* item : shard_items) {
    if (!done_before.count(item->key)) todo.push_back(item);
  }
  const int already_done = static_cast<int>(shard_items.size() - todo.size());
  if (!global.quiet) {
    std::fprintf(stderr,
                 "graspctl: campaign %s (%s): %zu items%s, %d done before, %zu to run; "
                 "results in %s\n",
                 spec->name.c_str(), plan.hash.substr(0, 12).c_str(), shard_items.size(),
                 shard.count > 1 ? Cat(" in shard ", shard.index, "/", shard.count).c_str() : "",
                 already_done, todo.size(), db_path.c_str());
  }

  RunStats stats;
  if (!todo.empty()) {
    ServerSession session(global, kItemTimeout_s);
    v1::ListPluginsResponse plugins;
    grpc::Status listed = session.client().ListPlugins(&plugins);
    if (!listed.ok()) {
      throw CommandError(kExitRpc, Cat("ListPlugins (checking the campaign's styles) failed: ",
                                       FormatStatus(listed)));
    }
    MatchOptionTypes(spec.get(), plugins);

    RunnerOptions options;
    options.jobs = flags.jobs;
    options.max_attempts = flags.max_attempts;
    ProgressStyle style = ChooseProgressStyle(flags.progress, isatty(STDERR_FILENO) == 1);
    if (global.quiet && flags.progress == "auto") style = ProgressStyle::kNone;
    ConsoleProgress progress(plan, style, static_cast<int>(shard_items.size()), already_done);
    g_stop_requested = false;
    {
      StopSignals signals;
      stats =
          RunWorkItems(plan, todo, session.client(), *store, options, progress, g_stop_requested);
    }
    progress.Finish();
    session.StopLocal();
  }

  int failed = 0;
  int pending = 0;
  std::vector<StoredItem> all_items = store->LoadItems();
  std::set<std::string> in_shard;
  for (const WorkItem* item : shard_items)
    in_shard.insert(item->key);
  std::vector<const StoredItem*> failures;
  for (const StoredItem& item : all_items) {
    if (!in_shard.count(item.key)) continue;
    if (item.status == "failed") {
      ++failed;
      failures.push_back(&item);
    }
    if (item.status == "pending") ++pending;
  }
  for (std::size_t i = 0; i < failures.size() && i < kFailuresShown; ++i) {
    std::fprintf(stderr, "graspctl: failed: %s / %s pose %d mu %g [%s]: %s\n",
                 failures[i]->object.c_str(), failures[i]->style.c_str(), failures[i]->pose_id,
                 failures[i]->friction, failures[i]->key.substr(0, 12).c_str(),
                 failures[i]->error.c_str());
  }
  if (failures.size() > kFailuresShown) {
    std::fprintf(stderr, "graspctl: ... and %zu more failed items (graspctl export %s --json -)\n",
                 failures.size() - kFailuresShown, db_path.c_str());
  }

  const bool export_to_stdout = flags.csv == "-" || flags.json == "-";
  if (!flags.no_summary) {
    std::string table = FormatSummaryTable(Summarize(all_items, store->LoadResults(false)));
    std::fputs(table.c_str(), export_to_stdout ? stderr : stdout);
  }
  ExportResults(*store, flags.csv, flags.json, flags.with_trajectories);
  if (!flags.no_report) {
    // A report that cannot be written is a note, never the campaign's failure.
    const std::string report_path =
        flags.report.empty() ? report::DefaultReportPath(db_path) : flags.report;
    try {
      report::WriteReport(*store, report_path, report::ReportOptions{});
      if (!global.quiet) std::fprintf(stderr, "graspctl: report: %s\n", report_path.c_str());
    } catch (const std::exception& error) {
      std::fprintf(stderr, "graspctl: no report written (%s): %s\n", report_path.c_str(),
                   error.what());
    }
  }
  if (!global.quiet) {
    std::fprintf(stderr, "graspctl: this run: %d items done, %d failed, %d retries\n", stats.done,
                 stats.failed, stats.retries);
  }

  if (pending > 0) {  // only a stop leaves items of this run pending
    std::fprintf(stderr,
                 "graspctl: stopped with %d items still pending; run the same command "
                 "again to resume\n",
                 pending);
    return kExitInterrupted;
  }
  return failed > 0 ? kExitCampaignFailures : kExitOk;
}

int RunExport(const ExportFlags& flags) {
  std::unique_ptr<ResultStore> store = ResultStore::Open(flags.db, /*create=*/false);
  const std::string csv = flags.csv.empty() && flags.json.empty() ? "-" : flags.csv;
  ExportResults(*store, csv, flags.json, flags.with_trajectories);
  return kExitOk;
}

int RunMerge(const MergeFlags& flags) {
  std::unique_ptr<ResultStore> store = ResultStore::Open(flags.output);
  namespace fs = std::filesystem;
  std::error_code ignored;
  for (const std::string& input : flags.inputs) {
    if (fs::equivalent(input, flags.output, ignored)) continue;  // a glob that caught the output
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
  std::fprintf(stderr, "graspctl: %s has %d of %d work items done, %lld results\n",
               flags.output.c_str(), done, total, static_cast<long long>(store->CountResults()));
  return kExitOk;
}

int RunSummary(const SummaryFlags& flags) {
  std::unique_ptr<ResultStore> store = ResultStore::Open(flags.db, /*create=*/false);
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
