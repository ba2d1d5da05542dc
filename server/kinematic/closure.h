// graspd/server/kinematic/closure.h: kinematic closure of the BH8 on an object (GraspIt's
// AutoGrasp): the palm held at the grasp pose, each finger closed until its links touch.
//
// What. From the palm pose X_OH, the spread and a pre-shape, every finger closes on its own
// (fingers do not collide with each other here) along the BH8's drive (server/hand/
// drivetrain.h), in two phases:
//   coupled   the proximal angle theta rises from the pre-shape, the distal follows at
//             distal = CouplingRatio() * theta (1/3): both links move. It ends when
//               the distal link touches        -> the finger stops (the drive stalls);
//               the proximal link touches, or theta reaches its upper limit
//                                               -> TorqueSwitch breakaway: the proximal link
//                                                  stays, the distal phase follows;
//   breakaway the distal angle rises alone until the distal link touches (contact) or
//             reaches its upper limit (joint limit).
// "Touches" is: the moving links' distance to the object within contact_tolerance_m. The
// motion is tracked by conservative advancement on collision tests (FCL's mesh distance costs
// 0.1-0.5 ms, its collision test microseconds): no point of the moving links moves faster than
// v_max = sum over the turning joints of (the reach of the links beyond that joint) per radian;
// when the links grown by a margin m (KinematicHand::kMargins: 32, 8, 2 mm) clear the object,
// they are at least m away, so a step of m / v_max cannot reach it. Within the finest margin
// the links step by 2 mm of sweep, tested exactly (so an object feature thinner than 2 mm
// lying across the path can be missed), and an overlap is bisected on the joint angle until
// the sweep over the bracket, v_max * (hi - lo), is at most the contact tolerance (0.1 mm).
// The finger ends at the free end of the bracket: its clearance lies in [0,
// contact_tolerance_m]. A finger that overlaps the object already in the pre-shape does not
// move (kCollidesAtStart); the palm and knuckles (which closing does not move) are reported in
// start_clearance (distances for primitives only, overlap and depth for all).
//
// Contacts (metrics::Contact's convention, server/metrics/contact.h): for every link that ended
// touching, the object's surface point nearest to the link's nearest point, the INWARD unit
// normal there (into the object, the direction the link pushes; for a sphere it runs through
// the centre), and the link. The link's nearest point is FCL's (exact distance) for primitives;
// for meshes it is FCL's deepest contact of the link grown by the contact margin (0.2 mm), and
// distance_m is then that margin, an upper bound. Palm and knuckle links are contacts too when
// they touch at the pose (and do not overlap).
//
// Frames: O object, H palm. Units: metres, radians. Thread-safe; no allocation beyond the
// result's contact vector.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <string_view>
#include <vector>

#include "server/hand/hand_state.h"
#include "server/kinematic/hand_clearance.h"
#include "server/metrics/contact.h"

namespace graspd::kinematic {

enum class FingerStatus {
  kContact,          // a link of the finger touches the object
  kJointLimit,       // closed to the distal limit without touching
  kCollidesAtStart,  // overlaps the object in the pre-shape; not moved
};
std::string_view FingerStatusName(FingerStatus status);  // "contact", "joint_limit", ...

struct ClosureContact {
  HandLink link = HandLink::kPalm;
  Eigen::Vector3d p_OC = Eigen::Vector3d::Zero();      // on the object's surface, m
  Eigen::Vector3d n_O = Eigen::Vector3d::UnitZ();      // inward unit normal (into the object)
  Eigen::Vector3d p_O_link = Eigen::Vector3d::Zero();  // the link's nearest point, m
  double distance_m = 0.0;  // the link's clearance (an upper bound for meshes), m
};

struct FingerClosure {
  FingerStatus status = FingerStatus::kJointLimit;
  double proximal_rad = 0.0, distal_rad = 0.0;
  bool breakaway = false;  // the TorqueSwitch broke away (proximal touched or at its limit)
  HandLink stopped_by = HandLink::kPalm;  // the link whose touch ended the closing
  double clearance_m = 0.0;  // smallest distance of the finger's moving links at the end
  int queries = 0;           // FCL collision tests spent on this finger's motion
};

struct ClosureOptions {
  // "Touching": clearance at most this (the brief: 0.1 mm); at most the hand's contact margin.
  double contact_tolerance_m = 1e-4;
  int max_iterations = 200;  // per phase; a bound, never reached in practice
};

struct KinematicClosure {
  hand::HandState state;  // the joint angles at the end
  std::array<FingerClosure, 3> fingers;
  std::vector<ClosureContact> contacts;  // every touching link, fingers in order, palm first
  // The whole hand at the start (pre-shape): colliding means the grasp is not collision-free.
  HandClearance start_clearance;
  int fingers_in_contact = 0;
};

// @throws std::invalid_argument if the spread or pre-shape is not finite or outside the joint
//         limits, or a tolerance is not positive.
KinematicClosure CloseHand(const KinematicHand& hand, const CollisionObject& object,
                           const Eigen::Isometry3d& X_OH, double spread_rad,
                           const std::array<double, 3>& preshape_proximal_rad = {0.0, 0.0, 0.0},
                           const ClosureOptions& options = {});

// The contacts as metrics::Contact, for EvaluateGraspQuality.
std::vector<metrics::Contact> MetricContacts(const KinematicClosure& closure);

}  // namespace graspd::kinematic
