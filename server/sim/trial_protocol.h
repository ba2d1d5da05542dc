// graspd/server/sim/trial_protocol.h: what a grasp trial does, as data - a list of phases and
// the thresholds that judge it - with the presets lift, shake, gravity6 and tug.
//
// Phases run in order; each starts from where the previous one left the palm:
//   Approach  the palm moves from `distance_m` behind the grasp pose (along -z_H, fingers in
//             their pre-shape) onto it, with a smooth (zero end velocity) profile; with
//             stop_at_contact it stops where a hand link first touches the object (a guarded
//             move, GraspIt's approach-to-contact), so a pose error never drives the rigid palm
//             into the object.
//   Close     the chosen fingers close at `proximal_speed_rad_s` (J2) under their torque
//             limits until every closing finger stalls (HandDriveSettings) or max_duration_s.
//             The fingers stay driven (pressing) for the rest of the trial.
//   Lift      the palm moves `distance_m` along direction_W (world up by default), smoothly.
//   Hold      nothing moves for duration_s.
//   Shake     the palm oscillates along axis_W: x(t) = A e(t) sin(2 pi f t), the envelope e
//             rising and falling smoothly over the first and last period (so the palm's
//             velocity is continuous).
//   Gravity   gravity points along direction_H, a unit vector of the palm frame H (the grasp
//             frame), for duration_s; the palm is still (DexGraspNet's test, one direction).
//   Tug       a force load_factor * m * g along direction_H pulls the object's centre of mass,
//             ramped up over ramp_s, with gravity on or off.
// The object while the hand closes. With hold_object_while_closing (the default) a fixture
// holds the object where it stands through Approach and Close - close to GraspIt's and
// DexGraspNet's convention of a still object, since the grasp has no table to stand on and a
// free object would be knocked away by whichever finger touches it first - and it is released
// when the first later phase begins. The fixture gives way to a push above
// fixture_break_force_n (the palm driven into a misplaced object, links jammed against it),
// so that no force is unbounded; the object is then free, and a push beyond
// closing_push_limit_m counts as not reached. Without the fixture the object floats free while
// closing (feeling gravity only if gravity_while_closing). From the first phase after closing
// on, the object feels g along -z_W unless a Gravity phase turns it.
//
// Judging (TrialThresholds). The object's pose relative to the palm, X_HO, is recorded when
// closing ends; afterwards, in every phase:
//   dropped  the object is farther than drop_distance_m from that pose, or no hand link has
//            touched it for contact_persistence_s;
//   slipped  farther than slip_distance_m, or turned more than slip_rotation_rad;
//   held     neither, at the end of the last phase.
// not reached: no hand-object contact when closing ends, or the object was pushed more than
// closing_push_limit_m while closing; penetrating at start: a hand link penetrates the object
// deeper than start_penetration_m before anything moves; unstable: a non-finite state, an
// object faster than max_speed_m_s / max_angular_speed_rad_s, more than max_distance_m from
// the palm, or a penetration deeper than max_penetration_m (an explosion in the making).
//
// Units SI; frames W world (+z up), H palm (server/common/frames.h).
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace graspd::sim {

struct ApproachPhase {
  double distance_m = 0.03;
  double duration_s = 0.15;
  bool stop_at_contact = true;
};
struct ClosePhase {
  std::array<bool, 3> fingers = {true, true, true};  // F1, F2, F3
  double proximal_speed_rad_s = 3.0;
  double max_duration_s = 1.0;
  double min_duration_s = 0.1;  // stall is not judged before this
};
struct LiftPhase {
  double distance_m = 0.1;
  double duration_s = 0.5;
  Eigen::Vector3d direction_W = Eigen::Vector3d::UnitZ();
};
struct HoldPhase {
  double duration_s = 1.0;
};
struct ShakePhase {
  Eigen::Vector3d axis_W = Eigen::Vector3d::UnitZ();
  double amplitude_m = 0.05;
  double frequency_hz = 5.0;
  double duration_s = 1.0;
};
struct GravityPhase {
  Eigen::Vector3d direction_H = -Eigen::Vector3d::UnitZ();
  double duration_s = 0.5;
};
struct TugPhase {
  Eigen::Vector3d direction_H = Eigen::Vector3d::UnitZ();
  double load_factor = 1.0;  // k: the pull is k m g
  double ramp_s = 0.1;
  double duration_s = 0.5;
  bool with_gravity = true;
};

using Phase = std::variant<ApproachPhase, ClosePhase, LiftPhase, HoldPhase, ShakePhase,
                           GravityPhase, TugPhase>;
// "approach", "close", "lift", "hold", "shake", "gravity", "tug".
std::string_view PhaseKindName(const Phase& phase);

struct TrialThresholds {
  double slip_distance_m = 0.01;
  double slip_rotation_rad = 0.35;  // 20 degrees
  // After a slip the trial goes on this long to see whether the object falls out (dropped);
  // with stop_at_first_failure it then ends as slipped.
  double slip_verdict_s = 0.25;
  double drop_distance_m = 0.05;
  double contact_persistence_s = 0.2;
  // A manifold point this close counts as a contact. Bullet keeps a hand-object point only
  // while it is within the pair's breaking threshold (2 % of the smaller shape's motion disc:
  // ~0.7 mm for a finger link), so values above that count every point it keeps.
  double contact_distance_m = 0.001;
  double closing_push_limit_m = 0.05;
  double start_penetration_m = 0.002;
  // Time to stable grasp: the object's speed relative to the palm stays below these.
  double stable_speed_m_s = 0.005;
  double stable_angular_speed_rad_s = 0.05;
  double stable_window_s = 0.1;
  // Blow-up detection.
  double max_speed_m_s = 20.0;
  double max_angular_speed_rad_s = 500.0;
  double max_distance_m = 2.0;
  double max_penetration_m = 0.02;
  double max_joint_speed_rad_s = 200.0;  // at most kJointSpeedClamp_rad_s (sim_settings.h)
};

struct TrialProtocol {
  std::string name;
  std::vector<Phase> phases;
  TrialThresholds thresholds;
  double gravity_m_s2 = 9.81;
  bool hold_object_while_closing = true;
  double fixture_break_force_n = 100.0;
  bool gravity_while_closing = false;
  bool stop_at_first_failure = true;
};

// Presets. Each starts with Approach + Close (defaults above).
//   lift      + Lift 0.1 m (0.5 s) + Hold 1 s: about 2.3 s simulated (closing takes 0.6-0.9 s).
TrialProtocol LiftProtocol();
//   shake     lift's phases + Shake along z_W then x_W, sharing duration_s (1 s each by
//             default); by default 5 cm at 5 Hz,
//             peaks of A (2 pi f)^2 = 4.9 g: a hard shake, since the BH8's 2 kg fingertips
//             squeeze a light object with ~100-150 N and hold it through anything gentler unless
//             friction is very low.
TrialProtocol ShakeProtocol(double amplitude_m = 0.05, double frequency_hz = 5.0,
                            double duration_s = 2.0);
//   gravity6  Approach + Close + Gravity along +x, -x, +y, -y, +z, -z of H in turn.
TrialProtocol Gravity6Protocol(double duration_s = 0.5);
//   tug       lift's phases + pulls of k m g along +x, -x, +y, -y of H and +z_H (out of the
//             palm).
TrialProtocol TugProtocol(double load_factor = 1.0, double duration_s = 0.5);
// By name ("lift", "shake", "gravity6", "tug"). @throws std::invalid_argument naming the known
// presets for an unknown name.
TrialProtocol ProtocolPreset(std::string_view name);

// @throws std::invalid_argument naming the phase (by index and kind) and field when a number is
//   not finite or out of range (durations > 0 and <= 60 s, unit directions, at least one
//   Close phase, thresholds > 0, max_joint_speed_rad_s <= kJointSpeedClamp_rad_s).
void ValidateProtocol(const TrialProtocol& protocol);

}  // namespace graspd::sim
