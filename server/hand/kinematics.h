// graspd/server/hand/kinematics.h: direct and differential kinematics of the BH8 by motors on
// the joint-axis lines (paper sec. 5, eqs. 32-40).
//
// Direct kinematics. With the home geometry of BarrettHandModel (x1, x2, x3, L1, L2, L3 at the
// encoder zero, eqs. 21-31) and the joint angles of HandState, each finger has three motors
// (cga/motor.h: cos(t/2) - sin(t/2) L turns by +t right-handed about the unit line L):
//   M1 = cos(Theta_k1/2) - sin(Theta_k1/2) L1     spread (identity for F3)         eq. 32
//   M2 = cos(Theta_k2/2) - sin(Theta_k2/2) L2     proximal                          eq. 33
//   M3 = cos(Theta_k3/2) - sin(Theta_k3/2) L3     distal, relative to the proximal  eq. 34
// and
//   x'1 = M1 x1 ~M1,  x'2 = M1 M2 x2 ~M2 ~M1,  x'3 = M1 M2 M3 x3 ~M3 ~M2 ~M1     eqs. 35-37
//   L'1 = L1,  L'2 = M1 L2 ~M1,  L'3 = M1 M2 L3 ~M2 ~M1                          eqs. 38-39
// The fingertip moves with x'3. Conventions fixed against the paper:
//  * eq. 32 writes M1 = cos + sin L1 while eqs. 33-34 write cos - sin. graspd uses the one form
//    of eq. 19 for every joint and puts each finger's sense of spread into the direction of
//    its line L1 (F1 about -Z, F2 about +Z: the mirror), so a positive spread opens F1 and F2
//    away from the palm's -Y side exactly as the manual's D-H table does.
//  * eq. 38 is labelled L'1 but defines the distal axis: it is L'3 = M1 M2 L3 ~M2 ~M1 here, and
//    L'1 = L1 (the spread axis is fixed to the palm).
//  * the paper's angles q4/35, q1/250, q1/750 are encoder counts times degrees: HandState holds
//    radians; drivetrain.h converts counts (with the pi/180 that the paper drops).
//
// Differential kinematics (eq. 40). A point X moved by exp(-t L / 2) has velocity
// dX/dt = X . L; for a unit line (d, m) its Euclidean part is d x x + m. So the fingertip
// Jacobian columns are X'_T . L'_j for the joints it depends on: L'1 (spread, F1/F2 only), L'2
// (proximal), L'3 (distal). Through the drivetrain (drivetrain.h) the motor columns are
//   d x_T / d spread_motor = (X'_T . L'1) / 17.5
//   d x_T / d motor = (X'_T . L'2) / 125 + (X'_T . L'3) / 375   before breakaway,
//                   = (X'_T . L'3) / 93.75                      after it (proximal held),
// which is eq. 40 in radians. Joint limits are not seen by the Jacobians.
//
// Frames and units: every output is in the palm frame W (barrett_hand_model.h), metres.
// Link motors are displacements from the home pose: link_motor[0] = M1 (knuckle),
// link_motor[1] = M1 M2 (proximal link), link_motor[2] = M1 M2 M3 (distal link), so a point
// fixed to link j at home, p, is at link_motor[j](p). FingertipFrame gives the pose M_WT of the
// manual's fingertip frame T (x_T along the distal link, z_T toward the grasp side).
//
// Evaluation (what makes it fast; tests/hand/kinematics_test.cpp checks each step against
// Motor::Rotation, Motor::operator* and the general-multivector sandwich): the seven
// half-angles go through one batched sin/cos (detail/sincos.h); the products of the motors are
// expanded into the home-pose products L1L2, L1L3, L2L3, L1L2L3 that the model keeps, so
// composing is a weighted sum; points move as c' + R (x - c) ~R from the joint centre c that
// the link's last motor fixes. bench/hand times it against 4 x 4 D-H matrices.
//
// Cost: the functions take preallocated outputs, never allocate, and only read the model, so
// any number of threads may share one model.
#pragma once

#include <Eigen/Core>
#include <array>

#include "server/cga/line.h"
#include "server/cga/motor.h"
#include "server/cga/point.h"
#include "server/hand/barrett_hand_model.h"
#include "server/hand/hand_state.h"

namespace graspd::hand {

struct FingerKinematics {
  cga::Point proximal_joint;   // x'1, centre of J2
  cga::Point distal_joint;     // x'2, centre of J3
  cga::Point distal_link_end;  // x'3, A3 along the distal link
  cga::Point fingertip;        // the fingertip frame origin (x'3 moved D3 to the grasp side)
  cga::Line spread_axis;       // L'1 = L1 (the zero bivector for F3)
  cga::Line proximal_axis;     // L'2
  cga::Line distal_axis;       // L'3
  std::array<cga::Motor, 3> link_motor;  // M1, M1 M2, M1 M2 M3
};

struct HandKinematics {
  std::array<FingerKinematics, 3> fingers;
  const FingerKinematics& operator[](Finger f) const { return fingers[Index(f)]; }
  FingerKinematics& operator[](Finger f) { return fingers[Index(f)]; }
};

// Eqs. 32-39 for one finger, and for all three.
void ComputeFingerKinematics(const BarrettHandModel& model, const HandState& state, Finger finger,
                             FingerKinematics& out);
void ComputeHandKinematics(const BarrettHandModel& model, const HandState& state,
                           HandKinematics& out);

// The pose M_WT of the manual's fingertip frame T: link_motor[2] times its home pose.
cga::Motor FingertipFrame(const BarrettHandModel& model, Finger finger,
                          const FingerKinematics& kinematics);

// 3 x (joint dofs) and 3 x (motor dofs), with fixed maximum sizes so that resizing never
// allocates. Column order: F1, F2 joints [spread, proximal, distal], motors [spread motor,
// finger motor]; F3 joints [proximal, distal], motor [finger motor]. Metres per radian.
using JointJacobian = Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::ColMajor, 3, 3>;
using MotorJacobian = Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::ColMajor, 3, 2>;

struct FingertipJacobian {
  JointJacobian joints;
  MotorJacobian motors;
};

// The fingertip Jacobians of eq. 40 from a kinematics result computed for `state`.
void ComputeFingertipJacobian(const BarrettHandModel& model, const HandState& state, Finger finger,
                              const FingerKinematics& kinematics, FingertipJacobian& out);

// All three fingers, plus the 9 x 4 Jacobian of the stacked fingertips (F1, F2, F3) with
// respect to the four motors [spread, F1, F2, F3]: the one the paper's velocity control needs.
struct HandJacobians {
  std::array<FingertipJacobian, 3> fingers;
  Eigen::Matrix<double, 9, 4> motors;
};
void ComputeHandJacobians(const BarrettHandModel& model, const HandState& state,
                          const HandKinematics& kinematics, HandJacobians& out);

// Eq. 40's building block: the Euclidean velocity (m/rad) of the point x turning about the
// unit line L at unit rate, the Euclidean part of X . L: d x x + m.
inline Eigen::Vector3d PointVelocityAboutLine(const cga::Line& line, const cga::Point& x) {
  const Eigen::Vector3d p = x.Euclidean();
  return line.Direction().cross(p) + line.Moment();
}

}  // namespace graspd::hand
