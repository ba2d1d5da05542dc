// graspd/server/hand/hand_links.h: the BH8's nine rigid links, named once for the simulator
// (server/sim/hand_articulation.h) and the kinematic checks (server/kinematic/hand_links.h),
// and the link frames and box ranges both build their solids from.
//
// What. HandLink lists the palm (with F3's fixed knuckle) and the eight moving links in the
// order of the simulator's multibody, with their names and the finger <-> link mappings.
// ComputeHandLinkLayout turns a BarrettHandModel into each link's reference frame L at the
// encoder zero and its collision boxes as ranges along a frame's axes:
//   palm          the base cylinder (radius HandBodies::palm_radius, axis z_H) and F3's fixed
//                 clevis (F3 has no spread joint, so its knuckle is part of the palm);
//   F1/F2 knuckle the clevis box around J2, turning with the spread;
//   proximal      a box from link_behind_joint_m behind J2 to proximal_link.length along
//                 J2 -> J3, width along the joint axis, thickness across;
//   distal        the same for the distal link from J3.
// The extents come from the model's HandBodies (CAD bounding boxes); what the model does not
// say comes from LinkShapeSettings (BH8-282 defaults: palm mesh 60 mm tall, its surface 0.9 mm
// above the finger-joint plane). Each user turns the ranges into its own shapes (Bullet boxes
// about a body frame, FCL boxes in L), so both worlds hold the same solids.
//
// Frames (server/common/frames.h). Everything in the palm frame H at the encoder zero. Each
// link j has a reference frame Lj, the one the CGA kinematics move (server/hand/kinematics.h:
// a point fixed to link j at home, p, is at link_motor[LinkLevel(j)](p)):
//   knuckle   origin at the spread point, x along the finger's radial direction, z along the
//             spread axis (right-handed about it);
//   proximal  origin at J2, x along J2 -> J3, z along the joint axis (y: the grasp side);
//   distal    origin at J3, x along J3 -> link end, z along the joint axis.
// The palm's L is H.
//
// Units: metres. Invariants: orthonormal right-handed frames; lo < hi for valid settings
// (CheckLinkShapeSettings).
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <string_view>
#include <vector>

#include "server/hand/barrett_hand_model.h"

namespace graspd::hand {

// The hand's rigid parts, in the order of the simulator's multibody (kPalm is its base).
enum class HandLink : int {
  kPalm = 0,
  kF1Knuckle,
  kF1Proximal,
  kF1Distal,
  kF2Knuckle,
  kF2Proximal,
  kF2Distal,
  kF3Proximal,
  kF3Distal,
};
inline constexpr int kHandLinkCount = 9;       // kPalm and the eight moving links
std::string_view HandLinkName(HandLink link);  // "palm", "F1 knuckle", "F1 proximal", ...
// kF1Knuckle, kF2Knuckle; kPalm for F3 (its knuckle is fixed to the palm).
HandLink KnuckleLink(Finger finger);
HandLink ProximalLink(Finger finger);
HandLink DistalLink(Finger finger);
// The finger a link belongs to; kF3 for the palm (which carries F3's knuckle).
Finger FingerOf(HandLink link);
// 0 for the palm and knuckles, 1 proximal, 2 distal: the index into link_motor.
int LinkLevel(HandLink link);

// Link geometry that the hand model does not give (metres).
struct LinkShapeSettings {
  double palm_height_m = 0.060;                 // base cylinder height
  double palm_surface_above_joints_m = 0.0009;  // its top face above z = Dw
  // The knuckle's collision box: the clevis around J2, the part of the knuckle that stands
  // outside the palm cylinder (the rest lies inside it). It reaches this far inside J2 along
  // the finger and this far below the finger plane.
  double clevis_inner_length_m = 0.020;
  double clevis_depth_m = 0.020;
  // How far the proximal and distal boxes reach behind their joint (the rounded joint end).
  double link_behind_joint_m = 0.005;
};

// A box given by its ranges [lo, hi] along the axes of a frame F placed in the link frame L.
struct LinkBoxRanges {
  Eigen::Isometry3d X_LF = Eigen::Isometry3d::Identity();
  Eigen::Vector3d lo = Eigen::Vector3d::Zero();
  Eigen::Vector3d hi = Eigen::Vector3d::Zero();
};

struct LinkLayout {
  HandLink link = HandLink::kPalm;
  Eigen::Isometry3d X_HL_home = Eigen::Isometry3d::Identity();  // L at the encoder zero
  std::vector<LinkBoxRanges> boxes;  // the main box first; the palm: F3's clevis
};

struct HandLinkLayout {
  std::array<LinkLayout, kHandLinkCount> links;  // index = HandLink
  // The palm's base cylinder: axis along z_H, centre on the axis.
  double palm_cylinder_radius_m = 0.0, palm_cylinder_half_height_m = 0.0;
  Eigen::Vector3d p_HCylinder = Eigen::Vector3d::Zero();
};

// @throws std::invalid_argument naming `owner`.field if a length is not positive and finite
// (link_behind_joint_m may be 0; palm_surface_above_joints_m need only be finite).
void CheckLinkShapeSettings(const LinkShapeSettings& settings, std::string_view owner);

// Height of the palm's top face above H's origin (m): Dw + palm_surface_above_joints_m.
double PalmSurfaceZ(const BarrettHandModel& model, const LinkShapeSettings& settings);

// The link frames and boxes of `model`; `settings` as CheckLinkShapeSettings accepts.
HandLinkLayout ComputeHandLinkLayout(const BarrettHandModel& model,
                                     const LinkShapeSettings& settings);

}  // namespace graspd::hand
