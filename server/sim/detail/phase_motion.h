// graspd/server/sim/detail/phase_motion.h: the palm's path and the loads on the object during
// each kind of phase (trial_protocol.h), as functions of the time since the phase began.
//
// Internal to server/sim; no Bullet. Paths use the quintic smoothstep 10u^3 - 15u^4 + 6u^5,
// whose velocity and acceleration vanish at both ends, so consecutive phases join without a
// jerk in the palm's velocity.
#pragma once

#include <Eigen/Geometry>

#include "server/sim/trial_protocol.h"

namespace graspd::sim::detail {

double SmoothStep(double u);  // u clamped to [0, 1]

// The phase's length in seconds (Close: its maximum).
double PhaseDuration(const Phase& phase);

// X_WH at time tau into the phase that started with the palm at X_WH_start.
Eigen::Isometry3d PalmPose(const Phase& phase, const Eigen::Isometry3d& X_WH_start, double tau);

struct ObjectLoad {
  Eigen::Vector3d gravity_W = Eigen::Vector3d::Zero();  // acceleration, m/s^2
  Eigen::Vector3d force_W = Eigen::Vector3d::Zero();    // on the centre of mass, N
};
// The loads at time tau: `closing` phases (Approach, Close) feel gravity only if
// gravity_while_closing; R_WH is the palm's orientation at the phase's start.
ObjectLoad PhaseLoad(const Phase& phase, const TrialProtocol& protocol, double mass_kg,
                     const Eigen::Matrix3d& R_WH, double tau);

// The velocity (v_W of H's origin, omega_W) that carries pose a to pose b in time h.
void VelocityBetween(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double h,
                     Eigen::Vector3d& v_W, Eigen::Vector3d& omega_W);

}  // namespace graspd::sim::detail
