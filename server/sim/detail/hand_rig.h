// graspd/server/sim/detail/hand_rig.h: the BH8 as three btMultiBodies (one per finger) in one
// trial's world, with its drives: motors, joint limits, the distal coupling and the TorqueSwitch.
//
// Internal to server/sim (includes Bullet).
//
// Bodies. Each finger is a btMultiBody of its own: F1 and F2 knuckle -> proximal -> distal,
// F3 proximal -> distal, each with a kinematic base (CF_KINEMATIC_OBJECT) at the palm frame H
// that the trial protocol moves (pose and velocity before every physics step; contacts see that
// velocity; no force moves it: the arm is infinitely stiff). Known approximation: Bullet gives
// a kinematic base no acceleration, so the links ride along with the palm's motion and feel no
// inertial load from it (in a 5 g shake about m a r ~ 0.3 N m at a joint, against the worms'
// 2-20 N m). The palm's collider is F3's base.
// Why three bodies and not one: with a kinematic palm the fingers share no dynamics (the palm
// takes no reaction), so the split changes no motion (only the solver's row order), but
// Bullet's multibody solver pays, for every constraint row (each contact's normal, friction and
// torsional rows, every motor, limit and gear), an articulated-body pass over all links of the
// row's body and sweeps over its degrees of freedom: 2-3 links and 8-9 DoF per finger instead
// of 8 links and 14 DoF. Measured with bench/sim/sim_bench, the one-body build beside this one
// in the same session: a free hand's step 25.5 -> 17.6 us, the cylinder lift trial at 240 Hz
// 24.1 -> 31.3 trials/s. The one coupling between fingers, the spread mirror (F2 = F1), is a
// gear constraint between two bodies, corrected before every step (CrossBodyGear: Bullet's own
// gear corrects no position error across bodies).
//
// Drives, per finger (drivetrain.h of server/hand for the mechanism):
//  * at rest (not closing): a velocity-0 motor on J2 with hold_torque_nm (the self-locking
//    worm) and the gear below;
//  * coupled: a velocity motor on J2 (target: the closing speed, torque limited to
//    min(proximal_torque_nm, torque_switch_nm): the clutch passes no more) and a
//    btMultiBodyGearConstraint J3 - J2 / 3 = 0 (ratio -1/3, ERP raised to coupling_erp) that
//    carries the motor's torque on to the distal link;
//  * TorqueSwitch breakaway: when J2 is blocked by the object (in contact, not turning, its
//    motor at the clutch's torque) for breakaway_time_s, or J2 reaches its upper limit, the
//    gear is released, the free-wheeling clutch passes no torque to J2 any more and its worm
//    holds it in place (velocity 0 up to hold_torque_nm), and a velocity motor on J3 closes it
//    at the post-breakaway rate (4/3 of J2's coupled speed: 1/93.75 against 1/375 per motor
//    radian) with distal_torque_nm.
// Self-locking (drive.self_locking): the worm cannot be back-driven, so a closing finger's
// driven joint never opens again under load - its limit's lower bound is ratcheted up to the
// joint angle at every control step (a one-sided limit of its own, up to lock_torque_nm).
// Joint limits are the model's, as Bullet limit constraints. Spread: a position servo on F1's
// knuckle (spread_torque_nm) and a gear F2 = F1 (ratio -1), the one spread motor driving both
// in mirror. Every torque is bounded (an impulse limit per step), so is every force.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <span>
#include <vector>

#include "server/hand/hand_state.h"
#include "server/sim/detail/bullet.h"
#include "server/sim/hand_articulation.h"
#include "server/sim/sim_settings.h"

namespace graspd::sim {
class SimHand;
}

