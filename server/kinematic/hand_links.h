// graspd/server/kinematic/hand_links.h: the collision geometry of the BH8's rigid links for the
// kinematic checks, and where each link is at a joint state.
//
// What. HandLinkGeometry turns a BarrettHandModel into nine rigid links in the order of the
// simulator's multibody (server/sim/hand_articulation.h), each a few primitive shapes:
//   palm          the base cylinder (radius HandBodies::palm_radius, axis z_H) and F3's fixed
//                 clevis (F3 has no spread joint, so its knuckle is part of the palm);
//   F1/F2 knuckle the clevis box around J2, turning with the spread;
//   proximal      a box from link_behind_joint_m behind J2 to proximal_link.length along
//                 J2 -> J3, width along the joint axis, thickness across;
//   distal        the same for the distal link from J3.
// The extents come from the model's HandBodies (the CAD boxes), and what the model does not
// say from LinkGeometrySettings (hand::LinkShapeSettings, as sim::HandBodySettings): the frames
// and box ranges are those of hand::ComputeHandLinkLayout, as HandArticulation's, so that FCL
// links and Bullet links are the same solids (tests/kinematic/hand_links_test.cpp compares the two
// shape for shape). Bullet rounds every box edge by a 1 mm margin inside the box; here the edges
// are sharp (faces agree).
//
// Frames (server/common/frames.h). H palm. Each link j has a reference frame Lj, the one the
// CGA kinematics move (server/hand/kinematics.h: a point fixed to link j at home, p, is at
// link_motor[j](p)), with HandArticulation's axes:
//   knuckle   origin at the spread point, x along the finger's radial direction, z along the
//             spread axis;
//   proximal  origin at J2, x along J2 -> J3, z along the joint axis (y: the grasp side);
//   distal    origin at J3, x along J3 -> link end, z along the joint axis.
// X_HL(q) = link_motor[level](q) * X_HL(0); the palm's L is H. Shapes are placed in L by X_LS
// (a box's axes are its edges; a cylinder's axis is its z).
//
// Units: metres, radians. Invariants: positive extents, orthonormal right-handed frames.
// Immutable after construction; share one per hand preset across threads.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <string_view>
#include <vector>

#include "server/hand/barrett_hand_model.h"
#include "server/hand/hand_links.h"
#include "server/hand/hand_state.h"
#include "server/hand/kinematics.h"

namespace graspd::kinematic {

// The hand's rigid parts and their settings: one definition in server/hand/hand_links.h,
// shared with sim::HandArticulation.
using hand::DistalLink;
using hand::FingerOf;
using hand::HandLink;
using hand::HandLinkName;
using hand::kHandLinkCount;
using hand::LinkLevel;
using hand::ProximalLink;
using LinkGeometrySettings = hand::LinkShapeSettings;

enum class ShapeKind { kBox, kCylinder };

// One convex solid fixed to a link: a box (half extents along its axes) or a cylinder (radius,
// half height along its z), placed in the link frame L by X_LS.
struct LinkShape {
  ShapeKind kind = ShapeKind::kBox;
  Eigen::Isometry3d X_LS = Eigen::Isometry3d::Identity();
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();  // box
  double radius_m = 0.0, half_height_m = 0.0;              // cylinder
  // Radius of a sphere about S's origin that holds the shape (m), for cheap culling.
  double bounding_radius_m = 0.0;
};

struct LinkGeometry {
  HandLink link = HandLink::kPalm;
  Eigen::Isometry3d X_HL_home = Eigen::Isometry3d::Identity();  // L at the encoder zero
  std::vector<LinkShape> shapes;
  // The point the link turns about while its finger closes (J2 for the proximal link, J3 for
  // the distal one), in L, and the largest distance (m) of any shape point from it: bounds how
  // fast the link sweeps (conservative advancement in closure.h).
  Eigen::Vector3d p_LJ = Eigen::Vector3d::Zero();
  double reach_from_joint_m = 0.0;
};

class HandLinkGeometry {
 public:
  // @throws std::invalid_argument naming the setting if a length is not positive and finite.
  static HandLinkGeometry FromModel(const hand::BarrettHandModel& model,
                                    const LinkGeometrySettings& settings = {});

  const hand::BarrettHandModel& model() const { return model_; }
  const LinkGeometrySettings& settings() const { return settings_; }
  const LinkGeometry& link(HandLink l) const { return links_[static_cast<std::size_t>(l)]; }
  const std::array<LinkGeometry, kHandLinkCount>& links() const { return links_; }

 private:
  HandLinkGeometry(const hand::BarrettHandModel& model, const LinkGeometrySettings& settings);

  hand::BarrettHandModel model_;
  LinkGeometrySettings settings_;
  std::array<LinkGeometry, kHandLinkCount> links_;
};

using LinkPoses = std::array<Eigen::Isometry3d, kHandLinkCount>;

// X_HL of every link from already computed kinematics, and from a state.
void ComputeLinkPoses(const HandLinkGeometry& geometry, const hand::HandKinematics& kinematics,
                      LinkPoses& X_HL);
LinkPoses ComputeLinkPoses(const HandLinkGeometry& geometry, const hand::HandState& state);

}  // namespace graspd::kinematic
