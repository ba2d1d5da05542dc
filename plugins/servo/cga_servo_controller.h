// graspd/plugins/servo/cga_servo_controller.h: graspd.controller.cga_servo, the paper's sec. 9
// visual servo as a controller plugin (the law itself: servo_law.h).
//
// Each Step: the error eps of the estimated object pose against every target (the styles'
// sec. 8 poses), the nearest target (kept against noise by switch_hysteresis), eq. 59's desired
// angles and the joint velocities by the stacked differential kinematics of eq. 40, within the
// joint and speed limits. State: the chosen target (Reset forgets it).
//
// Options (name, unit, default, range):
//   length_scale_m            m     0.02   [1e-4, 1]   translation of one unit of eps
//   angle_scale_rad           rad   0.2    [1e-3, pi]  rotation of one unit of eps
//   switch_hysteresis         1     0.5    [0, 100]    eps margin before switching target
//   squeeze_rad               rad   0.25   [0, 1]      finger targets closed past the contact
//   blend_spread              bool  false              eq. 59 on the spread too
//   max_spread_speed_rad_s    rad/s 1.0    [1e-3, 10]
//   max_proximal_speed_rad_s  rad/s 1.5    [1e-3, 10]
//   max_distal_speed_rad_s    rad/s 1.5    [1e-3, 10]
//   joint_limit_margin_rad    rad   0      [0, 0.1]    stay this far inside every joint limit
//   dls_damping_m             m     1e-3   [0, 0.1]    damped least squares, per motor radian
// Units: metres, radians, seconds. Frames: H palm, O object.
#pragma once

#include <array>

#include "plugins/servo/servo_law.h"
#include "server/plugin/sdk/plugin.h"

namespace graspd::servo {

inline constexpr double kPi = 3.14159265358979323846;

inline constexpr std::array<plugin::OptionSpec, 10> kServoOptions = {{
    {"length_scale_m", plugin::OptionType::kDouble, "m",
     "translation error that counts as one unit of eps (eq. 59)", 0.02, "", 1e-4, 1.0},
    {"angle_scale_rad", plugin::OptionType::kDouble, "rad",
     "rotation error that counts as one unit of eps (eq. 59)", 0.2, "", 1e-3, kPi},
    {"switch_hysteresis", plugin::OptionType::kDouble, "1",
     "eps by which another target must be closer before the chosen one changes", 0.5, "", 0.0,
     100.0},
    {"squeeze_rad", plugin::OptionType::kDouble, "rad",
     "finger targets closed this far past the contact (proximal; distal coupled)", 0.25, "", 0.0,
     1.0},
    {"blend_spread", plugin::OptionType::kBool, "",
     "apply eq. 59 to the spread too (else it goes to the target spread at once)", 0.0, "", 0.0,
     1.0},
    {"max_spread_speed_rad_s", plugin::OptionType::kDouble, "rad/s", "spread speed limit", 1.0, "",
     1e-3, 10.0},
    {"max_proximal_speed_rad_s", plugin::OptionType::kDouble, "rad/s", "proximal joint speed limit",
     1.5, "", 1e-3, 10.0},
    {"max_distal_speed_rad_s", plugin::OptionType::kDouble, "rad/s", "distal joint speed limit",
     1.5, "", 1e-3, 10.0},
    {"joint_limit_margin_rad", plugin::OptionType::kDouble, "rad",
     "desired angles and motions stay this far inside every joint limit", 0.0, "", 0.0, 0.1},
    {"dls_damping_m", plugin::OptionType::kDouble, "m",
     "damping of the least-squares solve of eq. 40, per motor radian", 1e-3, "", 0.0, 0.1},
}};

// The parameters of servo_law.h from validated option values.
ServoParameters ParametersFromOptions(const plugin::OptionValues& options);

}  // namespace graspd::servo