namespace graspd::sim::detail {

// Link indices of the whole-hand multibody (BuildHandMultiBody: link i is HandLink i + 1), used
// by the servo world: the two spread knuckles, the proximal links.
inline constexpr int kSpreadLink = 0;  // F1 knuckle
inline constexpr int kMirrorLink = 3;  // F2 knuckle
inline constexpr std::array<int, 3> kProximalLink = {1, 4, 6};

// A joint as (multibody, link index).
struct BodyJoint {
  btMultiBody* body = nullptr;
  int link = 0;
};

// A gear constraint q_a + ratio q_b = 0 whose two joints may sit on different bodies.
// Bullet 3.24's btMultiBodyGearConstraint reads both joint positions off its body A
// (createConstraintRows takes q_b as bodyA->getJointPosMultiDof(linkB)), so between two bodies
// its position error is q_a + ratio q_a(on A) - target, not the gear's: only the velocities stay
// geared and any drift stays for good. Its relative position target enters that error with a
// minus sign, so BeforeStep sets target = ratio (q_{A, link b} - q_b) before every physics step,
// which turns Bullet's error into the true q_a + ratio q_b. On one body the target is 0.
struct CrossBodyGear {
  btMultiBodyGearConstraint* gear = nullptr;  // owned by the world's owner
  BodyJoint a, b;
  double ratio = 0.0;
  void BeforeStep() const;
};

// The spread drive of every BH8 world (trial rig and servo world): a position servo on F1's
// spread joint, F2's mirrored by a gear constraint (ratio -1, its ERP raised by coupling_erp;
// call mirror.BeforeStep() before every physics step), both held inside the spread limits.
// Impulses are torque x step (N m s). Add them to the world in this order: motor, then
// constraints (mirror, then the two limits).
struct SpreadDrive {
  std::unique_ptr<btMultiBodyJointMotor> motor;
  std::vector<std::unique_ptr<btMultiBodyConstraint>> constraints;
  CrossBodyGear mirror;
};
SpreadDrive MakeSpreadDrive(BodyJoint f1_knuckle, BodyJoint f2_knuckle, double initial_spread_rad,
                            const hand::JointLimits& limits, double spread_impulse,
                            double hold_impulse, double coupling_erp);

class HandShapes {
 public:
  explicit HandShapes(const HandArticulation& hand);
  ~HandShapes();
  btCollisionShape* shape(HandLink link) const { return by_link_[static_cast<int>(link)]; }

 private:
  std::vector<std::unique_ptr<btCollisionShape>> children_;  // outlive the compounds
  std::vector<std::unique_ptr<btCollisionShape>> roots_;
  std::array<btCollisionShape*, kHandLinkCount> by_link_{};
};

// A multibody of `hand` (in no world) whose base is the palm at X_WH and whose links are
// `chain`, in order, each after its parent (the palm or an earlier link of the chain), the
// joints at `state`.
std::unique_ptr<btMultiBody> BuildHandChainBody(const HandArticulation& hand,
                                                std::span<const HandLink> chain,
                                                const hand::HandState& state,
                                                const Eigen::Isometry3d& X_WH);
// Every moving link in HandLink order: the whole-hand chain.
std::span<const HandLink> WholeHandChain();
// The whole hand as one multibody: link i is HandLink i + 1.
std::unique_ptr<btMultiBody> BuildHandMultiBody(const HandArticulation& hand,
                                                const hand::HandState& state,
                                                const Eigen::Isometry3d& X_WH);
// The trial rig's finger bodies: finger k's chain (F1, F2: knuckle, proximal, distal; F3:
// proximal, distal), its base the palm.
std::span<const HandLink> FingerChain(int finger);

// A collider for link `index` of `body` (-1: its base) with `link`'s shape from `shapes`, set
// as that link's collider and added to `world` in (group, mask); its user index is the HandLink.
// No restitution or rolling friction; the friction and spinning friction of HandLinkMaterial
// (contact_materials.h: a contact's torsional limit is then mu * torsional_friction_m * f_n).
std::unique_ptr<btMultiBodyLinkCollider> AttachHandCollider(
    btMultiBodyDynamicsWorld* world, const HandShapes& shapes, btMultiBody* body, int index,
    HandLink link, double friction, double torsional_friction_m, int group, int mask);

// User index carried by every hand collider: the HandLink. The object carries kObjectIndex.
inline constexpr int kObjectIndex = 100;

struct DriveEvent {
  enum class Kind { kBreakaway, kStall } kind = Kind::kStall;
  int finger = 0;
};

class HandRig {
 public:
  HandRig(const SimHand& hand, const HandDriveSettings& drive, const SolverSettings& solver,
          btMultiBodyDynamicsWorld* world, const hand::HandState& initial,
          const Eigen::Isometry3d& X_WH, double friction, double torsional_friction_m, int group,
          int mask);
  ~HandRig();
  HandRig(const HandRig&) = delete;
  HandRig& operator=(const HandRig&) = delete;

