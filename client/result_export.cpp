#include "client/result_export.h"

#include <set>

#include "client/exit_codes.h"
#include "client/output_file.h"
#include "client/summary.h"
#include "server/common/strings.h"

namespace graspd::client {
namespace {

using nlohmann::json;

std::string NumberText(const json& value) {
  if (value.is_number_integer()) return std::to_string(value.get<int64_t>());
  if (value.is_number()) return value.dump();  // shortest text that reads back exactly
  if (value.is_boolean()) return value.get<bool>() ? "1" : "0";
  if (value.is_string()) return value.get<std::string>();
  return value.is_null() ? "" : value.dump();
}

}  // namespace

std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

void WriteResultsCsv(std::ostream& out, const std::vector<ResultRow>& rows) {
  std::set<std::string> metric_names;
  for (const ResultRow& row : rows) {
    for (const auto& [name, value] : row.metrics.items())
      metric_names.insert(name);
  }
  out << "item_key,object,style,pose_id,friction,candidate_index,outcome,reason,reachable";
  for (const std::string& name : metric_names)
    out << ',' << CsvField(name);
  out << '\n';
  for (const ResultRow& row : rows) {
    out << row.item_key << ',' << CsvField(row.object) << ',' << CsvField(row.style) << ','
        << row.pose_id << ',' << NumberText(row.friction) << ',' << row.candidate_index << ','
        << row.outcome << ',' << CsvField(row.reason) << ',' << (row.reachable ? 1 : 0);
    for (const std::string& name : metric_names) {
      out << ',';
      if (row.metrics.contains(name)) out << CsvField(NumberText(row.metrics[name]));
    }
    out << '\n';
  }
}

nlohmann::json ResultsToJson(const std::optional<CampaignRecord>& campaign,
                             const std::vector<StoredItem>& items,
                             const std::vector<ResultRow>& rows) {
  json out;
  if (campaign) {
    out["campaign"] = {{"name", campaign->name},
                       {"hash", campaign->hash},
                       {"settings", campaign->settings},
                       {"source_path", campaign->source_path},
                       {"created_at", campaign->created_at}};
  }
  out["summary"] = SummaryToJson(Summarize(items, rows));
  json item_list = json::array();
  for (const StoredItem& item : items) {
    json entry = {
        {"key", item.key},       {"seq", item.seq},           {"object", item.object},
        {"style", item.style},   {"pose_id", item.pose_id},   {"friction", item.friction},
        {"status", item.status}, {"attempts", item.attempts}, {"candidates", item.candidates},
        {"held", item.held}};
    if (!item.error.empty()) entry["error"] = item.error;
    if (!item.plan_note.empty()) entry["plan_note"] = item.plan_note;
    item_list.push_back(std::move(entry));
  }
  out["items"] = std::move(item_list);
  json result_list = json::array();
  for (const ResultRow& row : rows) {
    json entry = {{"item_key", row.item_key},   {"object", row.object},
                  {"style", row.style},         {"pose_id", row.pose_id},
                  {"friction", row.friction},   {"candidate_index", row.candidate_index},
                  {"outcome", row.outcome},     {"reason", row.reason},
                  {"reachable", row.reachable}, {"metrics", row.metrics}};
    json candidate = json::parse(row.candidate_json, nullptr, /*allow_exceptions=*/false);
    if (!candidate.is_discarded()) entry["candidate"] = std::move(candidate);
    if (row.trajectory_json) {
      json trajectory = json::parse(*row.trajectory_json, nullptr, /*allow_exceptions=*/false);
      if (!trajectory.is_discarded()) entry["trajectory"] = std::move(trajectory);
    }
    result_list.push_back(std::move(entry));
  }
  out["results"] = std::move(result_list);
  return out;
}

void WriteCsvExport(const std::string& path, const std::vector<ResultRow>& rows) {
  WriteOutputFile(path, [&](std::ostream& out) { WriteResultsCsv(out, rows); });
}

void WriteJsonExport(const std::string& path, ResultStore& store,
                     const std::vector<ResultRow>& rows) {
  json document = ResultsToJson(store.LoadCampaign(), store.LoadItems(), rows);
  WriteOutputFile(path, [&](std::ostream& out) { out << document.dump(2) << '\n'; });
}

void ExportResults(ResultStore& store, const std::string& csv_path, const std::string& json_path,
                   bool with_trajectories) {
  const std::vector<ResultRow> rows = store.LoadResults(with_trajectories);
  if (!csv_path.empty()) WriteCsvExport(csv_path, rows);
  if (!json_path.empty()) WriteJsonExport(json_path, store, rows);
}

}  // namespace graspd::client
