// Tests of client/result_export.h and client/summary.h: CSV and JSON export, summary numbers.
#include "client/result_export.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "client/exit_codes.h"
#include "client/output_file.h"
#include "client/summary.h"
#include "tests/client/test_support.h"

namespace graspd::client {
namespace {

using nlohmann::json;

ResultRow Row(const std::string& object, const std::string& style, int index,
              const std::string& outcome, json metrics) {
  ResultRow row;
  row.item_key = object + "-" + style;
  row.object = object;
  row.style = style;
  row.candidate_index = index;
  row.friction = 0.8;
  row.outcome = outcome;
  row.reason = "ok";
  row.metrics = std::move(metrics);
  row.candidate_json = R"({"index":)" + std::to_string(index) + "}";
  return row;
}

StoredItem Item(const std::string& object, const std::string& style, const std::string& status,
                int candidates) {
  StoredItem item;
  item.key = object + "-" + style;
  item.object = object;
  item.style = style;
  item.status = status;
  item.candidates = candidates;
  return item;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    lines.push_back(line);
  return lines;
}

// RFC 4180: fields with commas, quotes or newlines are quoted, quotes doubled.
TEST(ResultExport, QuotesCsvFields) {
  EXPECT_EQ(CsvField("plain"), "plain");
  EXPECT_EQ(CsvField("a,b"), "\"a,b\"");
  EXPECT_EQ(CsvField("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(CsvField("two\nlines"), "\"two\nlines\"");
}

// One CSV row per trial; metric columns are the sorted union, empty where a row lacks one.
TEST(ResultExport, WritesOneCsvRowPerTrial) {
  std::vector<ResultRow> rows = {Row("ball", "a", 0, "HELD", {{"slip_distance_m", 0.5}}),
                                 Row("ball", "a", 1, "SLIPPED", {{"epsilon_l1", 0.25}})};
  rows[1].reason = "slipped, badly";
  std::ostringstream out;
  WriteResultsCsv(out, rows);
  std::vector<std::string> lines = Lines(out.str());
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0],
            "item_key,object,style,pose_id,friction,candidate_index,outcome,reason,reachable,"
            "epsilon_l1,slip_distance_m");
  EXPECT_EQ(lines[1], "ball-a,ball,a,0,0.8,0,HELD,ok,0,,0.5");
  EXPECT_EQ(lines[2], "ball-a,ball,a,0,0.8,1,SLIPPED,\"slipped, badly\",0,0.25,");
}

// Success rate is held / trials and metric means are over the trials that report them.
TEST(ResultExport, SummarisesPerObjectAndStyle) {
  std::vector<StoredItem> items = {Item("ball", "a", "done", 3), Item("ball", "b", "failed", 0),
                                   Item("can", "a", "done", 0)};
  std::vector<ResultRow> rows = {
      Row("ball", "a", 0, "HELD", {{"slip_distance_m", 0.001}, {"epsilon_l1", 0.3}}),
      Row("ball", "a", 1, "HELD", {{"slip_distance_m", 0.003}}),
      Row("ball", "a", 2, "DROPPED", {{"slip_distance_m", 0.05}})};
  std::vector<SummaryRow> summary = Summarize(items, rows);
  ASSERT_EQ(summary.size(), 3u);
  EXPECT_EQ(summary[0].object, "ball");
  EXPECT_EQ(summary[0].style, "a");
  EXPECT_EQ(summary[0].trials, 3);
  EXPECT_EQ(summary[0].held, 2);
  EXPECT_DOUBLE_EQ(summary[0].success_rate, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(summary[0].mean_metrics["slip_distance_m"], (0.001 + 0.003 + 0.05) / 3.0);
  EXPECT_DOUBLE_EQ(summary[0].mean_metrics["epsilon_l1"], 0.3);
  EXPECT_EQ(summary[1].style, "b");
  EXPECT_EQ(summary[1].items_failed, 1);
  EXPECT_EQ(summary[2].object, "can");
  EXPECT_EQ(summary[2].items_empty, 1);
  const std::string table = FormatSummaryTable(summary);
  EXPECT_NE(table.find("66.67%"), std::string::npos) << table;
  EXPECT_NE(table.find("mean slip_distance_m"), std::string::npos) << table;
  EXPECT_NE(table.find("(1 failed)"), std::string::npos) << table;
  EXPECT_NE(table.find("total: 3 items (1 failed, 1 without candidates), 3 trials, 2 held"),
            std::string::npos)
      << table;
}

// time_to_stable_s -1 means "never came to rest", not a duration: it stays out of the mean,
// and simulated trials with it are counted as never stable (kinematic ones measure nothing).
TEST(ResultExport, NeverStableIsCountedNotAveraged) {
  std::vector<StoredItem> items = {Item("ball", "a", "done", 3), Item("ball", "k", "done", 1)};
  std::vector<ResultRow> rows = {
      Row("ball", "a", 0, "HELD", {{"time_to_stable_s", 0.5}, {"simulated_s", 2.0}}),
      Row("ball", "a", 1, "HELD", {{"time_to_stable_s", 0.7}, {"simulated_s", 2.0}}),
      Row("ball", "a", 2, "DROPPED", {{"time_to_stable_s", -1.0}, {"simulated_s", 2.0}}),
      Row("ball", "k", 0, "KINEMATIC_CLOSED", {{"time_to_stable_s", -1.0}, {"simulated_s", 0.0}})};
  std::vector<SummaryRow> summary = Summarize(items, rows);
  ASSERT_EQ(summary.size(), 2u);
  EXPECT_DOUBLE_EQ(summary[0].mean_metrics["time_to_stable_s"], 0.6);
  EXPECT_EQ(summary[0].trials_never_stable, 1);
  EXPECT_FALSE(summary[1].mean_metrics.count("time_to_stable_s"));
  EXPECT_EQ(summary[1].trials_never_stable, 0);
  const std::string table = FormatSummaryTable(summary);
  EXPECT_NE(table.find("never stable"), std::string::npos) << table;
  EXPECT_EQ(SummaryToJson(summary)[0]["trials_never_stable"], 1);
}

// A file to be written later is checked now (its folder must take a new file), and a check
// leaves nothing behind.
TEST(ResultExport, ChecksOutputPathsAheadAndLeavesNothing) {
  testing::TempDir dir;
  EXPECT_EQ(WhyNotWritable(""), "");
  EXPECT_EQ(WhyNotWritable("-"), "");
  EXPECT_EQ(WhyNotWritable(dir.File("new.csv")), "");
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
  EXPECT_NE(WhyNotWritable(dir.File("missing/new.csv")).find("does not exist"), std::string::npos);
  EXPECT_NE(WhyNotWritable(dir.path().string()).find("is a folder"), std::string::npos);
  try {
    CheckOutputWritable(dir.File("missing/new.csv"), "--csv");
    ADD_FAILURE() << "no error";
  } catch (const CommandError& e) {
    EXPECT_EQ(e.exit_code(), kExitUsage);
    EXPECT_NE(std::string(e.what()).find("--csv '"), std::string::npos) << e.what();
  }
}

// An output is whole or absent: the old file survives a write that fails part-way, and no
// partial file is left.
TEST(ResultExport, WritesOutputsWholeOrNotAtAll) {
  testing::TempDir dir;
  const std::string path = dir.Write("out.csv", "old\n");
  EXPECT_THROW(WriteOutputFile(path,
                               [](std::ostream& out) {
                                 out << "half";
                                 throw UsageError("disk full");
                               }),
               CommandError);
  EXPECT_EQ(testing::ReadText(path), "old\n");
  WriteOutputFile(path, [](std::ostream& out) { out << "new\n"; });
  EXPECT_EQ(testing::ReadText(path), "new\n");
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
}

// The JSON export carries the campaign, summary, items and results; trajectories on request.
TEST(ResultExport, JsonHasCampaignSummaryItemsAndResults) {
  CampaignRecord campaign;
  campaign.name = "c";
  campaign.hash = "abc";
  campaign.settings = {{"seed", 1}};
  std::vector<ResultRow> rows = {Row("ball", "a", 0, "HELD", {{"slip_distance_m", 0.001}})};
  rows[0].trajectory_json = R"({"samples":[{"t_s":0.5}]})";
  json document = ResultsToJson(campaign, {Item("ball", "a", "done", 1)}, rows);
  EXPECT_EQ(document["campaign"]["name"], "c");
  EXPECT_EQ(document["campaign"]["settings"]["seed"], 1);
  EXPECT_EQ(document["summary"][0]["success_rate"], 1.0);
  EXPECT_EQ(document["items"][0]["status"], "done");
  EXPECT_EQ(document["results"][0]["candidate"]["index"], 0);
  EXPECT_EQ(document["results"][0]["trajectory"]["samples"][0]["t_s"], 0.5);
  rows[0].trajectory_json.reset();
  EXPECT_FALSE(ResultsToJson(campaign, {}, rows)["results"][0].contains("trajectory"));
}

}  // namespace
}  // namespace graspd::client
