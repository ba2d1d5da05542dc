// graspd/server/sim/power_grasp.h: a centred power grasp built from the hand model and the
// object's principal axes - a stand-in candidate for trials and campaign drivers until the
// grasp-style plugins (paper sec. 7) supply theirs.
//
// What. The palm faces the object's centre of mass from below its middle section:
//   x_H  along the object's long axis (the principal axis of least inertia), so the three
//        fingers, which close in planes across x_H, wrap its middle;
//   y_H  along the narrower of the two remaining principal axes (the fingers close across it,
//        from -y_H (F1, F2) and +y_H (F3));
//   z_H  = x_H x y_H, out of the palm into the object;
//   the palm's surface touches the object (clearance_m away) below the centre of mass, and H's
//   x, y origin lies on the centre's line along z_H.
// With `approach_O` set, z_H is that direction instead (e.g. -z_O: the palm above the object,
// facing down), and x_H the longest principal axis that is not nearly parallel to it,
// projected onto the palm plane.
// Spread: 0 (F1 and F2 side by side, opposing F3) for elongated objects; round_spread_rad
// (a tripod, 120 degrees between the fingers at pi/3) when the object's largest extent is
// within round_aspect of its smallest. Fingers start open.
//
// Frames: O object, H palm; metres, radians. Deterministic (the principal axes are).
#pragma once

#include <numbers>
#include <optional>

#include "server/geometry/object_model.h"
#include "server/sim/hand_articulation.h"
#include "server/sim/trial.h"

namespace graspd::sim {

struct PowerGraspOptions {
  std::optional<Eigen::Vector3d> approach_O;  // unit; from the palm into the object
  double clearance_m = 0.0;
  double round_spread_rad = std::numbers::pi / 3.0;
  double round_aspect = 1.3;
};

GraspPose CentredPowerGrasp(const HandArticulation& hand, const geometry::ObjectModel& object,
                            const PowerGraspOptions& options = {});

}  // namespace graspd::sim
