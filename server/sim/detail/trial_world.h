// graspd/server/sim/detail/trial_world.h: one trial's Bullet world - solver, the hand rig and
// the object's rigid body - and the queries the trial runner needs.
//
// Internal to server/sim (includes Bullet). Created per trial; never shared between threads.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "server/sim/detail/bullet.h"
#include "server/sim/detail/bullet_world.h"
#include "server/sim/detail/hand_rig.h"
#include "server/sim/trial.h"

namespace graspd::sim::detail {

// Hand-object contact points found in the dispatcher's manifolds.
struct ContactScan {
  std::vector<SimContact> contacts;  // with distance <= the contact distance, in O
  std::array<bool, kHandLinkCount> link_touching{};
  int count = 0;
  int links = 0;
  double max_penetration_m = 0.0;  // over every manifold point (>= 0)
};

class TrialWorld {
 public:
  // The palm at X_WH, the object at X_WO (the request's, perturbed by the seed's noise).
  TrialWorld(const TrialRequest& request, const hand::HandState& initial,
             const Eigen::Isometry3d& X_WH, const Eigen::Isometry3d& X_WO);
  ~TrialWorld();
  TrialWorld(const TrialWorld&) = delete;
  TrialWorld& operator=(const TrialWorld&) = delete;

  HandRig& hand() { return *hand_; }
  const HandRig& hand() const { return *hand_; }

  // The palm at X_WH moving with (v_W, omega_W) during the next step; colliders follow.
  void SetPalmMotion(const Eigen::Isometry3d& X_WH, const Eigen::Vector3d& v_W,
                     const Eigen::Vector3d& omega_W);
  void SetObjectGravity(const Eigen::Vector3d& g_W);
  // Holds the object where it stands with a fixture (a 6-DoF lock to the world); Release
  // removes it. FixtureLoad: the force (N) and torque (N m) the fixture applied in the last step.
  void HoldObject();
  void ReleaseObject();
  bool holding() const { return fixture_ != nullptr; }
  double FixtureForce() const;
  // A force on the object's centre of mass during the next step only.
  void ApplyObjectForce(const Eigen::Vector3d& f_W);
  void Step();
  // Collision detection alone (no dynamics), for the start-pose check.
  void DetectCollisions();
  ContactScan Scan(double contact_distance_m) const;

  Eigen::Isometry3d ObjectPose() const;  // X_WO
  Eigen::Vector3d ObjectCentre() const;  // p_WCm
  Eigen::Vector3d ObjectVelocity() const;
  Eigen::Vector3d ObjectAngularVelocity() const;
  bool ObjectFinite() const;
  double time_step() const { return h_; }

 private:
  double h_;
  Eigen::Isometry3d X_BO_;
  BulletWorld bullet_;
  std::unique_ptr<HandRig> hand_;
  std::unique_ptr<btRigidBody> object_;
  std::unique_ptr<btGeneric6DofSpring2Constraint> fixture_;
  btJointFeedback fixture_feedback_;
};

}  // namespace graspd::sim::detail
