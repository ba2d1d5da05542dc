#include "client/summary.h"

#include <algorithm>
#include <cstdio>
#include <set>

#include "server/common/strings.h"

namespace graspd::client {
namespace {

using nlohmann::json;

// Always shown (when present); other trial metrics fill up to kMaxMetricColumns.
const std::vector<std::string> kLeadingMetrics = {"slip_distance_m", "time_to_stable_s"};
// Fields every row carries that are not quality measures worth a column.
const std::set<std::string> kHiddenMetrics = {
    "score",  "reach_miss_m",      "slip_rotation_rad", "simulated_s",
    "wall_s", "contacts_at_close", "peak_penetration_m"};
constexpr std::size_t kMaxMetricColumns = 5;
constexpr std::string_view kTimeToStable = "time_to_stable_s";

// time_to_stable_s < 0 is the wire's "never stable / not measured", not a duration: a mean
// over it would be wrong, even negative.
bool IsSentinel(const std::string& name, double value) {
  return name == kTimeToStable && value < 0.0;
}

// A trial whose object was simulated (kinematic closures and unsimulated objects are not).
bool WasSimulated(const ResultRow& result) {
  const auto simulated = result.metrics.find("simulated_s");
  return simulated != result.metrics.end() && simulated->is_number() &&
         simulated->get<double>() > 0.0;
}

std::string Number(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.4g", value);
  return text;
}

}  // namespace

std::vector<SummaryRow> Summarize(const std::vector<StoredItem>& items,
                                  const std::vector<ResultRow>& results) {
  std::vector<std::string> objects;
  std::vector<std::string> styles;
  std::map<std::pair<std::string, std::string>, SummaryRow> groups;
  auto group = [&](const std::string& object, const std::string& style) -> SummaryRow& {
    if (std::find(objects.begin(), objects.end(), object) == objects.end()) {
      objects.push_back(object);
    }
    if (std::find(styles.begin(), styles.end(), style) == styles.end()) styles.push_back(style);
    SummaryRow& row = groups[{object, style}];
    row.object = object;
    row.style = style;
    return row;
  };
  for (const StoredItem& item : items) {
    SummaryRow& row = group(item.object, item.style);
    ++row.items;
    if (item.status == "done") ++row.items_done;
    if (item.status == "failed") ++row.items_failed;
    if (item.status == "done" && item.candidates == 0) ++row.items_empty;
  }
  std::map<std::pair<std::string, std::string>, std::map<std::string, std::pair<double, int>>> sums;
  for (const ResultRow& result : results) {
    SummaryRow& row = group(result.object, result.style);
    ++row.trials;
    if (IsSuccessfulGrasp(result)) ++row.held;
    auto& group_sums = sums[{result.object, result.style}];
    for (const auto& [name, value] : result.metrics.items()) {
      if (!value.is_number()) continue;
      if (IsSentinel(name, value.get<double>())) {
        if (WasSimulated(result)) ++row.trials_never_stable;
        continue;
      }
      auto& [sum, count] = group_sums[name];
      sum += value.get<double>();
      ++count;
    }
  }
  std::vector<SummaryRow> rows;
  for (const std::string& object : objects) {
    for (const std::string& style : styles) {
      auto found = groups.find({object, style});
      if (found == groups.end()) continue;
      SummaryRow row = found->second;
      row.success_rate = row.trials > 0 ? static_cast<double>(row.held) / row.trials : 0.0;
      for (const auto& [name, sum_count] : sums[{object, style}]) {
        row.mean_metrics[name] = sum_count.first / sum_count.second;
      }
      rows.push_back(std::move(row));
    }
  }
  return rows;
}

std::string FormatSummaryTable(const std::vector<SummaryRow>& rows) {
  std::vector<std::string> metric_columns;
  std::set<std::string> present;
  for (const SummaryRow& row : rows) {
    for (const auto& [name, value] : row.mean_metrics)
      present.insert(name);
  }
  for (const std::string& name : kLeadingMetrics) {
    if (present.count(name)) metric_columns.push_back(name);
  }
  for (const std::string& name : present) {
    if (metric_columns.size() >= kMaxMetricColumns) break;
    if (kHiddenMetrics.count(name) || name.rfind("plan.", 0) == 0) continue;
    if (std::find(metric_columns.begin(), metric_columns.end(), name) != metric_columns.end()) {
      continue;
    }
    metric_columns.push_back(name);
  }

  std::vector<std::string> header = {"object", "style", "items", "trials", "held", "success"};
  for (const std::string& name : metric_columns)
    header.push_back("mean " + name);
  // Beside the mean that leaves them out.
  const bool stable_column = std::find(metric_columns.begin(), metric_columns.end(),
                                       kTimeToStable) != metric_columns.end() ||
                             std::any_of(rows.begin(), rows.end(), [](const SummaryRow& row) {
                               return row.trials_never_stable > 0;
                             });
  if (stable_column) header.push_back("never stable");
  std::vector<std::vector<std::string>> cells;
  int items = 0, trials = 0, held = 0, failed = 0, empty = 0;
  for (const SummaryRow& row : rows) {
    std::string item_cell = Cat(row.items_done, "/", row.items);
    if (row.items_failed) item_cell += Cat(" (", row.items_failed, " failed)");
    std::vector<std::string> line = {
        row.object,
        row.style,
        item_cell,
        std::to_string(row.trials),
        std::to_string(row.held),
        row.trials ? Cat(Number(100.0 * row.success_rate), "%") : std::string("-")};
    for (const std::string& name : metric_columns) {
      auto found = row.mean_metrics.find(name);
      line.push_back(found == row.mean_metrics.end() ? "-" : Number(found->second));
    }
    if (stable_column) line.push_back(std::to_string(row.trials_never_stable));
    cells.push_back(std::move(line));
    items += row.items;
    trials += row.trials;
    held += row.held;
    failed += row.items_failed;
    empty += row.items_empty;
  }
  std::vector<std::size_t> widths(header.size(), 0);
  for (std::size_t c = 0; c < header.size(); ++c)
    widths[c] = header[c].size();
  for (const auto& line : cells) {
    for (std::size_t c = 0; c < line.size(); ++c)
      widths[c] = std::max(widths[c], line[c].size());
  }
  auto format_line = [&](const std::vector<std::string>& line) {
    std::string text;
    for (std::size_t c = 0; c < line.size(); ++c) {
      std::string cell = line[c];
      // Text columns left-aligned, numbers right-aligned.
      std::string pad(widths[c] - cell.size(), ' ');
      text += (c < 2 ? cell + pad : pad + cell) + (c + 1 < line.size() ? "  " : "");
    }
    return text + "\n";
  };
  std::string table = format_line(header);
  std::size_t rule = 0;
  for (std::size_t w : widths)
    rule += w + 2;
  table += std::string(rule - 2, '-') + "\n";
  for (const auto& line : cells)
    table += format_line(line);
  table += Cat("total: ", items, " items (", failed, " failed, ", empty, " without candidates), ",
               trials, " trials, ", held, " held",
               trials ? Cat(" (", Number(100.0 * held / trials), "%)") : std::string(), "\n");
  return table;
}

nlohmann::json SummaryToJson(const std::vector<SummaryRow>& rows) {
  json out = json::array();
  for (const SummaryRow& row : rows) {
    out.push_back({{"object", row.object},
                   {"style", row.style},
                   {"items", row.items},
                   {"items_done", row.items_done},
                   {"items_failed", row.items_failed},
                   {"items_without_candidates", row.items_empty},
                   {"trials", row.trials},
                   {"held", row.held},
                   {"trials_never_stable", row.trials_never_stable},
                   {"success_rate", row.success_rate},
                   {"mean_metrics", row.mean_metrics}});
  }
  return out;
}

}  // namespace graspd::client
