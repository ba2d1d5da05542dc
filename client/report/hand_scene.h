// graspd/client/report/hand_scene.h: the Barrett BH8 as the viewer draws it: the links the
// physics simulates, posed per trajectory sample by graspd's CGA kinematics.
//
// What. The viewer shows exactly the bodies the trial simulated: sim::HandArticulation (built
// from the hand model's link dimensions, server/hand/) gives each link's collision boxes in its
// body frame B (and the palm's base cylinder), and sim::CgaLinkPoses gives every link's
// reference frame L in the palm frame H for a joint state (server/hand/kinematics.h). The
// viewer only applies the poses computed here; it does no kinematics of its own.
//
// Frames (server/common/frames.h): A is whatever frame the palm pose is given in: W for a
// trajectory sample (palm_pose_in_world = X_WH), O for a planned candidate (X_OH). A link's
// body pose is X_AB = X_AH * X_HL(q) * X_LB, X_LB fixed (the home pose's L -> B offset).
// Units: metres. Poses go to JSON as [x, y, z, qx, qy, qz, qw] (three.js's order).
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <nlohmann/json.hpp>
#include <string_view>

#include "server/hand/hand_state.h"
#include "server/sim/hand_articulation.h"

namespace graspd::client::report {

using LinkPoses = std::array<Eigen::Isometry3d, sim::kHandLinkCount>;

class HandScene {
 public:
  // preset "" means the model's default. @throws std::invalid_argument for an unknown preset.
  static HandScene ForPreset(std::string_view preset);

  const std::string& preset() const { return hand_.model().preset(); }
  // {"preset", "links": [{"name", "boxes": [{"center_m", "half_m"}], "cylinder"?}]}: every
  // link's shapes in its body frame B, in HandLink order.
  nlohmann::json ShapesJson() const;
  // X_AB of each link (HandLink order) for the palm pose X_AH and the joint state.
  LinkPoses BodyPoses(const Eigen::Isometry3d& X_AH, const hand::HandState& state) const;

 private:
  explicit HandScene(sim::HandArticulation hand);

  sim::HandArticulation hand_;
  LinkPoses X_LB_;
};

// [x, y, z, qx, qy, qz, qw], positions rounded to 1 um and quaternion terms to 1e-6 (the
// viewer cannot show more, and it keeps the report small).
nlohmann::json PoseJson(const Eigen::Isometry3d& X);

}  // namespace graspd::client::report
