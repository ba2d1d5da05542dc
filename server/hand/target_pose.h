// graspd/server/hand/target_pose.h: joint angles that put the fingertips on contact points
// (paper sec. 8, eqs. 52-57).
//
// Reachable set. Before breakaway each finger has the coupled motion distal = proximal / 3,
// so its fingertip moves on a planar curve c(t) in the finger plane (the plane that contains the
// spread axis and the finger), with t = Theta_k2 in [0, 140 deg]:
//   r(t) = A1 + A2 cos(t + Phi2) + A3 cos(a) - D3 sin(a)    radial, from the spread axis
//   h(t) =      A2 sin(t + Phi2) + A3 sin(a) + D3 cos(a)    height above z = Dw
//   a = (4/3) t + Phi2 + Phi3                              (eq. 57 in radians, plus D3)
// The spread turns that plane about the spread axis (F1, F2; the surface of revolution of the
// curve, for spread in [0, pi]); F3's plane is fixed (x = 0), so its reachable set is the curve.
//
// Exact inverse (SolveFingerTarget). For a contact p in W: the spread comes from atan2 of p's
// direction about the spread axis (the plane through p, or the opposite one when the finger
// has to curl back over its axis; both are tried and the nearer kept), clamped to the spread
// limits; then the proximal angle minimises |c(t) - p| in that plane: a 1-D root find of
// (c - p) . c' = 0. For a target on the curve the distance to J2 gives the root in closed form
// (|tip - J2| depends on the distal angle alone) and Newton polishes it; otherwise the roots
// are bracketed on a grid and finished by safeguarded Newton. The result is the
// nearest reachable fingertip position, and `miss_m` is its distance to p: zero (to rounding)
// for reachable contacts, the distance by which the finger misses otherwise. `reachable` says
// miss_m <= TargetOptions::reach_tolerance_m. F1 and F2 share one spread; SolveHandTarget
// finds the common spread (the one that minimises the sum of squared misses when the two
// fingers disagree).
//
// The paper's alternative (SolvePaperTarget, eqs. 52-57) works from the contacts and the
// object's centre Cm alone, assuming the contacts lie in one plane parallel to the palm and
// that every finger's line of action passes through Cm (grasp style one, eq. 46):
//   cos(beta) = (p1 - Cm) . (Cm - p3) / (|p1 - Cm| |Cm - p3|)                     eq. 52
//   reach_1,2 = |p_1,2 - Cm| - Aw / sin(beta),  reach_3 = |p3 - Cm| + Aw cot(beta)  eqs. 53-55
//   r(t) = reach_k, solved for t (the first root from the open hand)              eqs. 56-57
// Fixes against the paper: (1) eqs. 53-55 subtract A1 although the x'3 . e2 of eqs. 56-57
// already contains it (A1 would count twice), so the reach here is measured from the spread
// axis, as eq. 57 is; (2) eq. 55's h is not defined in the paper: with Cm on F1's line of
// action, Cm lies Aw cot(beta) from the palm axis along F3, which is h; (3) eq. 57 is in
// degrees (q/125, 4q/375 for encoder counts q): here t is the proximal angle in radians and
// 4/375 q becomes (4/3) t; (4) eq. 57 is written for the link end x3; graspd's contact point
// is the fingertip, so the D3 term is added (zero in the paper's preset). Eq. 53 divides by
// sin(beta): at |sin(beta)| < sin(paper_singular_spread_rad) the finger lines of F1 and F2
// are parallel to F3's and never meet the palm axis, Cm no longer fixes where the palm is,
// and graspd centres the palm under Cm (h = 0) and measures each reach along the finger
// direction; `singular_spread` reports it. The paper's answer ignores the height of the
// contacts: only the hand pose of eq. 58 (alignment.h) places the fingertips.
//
// Units: metres, radians; points in the palm frame W (barrett_hand_model.h) except for the
// paper's alternative, which takes points in any one frame. Nothing allocates.
#pragma once

#include <Eigen/Core>
#include <array>

#include "server/hand/barrett_hand_model.h"
#include "server/hand/hand_state.h"

namespace graspd::hand {

struct TargetOptions {
  // A target counts as reachable when the nearest reachable fingertip position is no farther.
  double reach_tolerance_m = 1e-6;
  // Grid over the proximal range that brackets the roots before Newton finishes them (for
  // targets off the reachable set; a reachable target is found from its distance to J2 and
  // Newton alone). 64 intervals of 2.2 deg: tests/hand compare the result with a brute-force
  // search of the reachable set.
  int grid_intervals = 64;
  // Below this spread from 0 or pi the paper's eqs. 53-55 are replaced (see the header).
  double paper_singular_spread_rad = 1e-3;
};

struct FingerTarget {
  double spread = 0.0;       // Theta_k1 (F1, F2; 0 for F3, which has no spread)
  double proximal = 0.0;     // Theta_k2
  double distal = 0.0;       // Theta_k3 = proximal / 3 (coupled)
  double motor_angle = 0.0;  // the finger motor's angle for these joints, rad
  bool reachable = false;
  double miss_m = 0.0;                                    // |fingertip_W - target|
  Eigen::Vector3d fingertip_W = Eigen::Vector3d::Zero();  // the nearest reachable position
};

// The exact inverse for one finger (spread free for F1 and F2).
// @throws std::invalid_argument if the target is not finite or grid_intervals < 2.
void SolveFingerTarget(const BarrettHandModel& model, Finger finger,
                       const Eigen::Vector3d& target_W, const TargetOptions& options,
                       FingerTarget& out);
// The same with the spread given (clamped to its limits); F3 ignores it.
void SolveFingerTargetAtSpread(const BarrettHandModel& model, Finger finger,
                               const Eigen::Vector3d& target_W, double spread,
                               const TargetOptions& options, FingerTarget& out);

struct HandTarget {
  HandState state;  // coupled, one spread for F1 and F2
  std::array<FingerTarget, 3> fingers;
  bool reachable = false;   // every finger within reach_tolerance_m
  double max_miss_m = 0.0;  // the largest of the three misses
};

// Contacts of F1, F2, F3 in W. @throws as SolveFingerTarget.
void SolveHandTarget(const BarrettHandModel& model,
                     const std::array<Eigen::Vector3d, 3>& contacts_W, const TargetOptions& options,
                     HandTarget& out);

struct PaperTarget {
  double spread = 0.0;              // beta of eq. 52
  bool singular_spread = false;     // the fallback for beta near 0 or pi was used
  std::array<double, 3> reach_m{};  // the required radial reach of each finger (eqs. 53-55)
  std::array<double, 3> proximal{}, distal{}, motor_angle{};
  std::array<bool, 3> reachable{};
  std::array<double, 3> miss_m{};  // |r(t) - reach_k| at the chosen t
  HandState state;                 // coupled, with the spread beta
};

// Eqs. 52-57 for contacts p1, p2, p3 (of F1, F2, F3) and the object's centre Cm, all in one
// frame. @throws std::invalid_argument if an input is not finite or a contact coincides with Cm.
void SolvePaperTarget(const BarrettHandModel& model, const std::array<Eigen::Vector3d, 3>& contacts,
                      const Eigen::Vector3d& centre_of_mass, const TargetOptions& options,
                      PaperTarget& out);

}  // namespace graspd::hand
