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
// The exact check, ApproachChecker: the hand's real link solids (server/kinematic: the
// simulator's boxes and palm cylinder, as FCL shapes) against the object's exact FCL geometry
// (primitives) or its full-resolution mesh tree, for the approach pose - the palm at X_OH with
// the fingers open at the candidate's spread, where the hand must get before it closes. A
// candidate collides when a link overlaps the object deeper than the tolerance (FCL's signed
// depth for primitives; for meshes the deepest of 27 points of the link inside the solid, a
// lower bound: server/kinematic/hand_clearance.h). It costs about 2 us per candidate on a
// primitive and 3 us on a 65k-triangle scan with the palm 2 mm from it (bench/kinematic), plus
// the depth of overlapping links, after building the object's tree once per checker (tens of
// milliseconds on such a scan). The point check above stays for the
// final joint state, where the pads rest on the surface and the solids would touch anyway.
//
// Frames and units: O object, H palm; metres. Thread-safe.
#pragma once

#include <Eigen/Geometry>
#include <memory>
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

// The exact approach check (see the header comment). Build one per planning request: it keeps
// a reference to `object` and `model`, which must outlive it.
class ApproachChecker {
 public:
  // @throws std::invalid_argument if the object has no surface triangles.
  ApproachChecker(const geometry::ObjectModel& object, const hand::BarrettHandModel& model);
  ~ApproachChecker();
  ApproachChecker(const ApproachChecker&) = delete;
  ApproachChecker& operator=(const ApproachChecker&) = delete;

  // The open hand (proximal and distal joints 0, `spread_rad`) at X_OH. deepest_m is minus the
  // deepest overlap (0 if none), `where` its link ("palm", "F2 proximal", ...).
  HandCollision Check(double spread_rad, const Eigen::Isometry3d& X_OH,
                      const HandCollisionOptions& options = {}) const;

 private:
  struct Parts;
  std::unique_ptr<Parts> parts_;
};

}  // namespace graspd::styles
