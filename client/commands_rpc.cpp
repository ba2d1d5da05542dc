// The single-RPC subcommands: health, plugins, upload, plan, evaluate, kinematics.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "client/commands.h"
#include "client/exit_codes.h"
#include "client/health_check.h"
#include "client/proto_json.h"
#include "server/common/strings.h"

namespace graspd::client {
namespace {

using nlohmann::json;

// Default deadlines, seconds: a health probe answers at once; planning is interactive;
// an evaluation runs physics for every candidate.
constexpr double kHealthTimeout_s = 5.0;
constexpr double kQueryTimeout_s = 60.0;
constexpr double kEvaluateTimeout_s = 600.0;

void CheckRpc(const grpc::Status& status, const char* rpc) {
  if (!status.ok()) throw CommandError(kExitRpc, Cat(rpc, " failed: ", FormatStatus(status)));
}

std::string Number(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.4g", value);
  return text;
}

std::string Vector(const v1::Vector3& v) {
  return Cat("[", Number(v.x()), ", ", Number(v.y()), ", ", Number(v.z()), "]");
}

std::string KindName(v1::PluginKind kind) {
  switch (kind) {
    case v1::PLUGIN_KIND_GRASP_STYLE:
      return "grasp style";
    case v1::PLUGIN_KIND_CONTROLLER:
      return "controller";
    default:
      return "unspecified";
  }
}

std::string OptionValueText(const v1::OptionValue& value) {
  switch (value.value_case()) {
    case v1::OptionValue::kNumber:
      return Number(value.number());
    case v1::OptionValue::kInteger:
      return std::to_string(value.integer());
    case v1::OptionValue::kFlag:
      return value.flag() ? "true" : "false";
    case v1::OptionValue::kText:
      return "'" + value.text() + "'";
    default:
      return "none";
  }
}

std::string MetricsText(const google::protobuf::RepeatedPtrField<v1::Metric>& metrics) {
  std::string text;
  for (const v1::Metric& metric : metrics) {
    text += Cat(text.empty() ? "" : " ", metric.name(), "=", Number(metric.value()));
  }
  return text;
}

void PrintPlanHeader(const v1::StylePlan& plan) {
  if (plan.candidates_size() == 0) {
    std::printf(
        "%s: no candidates (%s)\n", plan.plugin().c_str(),
        plan.reason_if_empty().empty() ? "no reason given" : plan.reason_if_empty().c_str());
    return;
  }
  std::printf("%s: %d candidates in %s s\n", plan.plugin().c_str(), plan.candidates_size(),
              Number(plan.planning_time_s()).c_str());
}

void PrintCandidate(const v1::GraspCandidate& candidate) {
  std::printf("  #%d  score %s  %s  miss %s m  contacts %d  %s\n", candidate.index(),
              Number(candidate.score()).c_str(),
              candidate.reachable() ? "reachable" : "NOT reachable",
              Number(candidate.reach_miss_m()).c_str(), candidate.contacts_size(),
              MetricsText(candidate.metrics()).c_str());
}

std::vector<v1::StyleSelection> Styles(const std::vector<std::string>& flags) {
  std::vector<v1::StyleSelection> styles;
  for (const std::string& flag : flags.empty() ? DefaultStyles() : flags) {
    styles.push_back(StyleFromFlag(flag).selection);
  }
  return styles;
}

}  // namespace

const std::vector<std::string>& DefaultStyles() {
  static const std::vector<std::string> kStyles = {
      "graspd.style.three_point", "graspd.style.base_plane", "graspd.style.parallel"};
  return kStyles;
}

int RunHealth(const GlobalOptions& global, const HealthFlags& flags) {
  ServerSession session(global, kHealthTimeout_s);
  // Each server of a list is asked on its own channel: through the balanced channel a health
  // call would reach just one of them.
  std::vector<std::pair<std::string, HealthReport>> reports;
  if (session.target().endpoints.size() > 1) {
    for (const std::string& endpoint : session.target().endpoints) {
      ChannelTarget single{endpoint, {endpoint}, session.target().tls_host};
      reports.emplace_back(endpoint, CheckHealth(MakeChannel(single, global.tls),
                                                 session.call_options(), flags.service));
    }
  } else {
    reports.emplace_back(session.target().target,
                         CheckHealth(session.channel(), session.call_options(), flags.service));
  }
  bool all_serving = true;
  json out = json::array();
  for (const auto& [endpoint, report] : reports) {
    all_serving = all_serving && report.ok();
    std::string status =
        report.status.ok() ? ServingStatusName(report.serving) : FormatStatus(report.status);
    if (flags.json) {
      json entry = {{"server", endpoint}, {"serving", report.ok()}};
      if (report.status.ok()) {
        entry["status"] = ServingStatusName(report.serving);
      } else {
        entry["status"] = "RPC_FAILED";
        entry["error"] = FormatStatus(report.status);
      }
      out.push_back(entry);
    } else {
      std::printf("%s  %s\n", endpoint.c_str(), status.c_str());
    }
  }
  if (flags.json) std::printf("%s\n", json{{"servers", out}}.dump(2).c_str());
  return all_serving ? kExitOk : kExitRpc;
}

int RunPlugins(const GlobalOptions& global, const PluginsFlags& flags) {
  ServerSession session(global, kQueryTimeout_s);
  v1::ListPluginsResponse response;
  CheckRpc(session.client().ListPlugins(&response), "ListPlugins");
  if (flags.json) {
    std::printf("%s\n", ProtoToJsonText(response, true).c_str());
    return kExitOk;
  }
  for (const v1::PluginDescription& plugin : response.plugins()) {
    std::printf("%-32s %-12s %-8s %s\n", plugin.name().c_str(), KindName(plugin.kind()).c_str(),
                plugin.version().c_str(), plugin.summary().c_str());
    if (!flags.verbose) continue;
    for (const v1::OptionDescription& option : plugin.options()) {
      std::printf("    %s (%s%s) default %s, [%s, %s]: %s\n", option.name().c_str(),
                  option.type().c_str(),
                  option.unit().empty() ? "" : (", " + option.unit()).c_str(),
                  OptionValueText(option.default_value()).c_str(), Number(option.min()).c_str(),
                  Number(option.max()).c_str(), option.description().c_str());
    }
  }
  return kExitOk;
}

int RunUpload(const GlobalOptions& global, const UploadFlags& flags) {
  ObjectEntry object = ObjectFromFlags(flags.object, /*allow_object_id=*/false);
  ServerSession session(global, kQueryTimeout_s);
  v1::UploadObjectRequest request;
  *request.mutable_object() = object.spec;
  v1::UploadObjectResponse response;
  CheckRpc(session.client().UploadObject(request, &response), "UploadObject");
  if (flags.json) {
    std::printf("%s\n", ProtoToJsonText(response, true).c_str());
    return kExitOk;
  }
  const v1::ObjectSummary& summary = response.summary();
  std::printf("object_id         %s%s\n", summary.object_id().c_str(),
              response.already_cached() ? "  (already cached)" : "");
  std::printf("kind              %s\n", summary.kind().c_str());
  std::printf("triangles         %lld\n", static_cast<long long>(summary.triangle_count()));
  std::printf("bounding box (m)  %s .. %s\n", Vector(summary.bounding_box_min_m()).c_str(),
              Vector(summary.bounding_box_max_m()).c_str());
  std::printf("volume (m^3)      %s\n", Number(summary.volume_m3()).c_str());
  std::printf("mass (kg)         %s\n", Number(summary.mass_kg()).c_str());
  std::printf("centre of mass    %s m\n", Vector(summary.centre_of_mass_m()).c_str());
  for (const std::string& repair : summary.repairs()) {
    std::printf("repair            %s\n", repair.c_str());
  }
  return kExitOk;
}

int RunPlan(const GlobalOptions& global, const PlanFlags& flags) {
  ObjectEntry object = ObjectFromFlags(flags.object, /*allow_object_id=*/true);
  v1::PlanGraspsRequest request;
  *request.mutable_object() = object.spec;
  for (const v1::StyleSelection& style : Styles(flags.styles))
    *request.add_styles() = style;
  request.set_friction_coefficient(flags.friction);
  request.set_seed(flags.seed);
  request.set_hand_preset(flags.hand_preset);
  ServerSession session(global, kQueryTimeout_s);
  v1::PlanGraspsResponse response;
  CheckRpc(session.client().PlanGrasps(request, &response), "PlanGrasps");
  if (flags.json) {
    std::printf("%s\n", ProtoToJsonText(response, true).c_str());
    return kExitOk;
  }
  std::printf("object %s (%s)\n", response.object().object_id().c_str(),
              response.object().kind().c_str());
  for (const v1::StylePlan& plan : response.plans()) {
    PrintPlanHeader(plan);
    for (const v1::GraspCandidate& candidate : plan.candidates())
      PrintCandidate(candidate);
  }
  return kExitOk;
}

int RunEvaluate(const GlobalOptions& global, const EvaluateFlags& flags) {
  ObjectEntry object = ObjectFromFlags(flags.object, /*allow_object_id=*/true);
  v1::EvaluateGraspsRequest request;
  *request.mutable_object() = object.spec;
  for (const v1::StyleSelection& style : Styles(flags.styles))
    *request.add_styles() = style;
  *request.mutable_protocol() =
      ProtocolFromFlags(flags.protocol, flags.thresholds, flags.time_step_s).protocol;
  request.mutable_protocol()->set_friction_coefficient(flags.friction);
  request.set_mode(ParseMode(YamlValue::Root(YAML::Node(flags.mode), "--mode", false)));
  request.set_seed(flags.seed);
  request.set_trajectory_rate_hz(flags.trajectory_hz);
  request.set_max_trajectory_samples(flags.max_trajectory_samples);
  request.set_hand_preset(flags.hand_preset);
  if (!flags.pose.empty()) {
    if (flags.pose.size() != 3 && flags.pose.size() != 4) {
      throw UsageError("--pose: expected x,y,z or x,y,z,yaw (metres, radians)");
    }
    v1::Pose* X_WO = request.mutable_object_pose_in_world();
    X_WO->mutable_position_m()->set_x(flags.pose[0]);
    X_WO->mutable_position_m()->set_y(flags.pose[1]);
    X_WO->mutable_position_m()->set_z(flags.pose[2]);
    double yaw = flags.pose.size() == 4 ? flags.pose[3] : 0.0;
    X_WO->mutable_orientation()->set_w(std::cos(0.5 * yaw));
    X_WO->mutable_orientation()->set_z(std::sin(0.5 * yaw));
  }
  ServerSession session(global, kEvaluateTimeout_s);
  bool done = false;
  auto on_event = [&](const v1::EvaluateGraspsEvent& event) {
    if (flags.json) {
      std::printf("%s\n", ProtoToJsonText(event).c_str());
      std::fflush(stdout);
      done = done || event.has_done();
      return true;
    }
    switch (event.event_case()) {
      case v1::EvaluateGraspsEvent::kProgress:
        std::printf("[%s] %d/%d\n", event.progress().stage().c_str(),
                    event.progress().candidates_done(), event.progress().candidates_total());
        break;
      case v1::EvaluateGraspsEvent::kPlan:
        PrintPlanHeader(event.plan());
        break;
      case v1::EvaluateGraspsEvent::kOutcome: {
        const auto& outcome = event.outcome();
        std::string outcome_name = v1::Outcome_Name(outcome.trial().outcome());
        if (outcome_name.rfind("OUTCOME_", 0) == 0) outcome_name = outcome_name.substr(8);
        std::printf("  %s #%d: %s  slip %s m  %s s%s%s\n", outcome.candidate().style().c_str(),
                    outcome.candidate().index(), outcome_name.c_str(),
                    Number(outcome.trial().slip_distance_m()).c_str(),
                    Number(outcome.trial().wall_s()).c_str(),
                    outcome.trial().reason().empty() ? "" : "  ", outcome.trial().reason().c_str());
        break;
      }
      case v1::EvaluateGraspsEvent::kDone:
        done = true;
        std::printf("done: %d of %d candidates held in %s s\n", event.done().held(),
                    event.done().candidates(), Number(event.done().wall_s()).c_str());
        break;
      default:
        break;
    }
    std::fflush(stdout);
    return true;
  };
  CheckRpc(session.client().EvaluateGrasps(request, on_event), "EvaluateGrasps");
  if (!done) throw CommandError(kExitRpc, "EvaluateGrasps: the stream ended without a done event");
  return kExitOk;
}

int RunKinematics(const GlobalOptions& global, const KinematicsFlags& flags) {
  v1::GetHandKinematicsRequest request;
  request.mutable_joints()->set_spread_rad(flags.spread_rad);
  auto fill = [](const std::vector<double>& values, const char* flag,
                 google::protobuf::RepeatedField<double>* out) {
    if (values.empty()) {
      for (int i = 0; i < 3; ++i)
        out->Add(0.0);
      return;
    }
    if (values.size() != 3) throw UsageError(Cat(flag, ": expected three angles (F1,F2,F3)"));
    for (double value : values)
      out->Add(value);
  };
  fill(flags.proximal_rad, "--proximal", request.mutable_joints()->mutable_proximal_rad());
  fill(flags.distal_rad, "--distal", request.mutable_joints()->mutable_distal_rad());
  request.set_hand_preset(flags.hand_preset);
  ServerSession session(global, kQueryTimeout_s);
  v1::GetHandKinematicsResponse response;
  CheckRpc(session.client().GetHandKinematics(request, &response), "GetHandKinematics");
  if (flags.json) {
    std::printf("%s\n", ProtoToJsonText(response, true).c_str());
    return kExitOk;
  }
  std::printf("frame: %s\n", response.frame().c_str());
  for (const v1::FingerKinematics& finger : response.fingers()) {
    std::printf("F%d fingertip %s m  proximal joint %s m  distal joint %s m\n", finger.finger(),
                Vector(finger.fingertip_m()).c_str(), Vector(finger.proximal_joint_m()).c_str(),
                Vector(finger.distal_joint_m()).c_str());
  }
  return kExitOk;
}

}  // namespace graspd::client
