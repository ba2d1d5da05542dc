// graspd/server/plugin/sdk/controller.h: the interface of a controller plugin (paper §9).
//
// A controller closes the loop between perception and action: each step it receives the
// estimated pose of the object in the palm frame, the hand's actual joint angles and the target
// grasps (one per style, from §8), chooses a target and returns the desired joint angles and
// joint velocities. Unlike a style, a controller keeps state between steps (Reset() clears it);
// one instance serves one stream at a time. Exceptions are caught at the plugin boundary.
//
// Units: metres, radians, seconds. Frames: H palm, O object.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "server/cga/motor.h"
#include "server/plugin/sdk/grasp_style.h"
#include "server/plugin/sdk/options.h"
#include "server/plugin/sdk/plugin_abi.h"

namespace graspd::plugin {

struct ControllerTarget {
  std::string style;    // plugin name of the style that planned it
  cga::Motor M_HO;      // the object's pose in the palm frame at the grasp
  JointTargets joints;  // the target joint angles alpha_t
};

struct ControlInput {
  const hand::BarrettHandModel* hand = nullptr;  // never null when a plugin is called
  cga::Motor M_HO_estimated;                     // estimated object pose in the palm frame
  JointTargets joints_actual;                    // alpha_a
  std::span<const ControllerTarget> targets;     // at least one
  double dt_s = 0.0;                             // time since the previous step
  OptionValues options;
};

struct ControlOutput {
  int chosen_target = -1;       // index into targets
  double pose_error = 0.0;      // epsilon of eq. 59 (dimensionless; the plugin says how)
  JointTargets joints_desired;  // alpha_d
  JointTargets joint_velocity_rad_s;
  std::string note;
};

class Controller {
 public:
  virtual ~Controller() = default;
  virtual void Reset() = 0;
  virtual ControlOutput Step(const ControlInput& input) = 0;
};

}  // namespace graspd::plugin
