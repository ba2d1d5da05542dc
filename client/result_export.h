// graspd/client/result_export.h: a results database as CSV or JSON.
//
// CSV: one row per trial (candidate outcome), fixed columns then one column per metric name
// found in any row (sorted; empty where a row lacks it), RFC 4180 quoting. JSON: the campaign
// (name, hash, settings), the per object x style summary, the work items and the results with
// their metrics and candidates (trajectories only on request: they can be large).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "client/result_store.h"

namespace graspd::client {

void WriteResultsCsv(std::ostream& out, const std::vector<ResultRow>& rows);

nlohmann::json ResultsToJson(const std::optional<CampaignRecord>& campaign,
                             const std::vector<StoredItem>& items,
                             const std::vector<ResultRow>& rows);

// Each writes its file ("-" is stdout) from rows already loaded, whole or not at all
// (output_file.h). @throws CommandError(kExitUsage) if the file cannot be written.
void WriteCsvExport(const std::string& path, const std::vector<ResultRow>& rows);
void WriteJsonExport(const std::string& path, ResultStore& store,
                     const std::vector<ResultRow>& rows);

// Both of the above (empty paths skip), from one load of the results.
void ExportResults(ResultStore& store, const std::string& csv_path, const std::string& json_path,
                   bool with_trajectories);

// "a,b" -> "\"a,b\"" where needed.
std::string CsvField(const std::string& text);

}  // namespace graspd::client
