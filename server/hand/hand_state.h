// graspd/server/hand/hand_state.h: the per-trial joint state of a Barrett BH8 hand.
//
// HandState is what changes during a trial; the BarrettHandModel it refers to does not. It is a
// plain value (no allocation, trivially copyable), so each worker thread keeps its own.
//
// Joint variables (radians; zero at the encoder zero, the hand fully open; positive closes):
//   spread       Theta_k1 of F1 and F2, which turn in mirror by the same angle (one motor);
//                F3 has no spread joint and ignores it. Range [0, pi].
//   proximal[k]  Theta_k2 of finger k = 0, 1, 2 (F1, F2, F3). Range [0, 140 deg].
//   distal[k]    Theta_k3, the distal link RELATIVE to the proximal link. Range [0, 48 deg].
//                Before breakaway distal = proximal / 3 (drivetrain.h).
//   breakaway[k] whether finger k's TorqueSwitch has broken away: its proximal link is held and
//                only the distal link follows the motor (drivetrain.h, DriveFinger).
// Invariant that callers keep: distal[k] = CouplingRatio() * proximal[k] while !breakaway[k].
// Kinematics accept any finite state (also outside the limits); CheckHandState is the
// validation for input that comes from users.
#pragma once

#include <array>

#include "server/hand/barrett_hand_model.h"

namespace graspd::hand {

struct HandState {
  double spread = 0.0;
  std::array<double, 3> proximal{};
  std::array<double, 3> distal{};
  std::array<bool, 3> breakaway{};

  double proximal_of(Finger f) const { return proximal[Index(f)]; }
  double distal_of(Finger f) const { return distal[Index(f)]; }
};

// A state before any breakaway: distal[k] = CouplingRatio() * proximal[k].
HandState CoupledHandState(const BarrettHandModel& model, double spread,
                           const std::array<double, 3>& proximal);

// Whether every joint lies within the model's limits, widened by `tolerance` (rad).
bool IsWithinLimits(const BarrettHandModel& model, const HandState& state, double tolerance = 0.0);

// Validation of a state from outside (an RPC, a file).
// @throws std::invalid_argument naming the joint, its value and its range when a value is not
//         finite or lies outside the limits, or when a coupled finger breaks distal =
//         proximal / 3 by more than `coupling_tolerance` rad.
void CheckHandState(const BarrettHandModel& model, const HandState& state,
                    double coupling_tolerance = 1e-9);

}  // namespace graspd::hand
