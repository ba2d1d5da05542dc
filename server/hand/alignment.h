// graspd/server/hand/alignment.h: the pose of the hand that puts its fingertips on the
// contact points (paper sec. 8.1, eq. 58).
//
// Frames. The fingertips X_k are given in the hand frame H (the manual's palm frame W, in
// which server/hand computes them), the contacts P_k in the object frame O. The result is the
// motor M_OH, the pose of the hand in the object frame: M_OH(X_k) lands on P_k
// (server/common/frames.h: M_AB maps B coordinates to A coordinates). Metres.
//
// Eq. 58, as three motors M_OH = M3 M2 M1 (M1 acts first):
//   M1  the translation between the centres of the circles Z_h = X1 ^ X2 ^ X3 and
//       Z_o = P1 ^ P2 ^ P3 (cga::Circle::Through, Center);
//   M2  the rotation about the line through the contact circle's centre, along n_h x n_o, that
//       turns the hand circle's plane onto the contact circle's (oriented normals, so a
//       triangle is never mirrored; a half turn about an in-plane line when they oppose);
//   M3  the rotation about the contact circle's axis that brings X3 onto the ray of P3.
// The paper writes each step as the exponential of a wedge of two entities; graspd builds the
// same motors from the circles' centres and normals, which is exact and has no scale to fix.
// For congruent triangles (same side lengths, same orientation) this is exact: both circles
// then have the same radius, so after M1 and M2 the triangles lie on one circle and M3 maps one
// onto the other. Otherwise eq. 58 depends on which vertex M3 uses and leaves residuals that
// are not minimal, so graspd finishes with a least-squares rigid fit (Horn's closed-form
// quaternion solution, the same optimum as Kabsch's) of M58(X_k) onto P_k: the returned M_OH
// minimises sum_k |M_OH(X_k) - P_k|^2 over all rigid motions, and for congruent triangles the
// correction is the identity to rounding. The eq. 58 motor and its residuals are reported too.
// When a triangle is degenerate (collinear points, no circle) eq. 58 is undefined; the
// least-squares fit alone is returned and `used_eq58` is false.
#pragma once

#include <Eigen/Core>
#include <array>

#include "server/cga/motor.h"
#include "server/hand/kinematics.h"

namespace graspd::hand {

struct AlignmentOptions {
  // Finish eq. 58 with the least-squares rigid fit (see the header). Off: M_OH is eq. 58's.
  bool least_squares_refinement = true;
  // A triangle whose area is below this fraction of its longest side squared is degenerate.
  double degenerate_area_ratio = 1e-9;
};

struct HandObjectAlignment {
  cga::Motor M_OH;                     // pose of the hand in the object frame
  std::array<double, 3> residual_m{};  // |M_OH(X_k) - P_k|
  double rms_residual_m = 0.0;
  cga::Motor M_OH_eq58;                     // eq. 58 alone (M3 M2 M1); = M_OH if !used_eq58
  std::array<double, 3> eq58_residual_m{};  // its residuals
  bool used_eq58 = false;                   // false for a degenerate triangle
};

// @throws std::invalid_argument if a point is not finite or a triangle collapses to a point.
HandObjectAlignment AlignHandToContacts(const std::array<Eigen::Vector3d, 3>& fingertips_H,
                                        const std::array<Eigen::Vector3d, 3>& contacts_O,
                                        const AlignmentOptions& options = {});

// The fingertips of a kinematics result (F1, F2, F3) against contacts of F1, F2, F3.
HandObjectAlignment AlignHandToContacts(const HandKinematics& kinematics,
                                        const std::array<Eigen::Vector3d, 3>& contacts_O,
                                        const AlignmentOptions& options = {});

// The rigid motion M minimising sum_k |M(x_k) - y_k|^2 (Horn's quaternion method), for any
// number of pairs >= 1. Exposed for tests and for callers with more than three contacts.
// @throws std::invalid_argument if the sizes differ, are zero, or a point is not finite.
cga::Motor LeastSquaresRigidFit(const Eigen::Vector3d* x, const Eigen::Vector3d* y, int count);

}  // namespace graspd::hand
