// graspd/plugins/common/hand_collision.h: a cheap test of whether the hand, at its final joint
// state and pose, sits inside the object.
//
// What. Points on the palm disk (radius bodies().palm_radius at the finger-joint plane z = Dw,
// where the knuckles stand and the palm contacts of style two are) and along the three links
// of each finger (spread point -> J2 -> J3 -> distal link end, on the link axes) are mapped to
// O with X_OH and tested with ObjectModel::SignedDistance. The hand collides when a point lies
// deeper inside the object than `tolerance_m`. The link axes run D3 (9.5 mm on the BH8-282)
// behind the fingertip pads, so a pad resting on the surface does not count as a collision;
// the links' thickness is otherwise ignored (a cheap check, not a collision model: the
// simulator has the real one). Points farther from the bounding sphere's centre than its
// radius cannot be inside and skip the distance query.
//
// Frames and units: O object, H palm; metres. Thread-safe.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "server/geometry/object_model.h"
#include "server/hand/barrett_hand_model.h"
#include "server/hand/hand_state.h"

namespace graspd::styles {

struct HandCollisionOptions {
  double tolerance_m = 0.002;  // how deep a point may be inside before it counts
  int palm_rings = 2;          // rings on the palm disk besides its centre
  int palm_points_per_ring = 12;
  int points_per_link = 4;  // along each link axis, ends included
  bool check_palm = true;   // style two presses the palm on the object and checks it itself
};

struct HandCollision {
  bool colliding = false;
  double deepest_m = 0.0;  // most negative signed distance met (0 if none inside)
  std::string where;       // "palm", "F2 distal link", ... of the deepest point
};

HandCollision CheckHandCollision(const geometry::ObjectModel& object,
                                 const hand::BarrettHandModel& model, const hand::HandState& state,
                                 const Eigen::Isometry3d& X_OH,
                                 const HandCollisionOptions& options = {});

// The palm-disk sample points in H (centre first), as CheckHandCollision uses them.
std::vector<Eigen::Vector3d> PalmDiskPoints_H(const hand::BarrettHandModel& model, int rings,
                                              int points_per_ring);

}  // namespace graspd::styles
