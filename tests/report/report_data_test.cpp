// Tests of client/report/report_data.h: what the page is given, from a results database.
#include "client/report/report_data.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "client/exit_codes.h"
#include "client/report/report_command.h"
#include "client/report/report_html.h"
#include "tests/client/test_support.h"

namespace graspd::client::report {
namespace {

using testing::TempDir;

// Two samples of a trial: the hand open, then closed; the object lifted 1 cm.
constexpr const char* kTrajectory = R"({"samples": [
  {"t_s": 0.0, "joints": {"spread_rad": 0.2, "proximal_rad": [0, 0, 0], "distal_rad": [0, 0, 0]},
   "palm_pose_in_world": {"position_m": {"z": 0.15}, "orientation": {"w": 0, "x": 1}},
   "object_pose_in_world": {"position_m": {}, "orientation": {"w": 1}}},
  {"t_s": 0.5, "joints": {"spread_rad": 0.2, "proximal_rad": [1, 1, 1], "distal_rad": [0.3, 0.3, 0.3]},
   "palm_pose_in_world": {"position_m": {"z": 0.16}, "orientation": {"w": 0, "x": 1}},
   "object_pose_in_world": {"position_m": {"z": 0.01}, "orientation": {"w": 1}}, "contact_count": 3}],
  "events": [{"t_s": 0.5, "what": "closing done: 3 contact points on 3 links"}]})";

constexpr const char* kCandidate = R"({"style": "s", "contacts": [
  {"link": "CONTACT_LINK_FINGER_1", "position_in_object_m": {"x": 0.04}, "outward_normal_in_object": {"x": 1}},
  {"link": "CONTACT_LINK_FINGER_3", "position_in_object_m": {"x": -0.04}, "outward_normal_in_object": {"x": -1}}],
  "hand_pose_in_object": {"position_m": {"z": 0.15}, "orientation": {"w": 0, "x": 1}},
  "joint_targets": {"spread_rad": 0.2, "proximal_rad": [1, 1, 1], "distal_rad": [0.3, 0.3, 0.3]}})";

struct Fixture {
  TempDir dir;
  std::unique_ptr<ResultStore> store;
  std::vector<std::string> keys;
};

// A database with one ball and one box item, each with one trial; the ball's has a trajectory
// whose stored JSON may carry the trial's contacts too.
std::unique_ptr<Fixture> MakeStore(bool with_real_contacts) {
  auto fixture = std::make_unique<Fixture>();
  const std::string text = R"(campaign: unit
objects:
  - {name: ball, sphere: {radius_m: 0.04}}
  - {name: box, box: {size_m: [0.05, 0.05, 0.05]}}
styles: [s]
)";
  auto spec = std::make_shared<CampaignSpec>(ParseCampaign(YamlValue::Parse(text, "c.yaml"), ""));
  const CampaignPlan plan = ExpandCampaign(spec);
  fixture->store = ResultStore::Open(fixture->dir.File("r.sqlite"));
  fixture->store->AdoptCampaign(plan, false);
  std::vector<const WorkItem*> items;
  for (const WorkItem& item : plan.items)
    items.push_back(&item);
  fixture->store->RegisterItems(plan, items);
  for (const WorkItem& item : plan.items) {
    ResultRow row;
    row.item_key = item.key;
    row.object = plan.ObjectName(item);
    row.style = "s";
    row.friction = 0.8;
    row.outcome = row.object == "ball" ? "HELD" : "DROPPED";
    row.metrics = {{"epsilon_l1", 0.2}, {"wall_s", 0.01}};
    row.candidate_json = kCandidate;
    if (row.object == "ball") {
      nlohmann::json trajectory = nlohmann::json::parse(kTrajectory);
      if (with_real_contacts) {
        trajectory["contacts_at_close"] = nlohmann::json::parse(
            R"([{"link": "CONTACT_LINK_PALM", "position_in_object_m": {"z": 0.04},
                 "outward_normal_in_object": {"z": 1}, "normal_force_n": 2.5}])");
      }
      row.trajectory_json = trajectory.dump();
    }
    ItemResult result;
    result.rows = {row};
    result.candidates = 1;
    result.held = row.outcome == "HELD";
    fixture->store->RecordDone(item.key, result);
    fixture->keys.push_back(item.key);
  }
  return fixture;
}

