// graspd/plugins/parallel/parallel_style.h: grasp style three of the paper (sec. 7.3), plugin
// graspd.style.parallel: F1 and F2 side by side against F3, all forces parallel.
//
// Style. N1 = N2 = -N3 (eq. 51), F3 = 2 F1 = 2 F2 (eq. 50), the forces orthogonal to the
// principal axis L_p and in the plane pi_b that holds L_p and N3; the lines of action through
// x1 and x2 are 50 mm apart and x3's lies 25 mm from each, which is the BH8 at spread 0 (F1 and
// F2 2 Aw apart, F3 midway opposite). The search (parallel_search.h) runs over x3 and casts
// rays from the far side through x3 -/+ 25 mm along L_p to find x1 and x2, coarse to fine. Each
// grasp is placed with PlaceHand at a fixed spread of 0 (plugins/common/hand_placement.h),
// both sides of the contact plane tried, then checked for collisions and scored.
//
// Options (name, unit, default, range):
//   grid_cells              1    40     [4, 200]     (s, t) grid per direction (parametric);
//                                                     meshes take grid_cells^2 samples
//   finger_offset_m         m    0.025  [0.005, 0.1] x1, x2 from x3's line along L_p (Aw)
//   axis_tolerance          1    0.15   [0, 1]       largest |n3 . L_p|
//   antiparallel_tolerance  1    0.15   [0.001, 1]   largest |n1 + n3|, |n2 + n3|
//   refine_count            1    6      [1, 50]      coarse grasps refined
//   refine_rounds           1    3      [0, 10]      refinement rounds (pattern halves each)
//   max_width_m             m    0.25   [0.01, 0.3]  largest object width between the fingers
//   plus reach_tolerance_m, collision_tolerance_m, check_collisions, compute_gws_volume,
//   min_pad_alignment (plugins/common/style_support.h).
//
// Choices where the paper is ambiguous:
//  * L_p is principal_axes().R_OP.col(0), the long axis (object_model.h). For objects with no
//    distinct long axis (a sphere) it is whichever axis the eigen-solver returns: every
//    direction is equivalent there.
//  * Eq. 49 as printed (N3 F3 = N1 F1 + N2 F2) contradicts eqs. 50-51; it is read as the force
//    balance F1 N1 + F2 N2 + F3 N3 = 0 (equilibrium_residuals.h).
//  * "Exhaustive over (s_i, t_i)": only x3 is searched; x1 and x2 follow from it by the ray
//    casts, which is exact for the 50/25 mm geometry and turns a 6-D search into a 2-D one.
//  * The 25 mm offset is measured along L_p made orthogonal to n3 (so the three lines of
//    action stay parallel to n3 even where n3 . L_p is not exactly 0).
//  * Score (larger is better) = pad_alignment + epsilon_l1 - 5 (force_residual +
//    moment_residual) - 100 reach_miss_m - search residual.
//  * Reasons: no surface, no point with a normal orthogonal to L_p, or no opposite pair are
//    stated outcomes; reason_if_empty is also set (with flagged candidates) when none is
//    reachable and collision-free (style_support.h).
#pragma once

#include <array>

#include "plugins/common/style_support.h"
#include "server/plugin/sdk/grasp_style.h"

namespace graspd::styles {

inline constexpr std::array<plugin::OptionSpec, 12> kParallelOptions = {{
    {"grid_cells", OptionType::kInteger, "1", "(s, t) grid cells per direction for x3", 40, nullptr,
     4, 200},
    {"finger_offset_m", OptionType::kDouble, "m",
     "distance of the F1 and F2 lines from F3's along L_p", 0.025, nullptr, 0.005, 0.1},
    {"axis_tolerance", OptionType::kDouble, "1", "largest |n3 . L_p|", 0.15, nullptr, 0.0, 1.0},
    {"antiparallel_tolerance", OptionType::kDouble, "1", "largest |n1 + n3| and |n2 + n3|", 0.15,
     nullptr, 0.001, 1.0},
    {"refine_count", OptionType::kInteger, "1", "coarse grasps refined", 6, nullptr, 1, 50},
    {"refine_rounds", OptionType::kInteger, "1", "refinement rounds", 3, nullptr, 0, 10},
    {"max_width_m", OptionType::kDouble, "m", "largest width between the fingers", 0.25, nullptr,
     0.01, 0.3},
    kReachToleranceOption,
    kCollisionToleranceOption,
    kCheckCollisionsOption,
    kComputeVolumeOption,
    kMinPadAlignmentOption,
}};

class ParallelStyle final : public plugin::GraspStyle {
 public:
  plugin::StyleResult Plan(const plugin::StyleRequest& request) const override;
};

}  // namespace graspd::styles
