// graspd/tests/hand/dh_reference.h: an independent forward kinematics of the BH8 by Craig
// modified Denavit-Hartenberg 4 x 4 matrices, the baseline that the CGA kinematics are tested
// and timed against (tests/hand, bench/hand).
//
// Convention (../shared/reference/barrett_bh8.json 'conventions', BH8 manual sec. 9.5):
//   T(i-1, i) = RotX(alpha_{i-1}) TransX(a_{i-1}) RotZ(theta_i) TransZ(d_i)
//   joint 1: a = r Aw, alpha = 0,     d = Dw, theta = r Theta_k1 - (pi/2) j
//   joint 2: a = A1,   alpha = pi/2,  d = 0,  theta = Theta_k2 + Phi2
//   joint 3: a = A2,   alpha = 0,     d = 0,  theta = Theta_k3 + Phi3
//   tip T:   a = A3,   alpha = -pi/2, d = D3, theta = 0
// with r = -1, 1, 0 and j = 1, 1, -1 for F1, F2, F3. Frame i's z axis is joint i's axis; the
// proximal joint centre is frame 2's origin, the distal joint frame 3's, the distal link end
// is A3 along frame 3's x axis, the fingertip is frame T's origin.
//
// It shares nothing with server/hand but the parameter struct (plain numbers).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>

#include "server/hand/barrett_hand_model.h"

namespace graspd::hand::testing {

// RotX(alpha) TransX(a) RotZ(theta) TransZ(d), multiplied out, from cos and sin of theta.
inline Eigen::Matrix4d ModifiedDh(double alpha, double a, double ct, double st, double d) {
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  Eigen::Matrix4d t;
  t << ct, -st, 0.0, a,                //
      st * ca, ct * ca, -sa, -sa * d,  //
      st * sa, ct * sa, ca, ca * d,    //
      0.0, 0.0, 0.0, 1.0;
  return t;
}

inline Eigen::Matrix4d ModifiedDh(double alpha, double a, double theta, double d) {
  return ModifiedDh(alpha, a, std::cos(theta), std::sin(theta), d);
}

struct DhFinger {
  Eigen::Matrix4d frame1, frame2, frame3, frame_tip;  // T_W1, T_W2, T_W3, T_WT
  Eigen::Vector3d proximal_joint, distal_joint, distal_link_end, fingertip;
  Eigen::Vector3d proximal_axis, distal_axis;
};

// The D-H joint angles theta_1..3 of a finger.
inline std::array<double, 3> DhThetas(const KinematicParameters& p, int finger, double spread,
                                      double proximal, double distal) {
  constexpr std::array<double, 3> kR = {-1.0, 1.0, 0.0};
  constexpr std::array<double, 3> kJ = {1.0, 1.0, -1.0};
  return {kR[finger] * spread - 0.5 * M_PI * kJ[finger], proximal + p.phi2, distal + p.phi3};
}

// The chain from cos and sin of the three D-H angles (so a caller can batch its trigonometry).
inline void DhFingerKinematicsCS(const KinematicParameters& p, int finger,
                                 const std::array<double, 3>& cos_theta,
                                 const std::array<double, 3>& sin_theta, DhFinger& out) {
  constexpr std::array<double, 3> kR = {-1.0, 1.0, 0.0};
  const double r = kR[finger];
  out.frame1 = ModifiedDh(0.0, r * p.aw, cos_theta[0], sin_theta[0], p.dw);
  out.frame2 = out.frame1 * ModifiedDh(0.5 * M_PI, p.a1, cos_theta[1], sin_theta[1], 0.0);
  out.frame3 = out.frame2 * ModifiedDh(0.0, p.a2, cos_theta[2], sin_theta[2], 0.0);
  out.frame_tip = out.frame3 * ModifiedDh(-0.5 * M_PI, p.a3, 1.0, 0.0, p.d3);
  out.proximal_joint = out.frame2.block<3, 1>(0, 3);
  out.distal_joint = out.frame3.block<3, 1>(0, 3);
  out.distal_link_end = out.distal_joint + p.a3 * out.frame3.block<3, 1>(0, 0);
  out.fingertip = out.frame_tip.block<3, 1>(0, 3);
  out.proximal_axis = out.frame2.block<3, 1>(0, 2);
  out.distal_axis = out.frame3.block<3, 1>(0, 2);
}

inline void DhFingerKinematics(const KinematicParameters& p, int finger, double spread,
                               double proximal, double distal, DhFinger& out) {
  const std::array<double, 3> theta = DhThetas(p, finger, spread, proximal, distal);
  DhFingerKinematicsCS(p, finger, {std::cos(theta[0]), std::cos(theta[1]), std::cos(theta[2])},
                       {std::sin(theta[0]), std::sin(theta[1]), std::sin(theta[2])}, out);
}

// The geometric Jacobian of the fingertip from the D-H frames: z_i x (p_T - o_i) per joint
// (spread about frame 1's z, scaled by r because Theta_k1 enters theta_1 as r Theta_k1).
inline Eigen::Matrix3d DhFingertipJacobian(int finger, const DhFinger& f) {
  constexpr std::array<double, 3> kR = {-1.0, 1.0, 0.0};
  auto column = [&f](const Eigen::Matrix4d& frame) {
    const Eigen::Vector3d z = frame.block<3, 1>(0, 2);
    const Eigen::Vector3d o = frame.block<3, 1>(0, 3);
    return Eigen::Vector3d(z.cross(f.fingertip - o));
  };
  Eigen::Matrix3d j;
  j.col(0) = kR[finger] * column(f.frame1);
  j.col(1) = column(f.frame2);
  j.col(2) = column(f.frame3);
  return j;
}

}  // namespace graspd::hand::testing
