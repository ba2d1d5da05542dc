// graspd/client/console_progress.h: campaign progress on the console.
//
// On a terminal (isatty) one redrawn line: a bar, items done, trials held, failures, retries,
// rate and ETA; retries and failures are printed above it. Elsewhere (CI logs, pipes) one plain
// line per finished item, which greps well and never contains control characters.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>
#include <string_view>

#include "client/campaign_runner.h"

namespace graspd::client {

enum class ProgressStyle { kBar, kLines, kNone };

// `flag`: auto | bar | lines | none; auto picks bar on a terminal. @throws CommandError(usage).
ProgressStyle ChooseProgressStyle(std::string_view flag, bool is_terminal);

class ConsoleProgress : public ProgressSink {
 public:
  // `total`: items in this shard; `already_done`: of those, done before this run.
  ConsoleProgress(const CampaignPlan& plan, ProgressStyle style, int total, int already_done,
                  std::FILE* out = stderr);

  void OnItemDone(const WorkItem& item, const ItemResult& result) override;
  void OnItemFailed(const WorkItem& item, const std::string& error) override;
  void OnRetry(const WorkItem& item, int attempt, const std::string& status,
               double delay_s) override;
  void OnTick() override;
  // Ends the bar's line.
  void Finish();

 private:
  std::string Describe(const WorkItem& item) const;
  void Message(const std::string& line);  // above the bar, or as a plain line
  void Redraw(bool force);

  const CampaignPlan& plan_;
  ProgressStyle style_;
  std::FILE* out_;
  int total_;
  int finished_;  // done or failed, including already_done
  int started_with_;
  int failed_ = 0;
  int retries_ = 0;
  int64_t trials_ = 0;
  int64_t held_ = 0;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
  bool drawn_ = false;
};

}  // namespace graspd::client
