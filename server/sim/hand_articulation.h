// graspd/server/sim/hand_articulation.h: the Barrett BH8 as a tree of rigid links for the
// physics world, described without Bullet types.
//
// What. HandArticulation turns a BarrettHandModel (server/hand/) into what a multibody needs:
// one base (the palm, with F3's fixed knuckle) and eight revolute links,
//   F1 knuckle -> F1 proximal -> F1 distal,   F2 knuckle -> F2 proximal -> F2 distal,
//   F3 proximal -> F3 distal,
// each with its joint (point and axis at the encoder zero), mass, box inertia and collision
// boxes. The simulator (detail/bullet_hand.cpp) builds its btMultiBody from this description
// only, so the numbers a test checks are the numbers the physics uses.
//
// Frames (server/common/frames.h). Everything is in the palm frame H (the BH8 manual's W, see
// server/hand/barrett_hand_model.h) at the encoder zero. Each link j has a reference frame
// Lj, the one the CGA kinematics move (server/hand/kinematics.h: a point fixed to link j at
// home, p, is at link_motor[j](p)):
//   knuckle   origin at the spread point a (on the spread axis, z = Dw), x along the finger's
//             radial direction u, z along the spread axis (right-handed about it), y = z x x;
//   proximal  origin at J2 (x1), x along J2 -> J3 (x2 - x1), z along the joint axis w;
//   distal    origin at J3 (x2), x along J3 -> link end (x3 - x2), z along w.
// For the proximal and distal links y = z x x points to the grasp side (+Z at home), so a
// collision box's inner face is its +y face. Each link's body frame Bj (its centre of mass)
// has Lj's axes, with its origin at the centre of its main collision box.
//
// Joint variables as HandState (server/hand/hand_state.h): a link turns right-handed about its
// joint axis by the joint angle, F1 and F2 knuckles both by +spread (their axes are mirrored,
// so the fingers move in mirror), distal relative to proximal.
//
// Geometry (metres). Link extents come from the model's HandBodies (CAD bounding boxes):
// length along x from the joint, width along the joint axis, thickness across. Where the model
// has no number (how far the palm reaches, which part of the 77 mm knuckle stands outside the
// palm) HandBodySettings holds a documented default from
// ../shared/reference/barrett_bh8.json (BH8-282 heights above the base bottom). The shapes are
// boxes with rounded edges (margin): flat faces give the contact solver multi-point patches.
//
// Invariants: positive masses and extents; every frame orthonormal and right-handed.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <string_view>
#include <vector>

#include "server/hand/barrett_hand_model.h"
#include "server/hand/hand_links.h"
#include "server/hand/hand_state.h"