  // Before each physics step: the palm at X_WH moving with (v_W, omega_W).
  void SetPalmMotion(const Eigen::Isometry3d& X_WH, const Eigen::Vector3d& v_W,
                     const Eigen::Vector3d& omega_W);
  // Starts closing the chosen fingers at `proximal_speed` (J2, rad/s); the others are locked.
  void StartClosing(const std::array<bool, 3>& fingers, double proximal_speed);
  // Once per control step: stall and breakaway detection. proximal_contact[k]: finger k's
  // proximal link touches the object.
  void UpdateDrive(double dt, const std::array<bool, 3>& proximal_contact,
                   std::vector<DriveEvent>& events);
  // Every closing finger stalled (or no finger closing).
  bool AllClosingStalled() const;
  // Before every physics step (the spread mirror's position error, CrossBodyGear).
  void BeforeStep() const { spread_mirror_.BeforeStep(); }

  hand::HandState State() const;
  Eigen::Isometry3d PalmPose() const;
  double MaxJointSpeed() const;
  bool IsFinite() const;

 private:
  struct Finger {
    bool closing = false;
    bool broken = false;
    bool stalled = false;
    double speed = 0.0;
    double stall_timer = 0.0;
    double break_timer = 0.0;
    btMultiBody* body = nullptr;   // this finger's multibody
    int proximal = 0, distal = 0;  // its link indices
    btMultiBodyJointMotor* proximal_motor = nullptr;
    btMultiBodyJointMotor* distal_motor = nullptr;
    btMultiBodyGearConstraint* coupling = nullptr;
    btMultiBodyJointLimitConstraint* proximal_limit = nullptr;
    btMultiBodyJointLimitConstraint* distal_limit = nullptr;
    btMultiBodyJointLimitConstraint* proximal_lock = nullptr;  // the worm's ratchets
    btMultiBodyJointLimitConstraint* distal_lock = nullptr;
  };

  void Break(int k);
  void Ratchet(Finger& f);
  // Owns `constraint`; adds it to the world unless in_world is false (Attach does it later).
  template <typename T>
  T* Add(std::unique_ptr<T> constraint, bool in_world = true);
  void Attach(btMultiBodyConstraint* constraint);
  void Detach(btMultiBodyConstraint* constraint);

  const HandArticulation& hand_;
  HandDriveSettings drive_;
  double h_;  // physics step, s: torques become impulses per step
  btMultiBodyDynamicsWorld* world_;
  std::array<std::unique_ptr<btMultiBody>, 3> bodies_;               // F1, F2, F3
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders_;  // in the world
  // F1's and F2's base colliders, in no world (they only mark the bases kinematic).
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> unlisted_bases_;
  std::vector<std::unique_ptr<btMultiBodyConstraint>> constraints_;
  std::vector<btMultiBodyConstraint*> in_world_;  // those of constraints_ in the world, in order
  std::array<Finger, 3> fingers_;
  CrossBodyGear spread_mirror_;
  btAlignedObjectArray<btQuaternion> world_to_local_;  // forward-kinematics scratch
  btAlignedObjectArray<btVector3> local_origin_;
};

}  // namespace graspd::sim::detail
