// graspd/plugins/servo/servo_law.h: the visual-servo law of the paper's sec. 9, as free functions
// that graspd.controller.cga_servo (cga_servo_controller.cpp) calls and the tests check one by one.
//
// One control step, for the estimated object pose M_HO_e (object O in the palm frame H), the
// actual joint angles alpha_a and the targets (M_HO_t, alpha_t) of the grasp styles (sec. 8):
//
//  1. Pose error of each target (PoseError). The paper compares "the pose of the object estimated"
//     with "each one of the target poses" without saying how. graspd takes the motor that carries
//     the target object frame onto the estimated one, M_e = ~M_HO_t M_HO_e (= M_OtOe, so the error
//     does not depend on where the palm is), and its logarithm, the bivector
//     Log(M_e) = b + m e_inf (cga/motor.h). For a turn by theta, |b| = theta / 2; for a pure shift
//     by t, |m| = |t| / 2; for a screw, 2|m| is how far the screw moves the target frame's origin.
//     With a length scale l (option length_scale_m) and an angle scale a (angle_scale_rad):
//         eps^2 = (2 |b| / a)^2 + (2 |m| / l)^2          dimensionless.
//  2. Style choice (ChooseTarget): the target of least eps ("the closest pose"). The paper
//     switches freely; noise in the estimate can then flip between two nearly equal targets
//     every frame, so the current target is kept unless another is closer by switch_hysteresis
//     (0 gives the paper's rule).
//  3. Desired angles (BlendJoints), eq. 59:
//         alpha_d = alpha_t e^{-eps^2} + (1 - e^{-eps^2}) alpha_a
//     at eps = 0 the target, as eps -> inf the actual angles (the hand waits). The paper's alpha is
//     "the angle of the finger": graspd blends the finger (proximal, distal) joints by eq. 59;
//     the spread is not a finger angle (it pre-shapes the hand) and goes to the chosen target's
//     spread at once, unless blend_spread asks for eq. 59 on it too. The targets of sec. 8 put
//     the fingertips ON the contacts, which squeezes nothing: the finger targets are closed past
//     the contact by squeeze_rad (proximal; distal coupled at 1/3) so that the torque-limited
//     drive presses once the finger touches. alpha_d is clamped to the joint limits.
//  4. Joint velocities (JointVelocities), eq. 40 stacked for the three fingers (the paper works
//     one finger): the fingertip error dx = x_T(alpha_d) - x_T(alpha_a) (9-vector, m) and the
//     9 x 4 motor Jacobian J of server/hand (spread motor, F1, F2, F3 motors; it carries eq. 40's
//     coefficients in radians and the coupled distal joint, see kinematics.h: the paper's 2/35,
//     1/125, 1/375 are degrees per encoder count and its -2/35 sign belongs to the line's
//     orientation) give the motor rates by damped least squares
//         u = J^T (J J^T + lambda^2 I)^{-1} dx / dt,
//     then the joint rates through the drivetrain (spread = u_s / 17.5, proximal = u_k / 125,
//     distal = u_k / 375 while coupled). The rates are scaled down by one common factor until
//     every joint is within its speed limit (so the direction, a descent direction of |dx|^2 for
//     any lambda >= 0, is kept), and then each motor is cut so that no joint passes a limit
//     within dt.
//
// Units: metres, radians, seconds. Frames: H palm (the hand model's W), O object.
// Nothing here allocates after the first call; no state (the controller keeps the choice).
#pragma once

#include <span>
#include <string>

#include "server/cga/motor.h"
#include "server/hand/barrett_hand_model.h"
#include "server/plugin/sdk/controller.h"

namespace graspd::servo {

struct ServoParameters {
  double length_scale_m = 0.02;    // l: translation of one unit of eps
  double angle_scale_rad = 0.2;    // a: rotation of one unit of eps
  double switch_hysteresis = 0.5;  // eps margin before the chosen target changes
  double squeeze_rad = 0.25;       // finger targets closed past the contact (proximal)
  bool blend_spread = false;       // eq. 59 on the spread too (else: straight to the target)
  double max_spread_speed_rad_s = 1.0;
  double max_proximal_speed_rad_s = 1.5;
  double max_distal_speed_rad_s = 1.5;
  double joint_limit_margin_rad = 0.0;  // alpha_d and the motion stay this far inside limits
  double dls_damping_m = 1e-3;          // lambda, m per motor radian
};

// eps of step 1 for estimate M_HO_e against target M_HO_t.
double PoseError(const cga::Motor& M_HO_target, const cga::Motor& M_HO_estimated,
                 const ServoParameters& parameters);

// Step 2: the index of the target of least eps, or `current` when it is within
// switch_hysteresis of the least (current < 0: none yet). Writes every target's eps to
// `errors` (same size as targets). @throws std::invalid_argument if there is no target.
int ChooseTarget(std::span<const plugin::ControllerTarget> targets,
                 const cga::Motor& M_HO_estimated, int current, const ServoParameters& parameters,
                 std::span<double> errors);

// Step 3: eq. 59 with the squeeze and the limits.
plugin::JointTargets BlendJoints(const hand::BarrettHandModel& hand,
                                 const plugin::JointTargets& target,
                                 const plugin::JointTargets& actual, double eps,
                                 const ServoParameters& parameters);

// Step 4: joint rates (rad/s) that move the fingertips from `actual` toward `desired` in dt_s.
// dt_s <= 0 gives zero rates.
plugin::JointTargets JointVelocities(const hand::BarrettHandModel& hand,
                                     const plugin::JointTargets& desired,
                                     const plugin::JointTargets& actual, double dt_s,
                                     const ServoParameters& parameters);

// The fingertip positions (H, m) of F1, F2, F3 for joint angles `joints`, stacked; the
// distal joints as given (a finger whose distal differs from proximal / 3 by more than
// 1e-3 rad counts as broken away).
Eigen::Matrix<double, 9, 1> FingertipPositions(const hand::BarrettHandModel& hand,
                                               const plugin::JointTargets& joints);

// The whole step (1-4).
plugin::ControlOutput ServoStep(const plugin::ControlInput& input, int current_target,
                                const ServoParameters& parameters);

}  // namespace graspd::servo