namespace graspd::sim {

// The hand's rigid parts, in the order of the multibody (kPalm is its base). Contacts report
// which of these touched the object. One definition in server/hand/hand_links.h, shared with
// kinematic::HandLinkGeometry.
using hand::HandLink;
using hand::HandLinkName;                   // "palm", "F1 knuckle", ...
using hand::kHandLinkCount;                 // kPalm and the eight moving links
inline constexpr int kMovingLinkCount = 8;  // btMultiBody link index = HandLink index - 1

// What the hand model does not say about the bodies. Geometry defaults: BH8-282 (palm mesh
// 60 mm tall, its surface 0.9 mm above the finger-joint plane, base radius 44.5 mm from the
// model). Drive inertia: each joint also carries its motor's rotor inertia reflected through
// the drive, J_rotor * ratio^2 (ratios from the model's drivetrain: 17.5 spread, 125 proximal,
// 93.75 distal), added to the link's inertia about the joint axis (an armature). Barrett does
// not publish the rotor inertia ("the frictions in the hand are very high", wiki280_mass);
// 3e-7 kg m^2 is that of a ~20 mm brushless motor, giving ~4.7e-3 kg m^2 at J2, 2.6e-3 at J3:
// a hundred times the links' own inertia. Without it the 40 g distal link would be the lightest
// body in every contact chain, and the PGS solver needs several times more iterations to pass
// the fingers' squeeze through it (sim_settings.h). Known approximation: a finger has one rotor,
// turning at 93.75 times the distal link's angle to the palm, and Bullet's link inertia acts on
// that absolute rate, so while coupled J2 sees 4.7e-3 + (4/3)^2 2.6e-3 = 9.4e-3 kg m^2, twice
// the one rotor's 4.7e-3 (after breakaway J3 sees exactly its 2.6e-3). The exact alternative,
// the rotor on the distal link alone (no proximal armature), was measured at the default 12
// iterations: the campaign (tests/sim/campaign_test.cpp) held 128 of 230 instead of 138
// (109 instead of 133 without contact warm starting), the cylinder lift never settled and a
// fingertip grasp's held proximal joint gave 30 mrad (tests/sim/trial_physics_test.cpp). With
// the rotor inertia itself a guess, the factor 2 on J2 is kept. The geometry fields (palm, clevis,
// link_behind_joint_m) are hand::LinkShapeSettings's.
struct HandBodySettings : hand::LinkShapeSettings {
  double rotor_inertia_kg_m2 = 3e-7;
  double margin_m = 0.001;  // rounding of every box edge; the faces stay exact
};

// A box in a link's body frame B: centre p_BC, half extents along B's axes.
struct CollisionBox {
  Eigen::Vector3d p_BC = Eigen::Vector3d::Zero();
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();
};

struct LinkDescription {
  HandLink link = HandLink::kPalm;
  HandLink parent = HandLink::kPalm;  // meaningless for the palm
  hand::Finger finger = hand::Finger::kF1;
  Eigen::Isometry3d X_HL = Eigen::Isometry3d::Identity();  // reference frame at home
  Eigen::Isometry3d X_HB = Eigen::Isometry3d::Identity();  // body (COM) frame at home
  Eigen::Vector3d p_HJ = Eigen::Vector3d::Zero();          // joint point at home
  Eigen::Vector3d axis_H = Eigen::Vector3d::UnitZ();       // unit joint axis at home
  double lower = 0.0, upper = 0.0;                         // joint limits, rad
  double mass_kg = 0.0;
  Eigen::Vector3d inertia_B = Eigen::Vector3d::Zero();  // principal moments about B, kg m^2
  double armature_kg_m2 = 0.0;      // reflected drive inertia about the joint axis (B's z axis)
  std::vector<CollisionBox> boxes;  // in B
  // The palm only: its base cylinder, axis along z_H, centre on the axis (in H = B).
  double cylinder_radius_m = 0.0, cylinder_half_height_m = 0.0;
  Eigen::Vector3d p_HCylinder = Eigen::Vector3d::Zero();
};

class HandArticulation {
 public:
  // @throws std::invalid_argument naming the setting if a length is not positive and finite.
  static HandArticulation FromModel(const hand::BarrettHandModel& model,
                                    const HandBodySettings& settings = {});

  const hand::BarrettHandModel& model() const { return model_; }
  const HandBodySettings& settings() const { return settings_; }
  const LinkDescription& link(HandLink l) const { return links_[static_cast<int>(l)]; }
  const std::array<LinkDescription, kHandLinkCount>& links() const { return links_; }
  // Height of the palm's top face above H's origin (m).
  double palm_surface_z() const;

  // The joint angle of a moving link in a hand state (spread for the F1/F2 knuckles).
  static double JointAngle(HandLink link, const hand::HandState& state);

 private:
  HandArticulation(const hand::BarrettHandModel& model, const HandBodySettings& settings);

  hand::BarrettHandModel model_;
  HandBodySettings settings_;
  std::array<LinkDescription, kHandLinkCount> links_;
};

// Poses X_HL of every link's reference frame in a hand state, from the CGA kinematics
// (link_motor[j] X_HL_home). Index = HandLink; the palm is the identity.
std::array<Eigen::Isometry3d, kHandLinkCount> CgaLinkPoses(const HandArticulation& hand,
                                                           const hand::HandState& state);

// How the hand is cut into btMultiBodies: one for the whole hand (the servo world), or one per
// finger, each based at the palm (the trial rig: see server/sim/detail/hand_rig.h for why).
enum class BulletHandLayout { kWholeHand, kPerFinger };

// The same poses as the Bullet multibodies built from `hand` in `layout` compute them (forward
// kinematics of each btMultiBody with the joint positions of `state`), for the agreement test.
std::array<Eigen::Isometry3d, kHandLinkCount> BulletLinkPoses(const HandArticulation& hand,
                                                              const hand::HandState& state,
                                                              BulletHandLayout layout);

}  // namespace graspd::sim
