// graspd/server/kinematic/hand_clearance.h: collision and clearance of the whole BH8 against
// an object at a palm pose and joint state.
//
// What. The hand's nine links (hand_links.h) are placed in the object frame,
//   X_OS = X_OH * X_HL(q) * X_LS    (palm pose, CGA forward kinematics, shape in its link),
// and each shape is tested against the object's FCL geometry (collision_object.h):
//   HandCollides          yes/no, stopping at the first overlapping shape (the cheap test for
//                         filtering candidates);
//   ComputeHandClearance  per link: distance, the closest pair of points (on the link and on
//                         the object, in O), overlap and its depth; for the hand: the smallest
//                         clearance and which link has it, and the deepest penetration.
// Shapes whose bounding sphere is farther from the object's bounding box than the answer
// could be skip FCL.
//
// Penetration depth, and what it means (PenetrationMethod):
//   kFclSignedDistance  primitive objects: FCL's signed distance of the two convex solids
//                       (GJK/EPA): the exact translational penetration depth, to EPA's
//                       tolerance;
//   kDeepestPointBound  meshes and parametric objects: FCL's mesh distance is 0 on overlap, so
//                       the depth is the deepest of 27 points of the shape (box: corners, edge
//                       midpoints, face centres, centre; cylinder: 3 sections x (centre + 8 rim
//                       points)) inside the solid, by the object's exact signed distance
//                       (ObjectModel::SignedDistance). A lower bound of the penetration depth: a
//                       point d deep inside stays inside under any translation shorter than d.
//                       Exact when the deepest point of the shape is one of the samples (a face
//                       sunk flat into a face, a corner into a face).
// Signs: distance_m > 0 apart; <= 0 on overlap: -depth (FCL's for primitives; for meshes minus
// the bound when the depth is computed, else 0).
//
// Frames: O object, H palm (server/common/frames.h). Units: metres. Thread-safe (the hand and
// the object are only read); nothing is cached between calls.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <limits>
#include <optional>

#include "server/hand/hand_state.h"
#include "server/kinematic/collision_object.h"
#include "server/kinematic/kinematic_hand.h"

namespace graspd::kinematic {

enum class PenetrationMethod { kNone, kFclSignedDistance, kDeepestPointBound };
std::string_view PenetrationMethodName(PenetrationMethod method);

// One link against the object.
struct LinkClearance {
  HandLink link = HandLink::kPalm;
  bool colliding = false;
  double distance_m = std::numeric_limits<double>::infinity();  // see the header comment
  double penetration_m = 0.0;                                   // >= 0, 0 when apart
  Eigen::Vector3d p_O_link = Eigen::Vector3d::Zero();           // closest point on the link
  Eigen::Vector3d p_O_object = Eigen::Vector3d::Zero();         // and on the object
};

struct ClearanceOptions {
  // Which links take part (index = HandLink); all by default.
  std::array<bool, kHandLinkCount> links = {true, true, true, true, true, true, true, true, true};
  bool compute_penetration = true;  // the depth of overlapping links (costs more on meshes)
  // Distances and closest points of links that do not overlap. Off: only overlap and depth
  // (distance_m = -penetration_m for overlapping links, +inf for the others): FCL's mesh
  // distance costs 0.1-0.5 ms per link on a 65k-triangle scan, its collision test microseconds.
  bool compute_distance = true;
  // FCL may stop a distance once within this of the true value (m); 0: exact.
  double distance_abs_error_m = 0.0;
};

struct HandClearance {
  bool colliding = false;
  // Smallest distance_m over the links taken part, and the link that has it.
  double clearance_m = std::numeric_limits<double>::infinity();
  HandLink closest_link = HandLink::kPalm;
  Eigen::Vector3d p_O_link = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_O_object = Eigen::Vector3d::Zero();
  // Deepest penetration over the links (>= 0), the link, and how it was measured.
  double penetration_m = 0.0;
  HandLink deepest_link = HandLink::kPalm;
  PenetrationMethod penetration_method = PenetrationMethod::kNone;
  std::array<LinkClearance, kHandLinkCount> links;
};

// X_OS of link shapes from the link's pose in O.
Eigen::Isometry3d ShapePose(const KinematicHand& hand, HandLink link, std::size_t shape,
                            const Eigen::Isometry3d& X_OL);

// One link at X_OL (its frame L in O), its shapes grown by KinematicHand::kMargins[level]:
// false proves the link at least that margin away.
bool LinkCollides(const KinematicHand& hand, const CollisionObject& object, HandLink link,
                  const Eigen::Isometry3d& X_OL, std::size_t level = KinematicHand::kExact);
// A point (in O) where the link grown by kMargins[level] overlaps the object most deeply, by
// FCL's contacts; nullopt when it does not overlap. For a link within the margin of the surface
// it lies within about the margin of where the link is closest to the object.
std::optional<Eigen::Vector3d> LinkContactPoint(const KinematicHand& hand,
                                                const CollisionObject& object, HandLink link,
                                                const Eigen::Isometry3d& X_OL, std::size_t level);
// The link's distance and closest points; with compute_penetration, its depth when it overlaps.
LinkClearance ComputeLinkClearance(const KinematicHand& hand, const CollisionObject& object,
                                   HandLink link, const Eigen::Isometry3d& X_OL,
                                   bool compute_penetration, double abs_error_m = 0.0);

// The whole hand: link poses from the CGA kinematics of `state`, the palm at X_OH.
// first_colliding (optional) receives the first overlapping link found.
bool HandCollides(const KinematicHand& hand, const CollisionObject& object,
                  const hand::HandState& state, const Eigen::Isometry3d& X_OH,
                  const std::array<bool, kHandLinkCount>& links = {true, true, true, true, true,
                                                                   true, true, true, true},
                  HandLink* first_colliding = nullptr);
HandClearance ComputeHandClearance(const KinematicHand& hand, const CollisionObject& object,
                                   const hand::HandState& state, const Eigen::Isometry3d& X_OH,
                                   const ClearanceOptions& options = {});

}  // namespace graspd::kinematic