// Every trial is listed; the one with a trajectory gets a scene with nine link poses per
// sample, the object's mesh, the planned contacts and the planned hand.
TEST(ReportData, TrialsAndScenes) {
  auto fixture = MakeStore(false);
  const nlohmann::json doc = BuildReportData(*fixture->store, ReportOptions{});
  ASSERT_EQ(doc["trials"].size(), 2u);
  EXPECT_EQ(doc["objects"], nlohmann::json({"ball", "box"}));
  ASSERT_EQ(doc["scenes"].size(), 1u);
  const std::string id = fixture->keys[0].substr(0, 12) + "-0";
  ASSERT_TRUE(doc["scenes"].contains(id)) << doc["scenes"].dump().substr(0, 200);
  const nlohmann::json& scene = doc["scenes"][id];
  ASSERT_EQ(scene["links"].size(), 2u);
  EXPECT_EQ(scene["links"][1].size(), 9u);
  EXPECT_EQ(scene["planned"]["contacts"].size(), 2u);
  EXPECT_EQ(scene["planned"]["contacts"][1]["link"], "F3");
  EXPECT_EQ(scene["planned"]["links"].size(), 9u);
  EXPECT_FALSE(scene.contains("real_contacts"));
  EXPECT_DOUBLE_EQ(scene["object_pose"][1][2].get<double>(), 0.01);
  // The palm's pose is the sample's: the palm body frame is H.
  EXPECT_DOUBLE_EQ(scene["links"][1][0][2].get<double>(), 0.16);
  ASSERT_TRUE(doc["meshes"].contains("ball"));
  EXPECT_FALSE(doc["meshes"].contains("box"));  // no scene shows it
  EXPECT_GT(doc["meshes"]["ball"]["triangles"].size(), 300u);
  EXPECT_TRUE(doc["trials"][0]["has_scene"]);
  EXPECT_FALSE(doc["trials"][1]["has_scene"]);
}

// A trial's own contacts, when stored beside its trajectory, reach the scene.
TEST(ReportData, RealContactsWhenStored) {
  auto fixture = MakeStore(true);
  const nlohmann::json doc = BuildReportData(*fixture->store, ReportOptions{});
  const nlohmann::json& scene = doc["scenes"].begin().value();
  ASSERT_EQ(scene["real_contacts"].size(), 1u);
  EXPECT_EQ(scene["real_contacts"][0]["link"], "palm");
  EXPECT_DOUBLE_EQ(scene["real_contacts"][0]["normal_force_n"].get<double>(), 2.5);
}

// --max-scenes 0 embeds no scene (and no mesh); every trial is still listed.
TEST(ReportData, MaxScenesLimitsEmbedding) {
  auto fixture = MakeStore(false);
  ReportOptions options;
  options.max_scenes = 0;
  const nlohmann::json doc = BuildReportData(*fixture->store, options);
  EXPECT_EQ(doc["trials"].size(), 2u);
  EXPECT_TRUE(doc["scenes"].empty());
  EXPECT_TRUE(doc["meshes"].empty());
}

// Trials are named by id, unique prefix or #N; anything else is a usage error that says why.
TEST(ReportData, ResolvesTrialIds) {
  auto fixture = MakeStore(false);
  const std::vector<ResultRow> rows = fixture->store->LoadResults(false);
  const std::string first = TrialId(rows[0]);
  EXPECT_EQ(ResolveTrialId(rows, first), first);
  EXPECT_EQ(ResolveTrialId(rows, first.substr(0, 10)), first);
  EXPECT_EQ(ResolveTrialId(rows, "#2"), TrialId(rows[1]));
  try {
    ResolveTrialId(rows, "#3");
    FAIL() << "no exception";
  } catch (const CommandError& error) {
    EXPECT_EQ(error.exit_code(), kExitUsage);
    EXPECT_NE(std::string(error.what()).find("#1 to #2"), std::string::npos) << error.what();
  }
  try {
    ResolveTrialId(rows, "zz");
    FAIL() << "no exception";
  } catch (const CommandError& error) {
    EXPECT_NE(std::string(error.what()).find("no trial has this id"), std::string::npos);
  }
}

// The report goes beside the database unless told otherwise.
TEST(ReportData, DefaultReportPath) {
  EXPECT_EQ(DefaultReportPath("runs/q.sqlite"), "runs/q.html");
  EXPECT_EQ(DefaultReportPath("runs/q.db"), "runs/q.db.html");
}

// WriteReport leaves one complete page and no partial file.
TEST(ReportData, WriteReportWritesOnePage) {
  auto fixture = MakeStore(false);
  const std::string path = fixture->dir.File("r.html");
  WriteReport(*fixture->store, path, ReportOptions{});
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  const std::string page = text.str();
  EXPECT_EQ(page.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(page.find("</html>"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
}

}  // namespace
}  // namespace graspd::client::report
