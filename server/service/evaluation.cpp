// graspd/server/service/evaluation.cpp
#include "server/service/evaluation.h"

#include <algorithm>
#include <cmath>
#include <variant>

#include "server/common/strings.h"
#include "server/service/hand_conversion.h"
#include "server/service/number_checks.h"
#include "server/service/proto_geometry.h"

namespace graspd::service {
namespace {

// Every number here has 0 for "the preset's value" (the callers substitute it).
absl::Status InRange(double value, double lo, double hi, bool lo_open, const std::string& field,
                     const char* unit) {
  return CheckInRange(value, lo, hi, lo_open, /*zero_is_default=*/true, field, unit);
}

// 0 means "the preset's value"; anything else must lie in (lo, hi].
absl::StatusOr<double> OrDefault(double value, double fallback, double lo, double hi,
                                 const std::string& field, const char* unit) {
  if (value == 0.0) return fallback;
  if (absl::Status s = InRange(value, lo, hi, true, field, unit); !s.ok()) return s;
  return value;
}

// The lift preset's own move and hold (sim::LiftPhase's and sim::HoldPhase's defaults).
const sim::LiftPhase kPresetLift;
const sim::HoldPhase kPresetHold;

// A lift of `height_m`: a higher lift takes longer, so that the palm's peak acceleration
// (SmoothStep: 5.77 h / T^2) never exceeds the preset's and a tall lift does not turn into a
// shake; a lower one keeps the preset's duration.
double LiftDuration(double height_m) {
  return kPresetLift.duration_s * std::sqrt(std::max(1.0, height_m / kPresetLift.distance_m));
}

// Sets every Lift and Hold phase of `protocol` from the request's LiftProtocol.
absl::Status ApplyLift(const v1::LiftProtocol& lift, const std::string& field,
                       sim::TrialProtocol& protocol) {
  absl::StatusOr<double> height = OrDefault(lift.lift_height_m(), kPresetLift.distance_m, 0.0, 1.0,
                                            field + ".lift_height_m", "m");
  if (!height.ok()) return height.status();
  absl::StatusOr<double> hold =
      OrDefault(lift.hold_s(), kPresetHold.duration_s, 0.0, 10.0, field + ".hold_s", "s");
  if (!hold.ok()) return hold.status();
  for (sim::Phase& phase : protocol.phases) {
    if (auto* up = std::get_if<sim::LiftPhase>(&phase)) {
      up->distance_m = *height;
      up->duration_s = LiftDuration(*height);
    } else if (auto* still = std::get_if<sim::HoldPhase>(&phase)) {
      still->duration_s = *hold;
    }
  }
  return absl::OkStatus();
}

// The shake preset with its lift, amplitude, frequency and total duration, shared evenly by
// its shakes (along z_W, then x_W).
absl::StatusOr<sim::TrialProtocol> ShakeFromProto(const v1::ShakeProtocol& shake) {
  absl::StatusOr<double> amplitude =
      OrDefault(shake.amplitude_m(), 0.03, 0.0, 0.2, "protocol.shake.amplitude_m", "m");
  if (!amplitude.ok()) return amplitude.status();
  absl::StatusOr<double> frequency =
      OrDefault(shake.frequency_hz(), 2.0, 0.0, 10.0, "protocol.shake.frequency_hz", "Hz");
  if (!frequency.ok()) return frequency.status();
  absl::StatusOr<double> duration =
      OrDefault(shake.duration_s(), 2.0, 0.0, 10.0, "protocol.shake.duration_s", "s");
  if (!duration.ok()) return duration.status();
  sim::TrialProtocol protocol = sim::ShakeProtocol(*amplitude, *frequency, *duration);
  if (absl::Status s = ApplyLift(shake.lift(), "protocol.shake.lift", protocol); !s.ok()) return s;
  return protocol;
}

absl::StatusOr<sim::TrialProtocol> Gravity6FromProto(const v1::Gravity6Protocol& gravity6) {
  absl::StatusOr<double> duration = OrDefault(gravity6.per_direction_s(), 0.5, 0.0, 5.0,
                                              "protocol.gravity6.per_direction_s", "s");
  if (!duration.ok()) return duration.status();
  return sim::Gravity6Protocol(*duration);
}

absl::StatusOr<sim::TrialProtocol> TugFromProto(const v1::TugProtocol& tug) {
  absl::StatusOr<double> factor =
      OrDefault(tug.force_factor(), 2.0, 0.0, 20.0, "protocol.tug.force_factor", "");
  if (!factor.ok()) return factor.status();
  absl::StatusOr<double> duration =
      OrDefault(tug.per_direction_s(), 0.5, 0.0, 5.0, "protocol.tug.per_direction_s", "s");
  if (!duration.ok()) return duration.status();
  return sim::TugProtocol(*factor, *duration);
}

// The preset the request names, with every documented field of it applied.
absl::StatusOr<sim::TrialProtocol> PhasesFromProto(const v1::TrialProtocol& p) {
  switch (p.kind_case()) {
    case v1::TrialProtocol::kShake:
      return ShakeFromProto(p.shake());
    case v1::TrialProtocol::kGravity6:
      return Gravity6FromProto(p.gravity6());
    case v1::TrialProtocol::kTug:
      return TugFromProto(p.tug());
    case v1::TrialProtocol::kLift:
    case v1::TrialProtocol::KIND_NOT_SET:
      break;
  }
  sim::TrialProtocol protocol = sim::LiftProtocol();
  if (absl::Status s = ApplyLift(p.lift(), "protocol.lift", protocol); !s.ok()) return s;
  return protocol;
}

absl::Status ApplyThresholds(const v1::TrialThresholds& given, sim::TrialThresholds& t) {
  absl::StatusOr<double> slip = OrDefault(given.slip_distance_m(), t.slip_distance_m, 0.0, 1.0,
                                          "protocol.thresholds.slip_distance_m", "m");
  if (!slip.ok()) return slip.status();
  absl::StatusOr<double> rotation = OrDefault(given.slip_rotation_rad(), t.slip_rotation_rad, 0.0,
                                              M_PI, "protocol.thresholds.slip_rotation_rad", "rad");
  if (!rotation.ok()) return rotation.status();
  absl::StatusOr<double> drop = OrDefault(given.drop_distance_m(), t.drop_distance_m, 0.0, 2.0,
                                          "protocol.thresholds.drop_distance_m", "m");
  if (!drop.ok()) return drop.status();
  t.slip_distance_m = *slip;
  t.slip_rotation_rad = *rotation;
  t.drop_distance_m = *drop;
  return absl::OkStatus();
}

// An enum value this server does not know (proto3 keeps it as a number) is refused rather
// than run as physics.
absl::Status CheckMode(int mode) {
  if (v1::EvaluationMode_IsValid(mode)) return absl::OkStatus();
  return absl::InvalidArgumentError(
      Cat("mode = ", mode, ": not an EvaluationMode (0 unspecified, 1 physics, 2 kinematic)"));
}

absl::Status ApplyTrajectory(const v1::EvaluateGraspsRequest& request,
                             sim::TrajectoryOptions& trajectory) {
  if (absl::Status s =
          InRange(request.trajectory_rate_hz(), 0.0, 1000.0, false, "trajectory_rate_hz", "Hz");
      !s.ok())
    return s;
  if (request.max_trajectory_samples() < 0 || request.max_trajectory_samples() > 100000) {
    return absl::InvalidArgumentError(
        Cat("max_trajectory_samples = ", request.max_trajectory_samples(),
            ": must lie in [0, 100000] (0: 2000)"));
  }
  trajectory.rate_hz = request.trajectory_rate_hz();
  trajectory.max_samples =
      request.max_trajectory_samples() == 0 ? 2000 : request.max_trajectory_samples();
  return absl::OkStatus();
}

v1::ContactLink LinkOf(sim::HandLink link, std::string* part) {
  *part = std::string(sim::HandLinkName(link));
  switch (link) {
    case sim::HandLink::kPalm:
      return v1::CONTACT_LINK_PALM;
    case sim::HandLink::kF1Knuckle:
    case sim::HandLink::kF1Proximal:
    case sim::HandLink::kF1Distal:
      return v1::CONTACT_LINK_FINGER_1;
    case sim::HandLink::kF2Knuckle:
    case sim::HandLink::kF2Proximal:
    case sim::HandLink::kF2Distal:
      return v1::CONTACT_LINK_FINGER_2;
    case sim::HandLink::kF3Proximal:
    case sim::HandLink::kF3Distal:
      return v1::CONTACT_LINK_FINGER_3;
  }
  return v1::CONTACT_LINK_UNSPECIFIED;
}

}  // namespace

absl::StatusOr<EvaluationSettings> PrepareEvaluation(const v1::EvaluateGraspsRequest& request) {
  EvaluationSettings out;
  if (absl::Status s = CheckMode(request.mode()); !s.ok()) return s;
  out.kinematic = request.mode() == v1::EVALUATION_MODE_KINEMATIC;
  const v1::TrialProtocol& p = request.protocol();
  try {
    absl::StatusOr<sim::TrialProtocol> protocol = PhasesFromProto(p);
    if (!protocol.ok()) return protocol.status();
    out.protocol = *std::move(protocol);
    if (absl::Status s = ApplyThresholds(p.thresholds(), out.protocol.thresholds); !s.ok()) {
      return s;
    }
    // The presets and the request's numbers together, by the simulator's own rules.
    sim::ValidateProtocol(out.protocol);
  } catch (const std::invalid_argument& e) {
    return absl::InvalidArgumentError(Cat("protocol: ", e.what()));
  }
  absl::StatusOr<double> mu =
      OrDefault(p.friction_coefficient(), 0.8, 0.0, 5.0, "protocol.friction_coefficient", "");
  if (!mu.ok()) return mu.status();
  out.friction = *mu;
  if (p.time_step_s() != 0.0) {
    if (absl::Status s =
            InRange(p.time_step_s(), 1.0 / 5000.0, 1.0 / 240.0, false, "protocol.time_step_s", "s");
        !s.ok())
      return s;
    out.time_step_s = p.time_step_s();
  }
  if (absl::Status s = ApplyTrajectory(request, out.trajectory); !s.ok()) return s;
  if (request.has_object_pose_in_world()) {
    absl::StatusOr<Eigen::Isometry3d> pose =
        FromProto(request.object_pose_in_world(), "object_pose_in_world");
    if (!pose.ok()) return pose.status();
    out.X_WO = *pose;
  }
  return out;
}

std::shared_ptr<const sim::SimHand> SimHands::Get(const hand::BarrettHandModel& model) {
  std::lock_guard lock(mutex_);
  auto& slot = hands_[model.preset()];
  if (!slot) slot = sim::SimHand::Create(model);
  return slot;
}

sim::GraspPose GraspPoseOf(const plugin::GraspCandidate& candidate) {
  sim::GraspPose pose;
  pose.M_OH = candidate.M_OH;
  pose.spread_rad = candidate.joints.spread_rad;
  // Start open: the trial closes the fingers itself until they stall on the object.
  pose.preshape_proximal_rad = {0.0, 0.0, 0.0};
  return pose;
}

v1::Outcome OutcomeToProto(sim::Outcome outcome) {
  switch (outcome) {
    case sim::Outcome::kHeld:
      return v1::OUTCOME_HELD;
    case sim::Outcome::kSlipped:
      return v1::OUTCOME_SLIPPED;
    case sim::Outcome::kDropped:
      return v1::OUTCOME_DROPPED;
    case sim::Outcome::kNotReached:
      return v1::OUTCOME_NOT_REACHED;
    case sim::Outcome::kUnstable:
      return v1::OUTCOME_UNSTABLE_SIMULATION;
    case sim::Outcome::kPenetratingAtStart:
      return v1::OUTCOME_PENETRATING_AT_START;
    case sim::Outcome::kCancelled:
      return v1::OUTCOME_UNSPECIFIED;
  }
  return v1::OUTCOME_UNSPECIFIED;
}

v1::TrialResult ToProto(const sim::TrialResult& r, double wall_s) {
  v1::TrialResult out;
  out.set_outcome(OutcomeToProto(r.outcome));
  out.set_reason(r.reason);
  out.set_slip_distance_m(r.metrics.slip_distance_m);
  out.set_slip_rotation_rad(r.metrics.slip_rotation_rad);
  out.set_time_to_stable_s(std::isfinite(r.metrics.time_to_stable_s) ? r.metrics.time_to_stable_s
                                                                     : -1.0);
  out.set_peak_penetration_m(r.metrics.peak_penetration_m);
  for (const sim::SimContact& c : r.closing_contacts) {
    v1::Contact* p = out.add_contacts_at_close();
    std::string part;
    p->set_link(LinkOf(c.link, &part));
    p->set_link_part(part);
    *p->mutable_position_in_object_m() = ToProto(c.p_OC);
    *p->mutable_outward_normal_in_object() = ToProto(Eigen::Vector3d(-c.n_O));
    p->set_normal_force_n(c.normal_force_n);
  }
  auto metric = [&out](const char* name, double value) {
    v1::Metric* m = out.add_metrics();
    m->set_name(name);
    m->set_value(value);
  };
  if (r.has_quality) {
    metric("force_closure", r.quality.force_closure ? 1.0 : 0.0);
    metric("epsilon_l1", r.quality.epsilon_l1);
    metric("grasp_matrix_sigma_min", r.quality.grasp_matrix.sigma_min);
    metric("grasp_matrix_isotropy", r.quality.grasp_matrix.isotropy);
  }
  metric("closing_contact_links", r.metrics.closing_contact_links);
  for (const sim::TrajectorySample& s : r.trajectory.samples) {
    v1::TrajectorySample* p = out.mutable_trajectory()->add_samples();
    p->set_t_s(s.t_s);
    v1::JointState* j = p->mutable_joints();
    j->set_spread_rad(s.spread_rad);
    for (int k = 0; k < 3; ++k) {
      j->add_proximal_rad(s.proximal_rad[k]);
      j->add_distal_rad(s.distal_rad[k]);
    }
    Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
    X_WH.linear() = s.q_WH.toRotationMatrix();
    X_WH.translation() = s.p_WH;
    *p->mutable_palm_pose_in_world() = ToProto(X_WH);
    Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
    X_WO.linear() = s.q_WO.toRotationMatrix();
    X_WO.translation() = s.p_WO;
    *p->mutable_object_pose_in_world() = ToProto(X_WO);
    p->set_contact_count(s.contact_count);
  }
  for (const sim::TrialEvent& e : r.trajectory.events) {
    v1::TrajectoryEvent* p = out.mutable_trajectory()->add_events();
    p->set_t_s(e.t_s);
    p->set_what(Cat(sim::EventKindName(e.kind), e.detail.empty() ? "" : ": ", e.detail));
  }
  out.set_simulated_s(r.simulated_time_s);
  out.set_wall_s(wall_s);
  return out;
}

}  // namespace graspd::service
