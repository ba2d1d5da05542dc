#include "client/report/report_data.h"

#include <google/protobuf/util/json_util.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <exception>
#include <filesystem>

#include "client/exit_codes.h"
#include "client/report/hand_scene.h"
#include "client/report/object_scene.h"
#include "client/summary.h"
#include "graspd/v1/types.pb.h"
#include "server/common/strings.h"

namespace graspd::client::report {
namespace {

using nlohmann::json;

constexpr std::size_t kIdHexDigits = 12;

// Samples of a scene in the report: the viewer interpolates between them, and 200 samples of a
// few seconds' trial are smoother than the eye needs. `graspctl view` keeps every sample.
constexpr std::size_t kMaxSamplesPerReportScene = 200;

template <typename Message>
bool ParseProtoJson(const std::string& text, Message* message) {
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = true;  // a newer graspctl may store more
  return google::protobuf::util::JsonStringToMessage(text, message, options).ok();
}

Eigen::Isometry3d FromProto(const v1::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() =
      Eigen::Vector3d(pose.position_m().x(), pose.position_m().y(), pose.position_m().z());
  if (pose.has_orientation()) {
    const v1::Quaternion& q = pose.orientation();
    Eigen::Quaterniond rotation(q.w(), q.x(), q.y(), q.z());
    if (rotation.norm() > 0.0) X.linear() = rotation.normalized().toRotationMatrix();
  }
  return X;
}

hand::HandState FromProto(const v1::JointState& joints) {
  hand::HandState state;
  state.spread = joints.spread_rad();
  for (int k = 0; k < 3; ++k) {
    if (k < joints.proximal_rad_size())
      state.proximal[static_cast<std::size_t>(k)] = joints.proximal_rad(k);
    if (k < joints.distal_rad_size())
      state.distal[static_cast<std::size_t>(k)] = joints.distal_rad(k);
  }
  return state;
}

json VectorJson(const v1::Vector3& v) {
  return {v.x(), v.y(), v.z()};
}

std::string LinkName(v1::ContactLink link) {
  switch (link) {
    case v1::CONTACT_LINK_FINGER_1:
      return "F1";
    case v1::CONTACT_LINK_FINGER_2:
      return "F2";
    case v1::CONTACT_LINK_FINGER_3:
      return "F3";
    case v1::CONTACT_LINK_PALM:
      return "palm";
    default:
      return "?";
  }
}

json ContactJson(const v1::Contact& contact) {
  json out = {{"link", LinkName(contact.link())},
              {"position_m", VectorJson(contact.position_in_object_m())},
              {"normal", VectorJson(contact.outward_normal_in_object())},
              {"force_weight", contact.force_weight()}};
  if (contact.normal_force_n() != 0.0) out["normal_force_n"] = contact.normal_force_n();
  if (!contact.link_part().empty()) out["link_part"] = contact.link_part();
  return out;
}

json LinkPosesJson(const LinkPoses& poses) {
  json out = json::array();
  for (const Eigen::Isometry3d& X : poses)
    out.push_back(PoseJson(X));
  return out;
}

// Indices of at most `limit` samples spread evenly over [0, count), first and last included.
std::vector<std::size_t> PickSamples(std::size_t count, std::size_t limit) {
  std::vector<std::size_t> picked;
  if (limit == 0 || count <= limit) {
    for (std::size_t i = 0; i < count; ++i)
      picked.push_back(i);
    return picked;
  }
  for (std::size_t j = 0; j < limit; ++j)
    picked.push_back(j * (count - 1) / (limit - 1));
  return picked;
}

json BuildScene(const ResultRow& row, const HandScene& hand, std::size_t max_samples) {
  v1::GraspCandidate candidate;
  v1::Trajectory trajectory;
  if (!ParseProtoJson(row.candidate_json, &candidate) || !row.trajectory_json ||
      !ParseProtoJson(*row.trajectory_json, &trajectory)) {
    return nullptr;
  }
  json scene = {{"object", row.object}, {"friction", row.friction}};
  json t_s = json::array(), links = json::array(), object = json::array(),
       contact_count = json::array();
  for (std::size_t i :
       PickSamples(static_cast<std::size_t>(trajectory.samples_size()), max_samples)) {
    const v1::TrajectorySample& sample = trajectory.samples(static_cast<int>(i));
    t_s.push_back(sample.t_s());
    links.push_back(LinkPosesJson(
        hand.BodyPoses(FromProto(sample.palm_pose_in_world()), FromProto(sample.joints()))));
    object.push_back(PoseJson(FromProto(sample.object_pose_in_world())));
    contact_count.push_back(sample.contact_count());
  }
  scene["t_s"] = std::move(t_s);
  scene["links"] = std::move(links);
  scene["object_pose"] = std::move(object);
  scene["contact_count"] = std::move(contact_count);
  json events = json::array();
  for (const v1::TrajectoryEvent& event : trajectory.events())
    events.push_back({{"t_s", event.t_s()}, {"what", event.what()}});
  scene["events"] = std::move(events);

  json planned_contacts = json::array();
  for (const v1::Contact& contact : candidate.contacts())
    planned_contacts.push_back(ContactJson(contact));
  scene["planned"] = {
      {"contacts", std::move(planned_contacts)},
      {"links", LinkPosesJson(hand.BodyPoses(FromProto(candidate.hand_pose_in_object()),
                                             FromProto(candidate.joint_targets())))}};
  // The trial's own contacts at the end of closing, when the database holds them (as a
  // "contacts_at_close" list beside the trajectory's samples, in the proto's JSON form).
  const json stored = json::parse(*row.trajectory_json, nullptr, /*allow_exceptions=*/false);
  if (stored.is_object() && stored.contains("contacts_at_close")) {
    json real = json::array();
    for (const json& item : stored["contacts_at_close"]) {
      v1::Contact contact;
      if (ParseProtoJson(item.dump(), &contact)) real.push_back(ContactJson(contact));
    }
    scene["real_contacts"] = std::move(real);
  }
  return scene;
}

json SettingsOrEmpty(const std::optional<CampaignRecord>& campaign) {
  return campaign && campaign->settings.is_object() ? campaign->settings : json::object();
}

// The campaign file a database names. graspctl stores it absolute; databases written before
// that hold it as typed, relative to the folder the campaign ran in, which is most often the
// database's own folder (the default --db), so that is tried when the cwd has no such file.
std::string CampaignFileOf(const ResultStore& store,
                           const std::optional<CampaignRecord>& campaign) {
  if (!campaign || campaign->source_path.empty()) return "";
  const std::filesystem::path stored(campaign->source_path);
  std::error_code ignored;
  if (stored.is_absolute() || std::filesystem::is_regular_file(stored, ignored)) {
    return stored.string();
  }
  const std::filesystem::path beside_db =
      std::filesystem::path(store.path()).parent_path() / stored;
  return std::filesystem::is_regular_file(beside_db, ignored) ? beside_db.string()
                                                              : stored.string();
}

}  // namespace

std::string TrialId(const ResultRow& row) {
  return Cat(row.item_key.substr(0, kIdHexDigits), "-", row.candidate_index);
}

std::string ResolveTrialId(const std::vector<ResultRow>& rows, const std::string& text) {
  if (rows.empty()) throw UsageError("the database has no trials");
  if (text.size() > 1 && text[0] == '#') {
    std::size_t n = 0;
    try {
      n = std::stoul(text.substr(1));
    } catch (const std::exception&) {
      n = 0;
    }
    if (n < 1 || n > rows.size()) {
      throw UsageError(Cat("trial '", text, "': expected #1 to #", rows.size()));
    }
    return TrialId(rows[n - 1]);
  }
  std::vector<std::string> matches;
  for (const ResultRow& row : rows) {
    const std::string id = TrialId(row);
    if (id == text) return id;
    if (!text.empty() && id.rfind(text, 0) == 0) matches.push_back(id);
  }
  if (matches.size() == 1) return matches.front();
  std::string some;
  for (std::size_t i = 0; i < rows.size() && i < 5; ++i)
    some += Cat(i ? ", " : "", TrialId(rows[i]));
  throw UsageError(Cat("trial '", text, "': ",
                       matches.empty() ? "no trial has this id" : "more than one trial matches",
                       " (ids look like ", some, "; or use #N for the N-th of ", rows.size(), ")"));
}

nlohmann::json BuildReportData(ResultStore& store, const ReportOptions& options) {
  const std::optional<CampaignRecord> campaign = store.LoadCampaign();
  const std::vector<StoredItem> items = store.LoadItems();
  const std::vector<ResultRow> rows = store.LoadResults(/*with_trajectories=*/true);
  const json settings = SettingsOrEmpty(campaign);

  std::optional<std::string> only_id;
  if (options.only_trial) only_id = ResolveTrialId(rows, *options.only_trial);

  json doc = {{"format", "graspd.report.v1"},
              {"database", std::filesystem::path(store.path()).filename().string()}};
  doc["campaign"] = campaign ? json{{"name", campaign->name},
                                    {"hash", campaign->hash},
                                    {"source_path", campaign->source_path},
                                    {"created_at", campaign->created_at},
                                    {"settings", settings}}
                             : json{{"name", "(no campaign)"}, {"settings", settings}};
  const std::vector<SummaryRow> summary = Summarize(items, rows);
  doc["summary"] = SummaryToJson(summary);
  json objects = json::array(), styles = json::array();
  for (const SummaryRow& row : summary) {
    if (std::find(objects.begin(), objects.end(), row.object) == objects.end()) {
      objects.push_back(row.object);
    }
    if (std::find(styles.begin(), styles.end(), row.style) == styles.end()) {
      styles.push_back(row.style);
    }
  }
  doc["objects"] = std::move(objects);
  doc["styles"] = std::move(styles);

  const std::string preset = StringField(settings, "hand_preset");
  std::optional<HandScene> hand;
  try {
    hand = HandScene::ForPreset(preset);
    doc["hand"] = hand->ShapesJson();
  } catch (const std::exception& error) {
    doc["notes"].push_back(Cat("no 3D scenes: hand preset '", preset, "': ", error.what()));
  }

  std::set<std::string> objects_in_scenes;
  json trials = json::array();
  json scenes = json::object();
  int n = 0;
  for (const ResultRow& row : rows) {
    const std::string id = TrialId(row);
    json trial = {{"id", id},
                  {"n", ++n},
                  {"object", row.object},
                  {"style", row.style},
                  {"candidate_index", row.candidate_index},
                  {"friction", row.friction},
                  {"pose_id", row.pose_id},
                  {"outcome", row.outcome},
                  {"reason", row.reason},
                  {"score", row.score},
                  {"reachable", row.reachable},
                  {"has_trajectory", row.trajectory_json.has_value()},
                  {"metrics", row.metrics}};
    const bool wanted = only_id ? id == *only_id : scenes.size() < options.max_scenes;
    bool has_scene = false;
    if (hand && wanted && row.trajectory_json) {
      json scene = BuildScene(row, *hand, only_id ? 0 : kMaxSamplesPerReportScene);
      if (!scene.is_null()) {
        scenes[id] = std::move(scene);
        objects_in_scenes.insert(row.object);
        has_scene = true;
      }
    }
    trial["has_scene"] = has_scene;
    if (!only_id || id == *only_id) trials.push_back(std::move(trial));
  }
  doc["trials"] = std::move(trials);
  doc["scenes"] = std::move(scenes);
  doc["trial_count"] = rows.size();
  if (only_id) doc["only_trial"] = *only_id;

  // Meshes only for the objects a scene shows.
  json wanted_objects = json::array();
  if (settings.contains("objects") && settings["objects"].is_array()) {
    for (const json& object : settings["objects"]) {
      if (objects_in_scenes.count(StringField(object, "name"))) wanted_objects.push_back(object);
    }
  }
  const ObjectMeshes meshes = BuildObjectMeshes(wanted_objects, CampaignFileOf(store, campaign));
  doc["meshes"] = meshes.meshes;
  doc["missing_meshes"] = meshes.missing;
  return doc;
}

}  // namespace graspd::client::report
