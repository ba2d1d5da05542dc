// graspd/client/summary.h: a campaign's results per object x style.
//
// Success rate = trials HELD / trials (one trial per candidate outcome); metric means are over
// the trials that report the metric. time_to_stable_s is -1 when the object never came to rest
// (or no trial ran to measure it): such trials are left out of its mean, and those that were
// simulated are counted as never stable. Rows come in campaign order (objects, then styles, as
// first met in the work list); a style is its entry's label (campaign_spec.h).
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "client/result_store.h"

namespace graspd::client {

struct SummaryRow {
  std::string object;
  std::string style;
  int items = 0;  // work items of this object and style
  int items_done = 0;
  int items_failed = 0;
  int items_empty = 0;  // done, but the style found no candidate
  int trials = 0;
  int held = 0;
  int trials_never_stable = 0;  // simulated, but time_to_stable_s is -1
  double success_rate = 0.0;    // held / trials; 0 without trials
  std::map<std::string, double> mean_metrics;
};

std::vector<SummaryRow> Summarize(const std::vector<StoredItem>& items,
                                  const std::vector<ResultRow>& results);

// A fixed-width table with the main columns (success and a few trial metrics); JSON has all.
std::string FormatSummaryTable(const std::vector<SummaryRow>& rows);
nlohmann::json SummaryToJson(const std::vector<SummaryRow>& rows);

}  // namespace graspd::client
