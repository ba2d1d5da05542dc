// graspd/server/sim/servo_world.h: a stepping Bullet session for the visual servo (paper sec. 9):
// the articulated BH8 and the object in one world, driven one control step at a time by joint
// commands, and ended by a lift check.
//
// What. Unlike RunTrial (trial.h), which runs a whole protocol from one request, a ServoWorld is
// stepped from outside: each Step takes a ServoCommand - the palm's pose at the end of the step
// (the arm, kinematic), the spread's target angle and each finger's proximal joint speed (the
// distal joint coupled at 1/3) - runs physics for one control period and reports the object's
// true pose, the palm's pose, the joint angles and the contacts (Observe). Lift() then releases
// the object, turns gravity on, lifts the palm and judges the grasp: held, slipped, dropped, not
// reached (no contact when the lift starts) or unstable.
//
// The world (the same parts as RunTrial's, server/sim/detail): the SimHand's multibody with its
// kinematic palm and the SimObject's rigid body, frictions multiplied per pair, restitution 0.
// Until Lift the object stands on a fixture (a 6-DoF lock to the world), as it would on a
// table: the approaching hand cannot knock it over, and its true pose is what a camera sees.
// Drives: the spread by a position servo on F1's knuckle with F2 geared in mirror
// (spread_torque_nm); each finger by a velocity motor on J2 limited to proximal_torque_nm - a
// finger commanded to close past the object presses with that torque - and the distal joint
// geared at 1/3. The TorqueSwitch breakaway is not modelled here (the servo commands the
// coupled finger; trial.h models breakaway), so the clutch's torque_switch_nm does not cap J2.
// Joint limits are the model's.
//
// Frames (server/common/frames.h): W world, +z up; O object; H palm. Units SI.
// Determinism: fixed steps, no clock, no global random state: the same commands give the same
// observations. Not thread-safe; one world per stream.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <string>

#include "server/hand/hand_state.h"
#include "server/sim/hand_articulation.h"
#include "server/sim/sim_hand.h"
#include "server/sim/sim_object.h"
#include "server/sim/sim_settings.h"
#include "server/sim/trial.h"
#include "server/sim/trial_protocol.h"

namespace graspd::sim {

struct ServoWorldSettings {
  // The trials' solver without contact warm starting (warmstarting_factor 0). The servo's hand
  // is one 14-DoF multibody, not the trial rig's three fingers, and there warm starting did
  // the opposite of what it does in trials (sim_settings.h): on the integration test's
  // base-plane block (tests/integration/servo_test.cpp) the lift at 12 iterations slipped
  // 10.0 mm / 15.7 deg with it and 6.8 mm / 10.6 deg without, against 1.4 mm / 1.6 deg at 100
  // iterations without (2.7 mm / 4.1 deg with).
  SolverSettings solver = [] {
    SolverSettings s;
    s.warmstarting_factor = 0.0;
    return s;
  }();
  HandDriveSettings drive;
  double control_period_s = 1.0 / 60.0;  // rounded to whole physics steps (at least one)
  double object_friction = 0.5;
  double hand_friction = 1.0;
  double gravity_m_s2 = 9.81;
  // Lift check: the palm rises lift_distance_m along +z_W in lift_duration_s (smooth start and
  // stop), then holds still for hold_duration_s. Verdicts by TrialThresholds (trial_protocol.h):
  // dropped beyond drop_distance_m from where the hand held it or without contact for
  // contact_persistence_s; slipped beyond slip_distance_m or slip_rotation_rad.
  // Before the lift the fixture lets go and the object settles in the still hand for
  // settle_duration_s; the slips are measured from where it then rests.
  double settle_duration_s = 0.5;
  double lift_distance_m = 0.1;
  double lift_duration_s = 0.5;
  double hold_duration_s = 1.0;
  TrialThresholds thresholds;
};

struct ServoSetup {
  std::shared_ptr<const SimHand> hand;
  std::shared_ptr<const SimObject> object;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();  // the object on its fixture
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();  // the palm at the start
  double spread_rad = 0.0;                                 // the start, fingers coupled
  std::array<double, 3> proximal_rad{};
  ServoWorldSettings settings;
};

struct ServoCommand {
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();  // palm pose at the end of the step
  double spread_rad = 0.0;                                 // spread servo target
  std::array<double, 3> proximal_speed_rad_s{};            // J2 velocity targets
};

struct ServoObservation {
  double t_s = 0.0;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();  // true object pose
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();  // palm pose
  hand::HandState joints;
  std::array<bool, kHandLinkCount> link_touching{};
  int contact_points = 0;
  int contact_links = 0;
};

struct ServoOutcome {
  Outcome outcome = Outcome::kHeld;
  std::string reason;
  double max_slip_m = 0.0;        // object centre relative to the palm, during the lift check
  double max_rotation_rad = 0.0;  // object rotation relative to the palm
  int contact_links_at_lift = 0;
  long physics_steps = 0;  // over the whole session
  double simulated_time_s = 0.0;
};

class ServoWorld {
 public:
  // @throws std::invalid_argument for a null hand or object, settings out of range
  //         (ValidateSolverSettings, ValidateHandDriveSettings, a non-positive control period
  //         or lift time, a negative friction or distance), a start state outside the joint
  //         limits or a non-finite pose.
  explicit ServoWorld(const ServoSetup& setup);
  ~ServoWorld();
  ServoWorld(const ServoWorld&) = delete;
  ServoWorld& operator=(const ServoWorld&) = delete;

  const ServoObservation& Observe() const { return observation_; }
  double control_period_s() const;  // the rounded one
  const SimHand& hand() const { return *setup_.hand; }
  const SimObject& object() const { return *setup_.object; }

  // One control step. False once the world is unstable (a blow-up, or a non-finite command,
  // which is refused before Bullet sees it); Lift() then reports kUnstable with the reason.
  // @throws std::logic_error after Lift().
  bool Step(const ServoCommand& command);

  // The lift check: the fingers keep pressing with their torque but close no faster than
  // 0.1 rad/s (chasing the squeeze at full speed kneads the object out of the grasp: with it,
  // three of five closed-loop poses slipped by just over 10 mm), the fixture lets go, the
  // object settles, the palm lifts. Once only.
  // @throws std::logic_error when called twice.
  ServoOutcome Lift();

 private:
  class Impl;
  ServoSetup setup_;
  std::unique_ptr<Impl> impl_;
  ServoObservation observation_;
};

}  // namespace graspd::sim
