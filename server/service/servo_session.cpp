// graspd/server/service/servo_session.cpp: the closed servo loop (servo_session.h).
#include "server/service/servo_session.h"

#include <cmath>
#include <stdexcept>

#include "server/common/strings.h"

namespace graspd::service {
namespace {

plugin::JointTargets ToJoints(const hand::HandState& s) {
  plugin::JointTargets j;
  j.spread_rad = s.spread;
  j.proximal_rad = s.proximal;
  j.distal_rad = s.distal;
  return j;
}

double MaxJointChange(const hand::HandState& a, const hand::HandState& b) {
  double m = std::abs(a.spread - b.spread);
  for (std::size_t k = 0; k < 3; ++k) {
    m = std::max(m, std::abs(a.proximal[k] - b.proximal[k]));
    m = std::max(m, std::abs(a.distal[k] - b.distal[k]));
  }
  return m;
}

}  // namespace

std::vector<plugin::ControllerTarget> TargetsFromCandidates(
    const std::string& style, const std::vector<plugin::GraspCandidate>& candidates) {
  std::vector<plugin::ControllerTarget> targets;
  for (const plugin::GraspCandidate& c : candidates) {
    if (!c.reachable) continue;
    plugin::ControllerTarget t;
    t.style = style;
    t.M_HO = c.M_OH.Reverse();
    t.joints = c.joints;
    targets.push_back(std::move(t));
  }
  return targets;
}

SimulatedServo::SimulatedServo(const sim::ServoSetup& setup,
                               std::vector<plugin::ControllerTarget> targets,
                               plugin::ControllerHandle controller, plugin::OptionValues options,
                               std::unique_ptr<sim::PoseSource> source,
                               const ServoLoopSettings& settings)
    : world_(std::make_unique<sim::ServoWorld>(setup)),
      targets_(std::move(targets)),
      controller_(std::move(controller)),
      options_(std::move(options)),
      source_(std::move(source)),
      settings_(settings) {
  if (targets_.empty()) throw std::invalid_argument("SimulatedServo: no grasp target");
  if (source_ == nullptr) throw std::invalid_argument("SimulatedServo: no pose source");
  last_command_.X_WH = setup.X_WH;
  last_command_.spread_rad = setup.spread_rad;
}

std::string ControlFailure(const absl::StatusOr<plugin::ControlOutput>& out,
                           const plugin::ControllerHandle& controller, std::size_t targets) {
  if (!out.ok()) return std::string(out.status().message());
  if (out->chosen_target < 0 || static_cast<std::size_t>(out->chosen_target) >= targets) {
    return Cat("controller ", controller.info().name, " chose target ", out->chosen_target, " of ",
               targets);
  }
  return "";
}

absl::StatusOr<ServoFrameReport> SimulatedServo::Step() {
  if (finished_) return absl::FailedPreconditionError("the servo loop has already finished");
  ServoFrameReport report;
  report.frame = frame_++;
  const sim::ServoObservation before = world_->Observe();
  report.pose = source_->Estimate(before);
  sim::ServoCommand command = last_command_;
  command.X_WH = before.X_WH;
  command.proximal_speed_rad_s = {0.0, 0.0, 0.0};  // a blind frame: the hand holds still
  bool at_goal = false;
  if (report.pose.ok) {
    plugin::ControlInput in;
    in.hand = &world_->hand().model();
    in.M_HO_estimated = cga::Motor::FromIsometry(before.X_WH.inverse() * report.pose.X_WO);
    in.joints_actual = ToJoints(before.joints);
    in.targets = targets_;
    in.dt_s = world_->control_period_s();
    in.options = options_;
    absl::StatusOr<plugin::ControlOutput> out = controller_.Step(in);
    report.control_error = ControlFailure(out, controller_, targets_.size());
    if (report.control_error.empty()) {
      const plugin::ControllerTarget& target =
          targets_[static_cast<std::size_t>(out->chosen_target)];
      report.controlled = true;
      report.chosen_target = out->chosen_target;
      report.style = target.style;
      report.pose_error = out->pose_error;
      report.desired = out->joints_desired;
      report.velocity_rad_s = out->joint_velocity_rad_s;
      report.note = out->note;
      const Eigen::Isometry3d X_WG = report.pose.X_WO * target.M_HO.Reverse().ToIsometry();
      // A guarded approach: once the palm touches the object the arm stops (its force sensor
      // would say so); the fingers go on closing.
      const bool palm_blocked =
          before.link_touching[static_cast<std::size_t>(sim::HandLink::kPalm)];
      command.X_WH = palm_blocked
                         ? before.X_WH
                         : sim::NextPalmPose(before.X_WH, X_WG, in.dt_s, settings_.approach);
      command.spread_rad = out->joints_desired.spread_rad;
      command.proximal_speed_rad_s = out->joint_velocity_rad_s.proximal_rad;
      // Closed: the arm has stopped (at the goal or on contact) and either the pose matches the
      // target or the hand holds the object with enough links (a squeeze can push the object off
      // its fixture by a few millimetres, and eq. 59 then waits).
      at_goal = (palm_blocked || sim::PalmDistance(command.X_WH, X_WG) <= settings_.done_palm_m) &&
                (out->pose_error <= settings_.done_error ||
                 before.contact_links >= settings_.done_contact_links);
    }
  }
  report.X_WH_command = command.X_WH;
  last_command_ = command;
  if (!world_->Step(command)) {
    // Unstable: nothing more to simulate; Finish() reports why.
    report.truth = world_->Observe();
    report.note = "the simulation became unstable";
    done_ = report.done = true;
    return report;
  }
  report.truth = world_->Observe();
  const double dt = world_->control_period_s();
  const bool still =
      MaxJointChange(before.joints, report.truth.joints) < settings_.settle_speed_rad_s * dt;
  settled_s_ = (at_goal && still) ? settled_s_ + dt : 0.0;
  done_ = settled_s_ >= settings_.settle_s - 1e-12 || frame_ >= settings_.max_frames;
  report.done = done_;
  return report;
}

absl::StatusOr<sim::ServoOutcome> SimulatedServo::Finish() {
  if (finished_) return absl::FailedPreconditionError("the servo loop has already finished");
  finished_ = true;
  return world_->Lift();
}

}  // namespace graspd::service
