// graspd/plugins/three_point/three_point_style.h: grasp style one of the paper (sec. 7.1),
// plugin graspd.style.three_point: three fingertips in equilibrium.
//
// Style. Three contact points whose normal forces balance: equal forces with normals summing
// to zero (eq. 43) and no net moment (eq. 44), found among the critical points of the surface,
// where the normal passes through the centre (eq. 46), so that no force has a moment; when no
// such symmetric triple exists, two equal forces with normals symmetric about the third
// (eq. 47) and F3 = -2 n1 . n3. The search is in three_point_search.h. Each triple is then
// placed with PlaceHand (the §8 inverse and eq. 58, plugins/common/hand_placement.h), trying
// every contact as F3 for symmetric triples (for eq. 47 the axis contact is F3, the finger
// that opposes the other two), checked for collisions, and scored.
//
// Options (name, unit, default, range):
//   sample_count        1     1500   [64, 50000]  surface samples (area-uniform, seeded)
//   critical_tolerance  1     0.08   [0.001, 0.5] sine of the angle between n and p - c (eq. 46)
//   normal_tolerance    1     0.08   [0.005, 0.5] chord distance of a matched normal
//   min_separation_m    m     0.02   [0, 0.2]     closest two contacts may be
//   max_triples         1     24     [1, 500]     triples given to the hand placement
//   use_paper_centre    bool  false               c = the paper's Cm (eq. 45) instead of the
//                                                 solid's centre of mass
//   allow_relaxed       bool  true                fall back to eq. 47
//   tolerance_widenings 1     2      [0, 5]       retries with both tolerances x2, x3, ...
//                                                 (at most 0.5) when no triple is found
//   plus reach_tolerance_m, collision_tolerance_m, check_collisions, compute_gws_volume,
//   min_pad_alignment (plugins/common/style_support.h).
//
// Choices where the paper is ambiguous:
//  * The centre. The paper's Cm of eq. 45 is a parameter-space mean and moves with the
//    parametrisation; graspd uses the solid's centre of mass for closed objects (the point
//    about which forces through it really have no moment) and the surface centroid for open
//    surfaces; use_paper_centre selects Cm.
//  * "= 0" is met within tolerances (samples are discrete): eq. 46 as a sine of an angle,
//    eqs. 43/47 as a chord distance between unit normals. When nothing is found they are
//    widened (tolerance_widenings) and the candidate's note says so: the strict defaults suit
//    smooth shapes, scanned meshes with noisy normals need looser ones. The order is the
//    paper's: symmetric triples at each tolerance before eq. 47 at the same tolerance.
//  * Which contact is which finger. For eq. 43 all three are alike, so all three choices of
//    F3 (and both sides of the contact plane) are placed and the best kept.
//  * Score (larger is better) = pad_alignment + epsilon_l1 - 5 (force_residual +
//    moment_residual) - 100 reach_miss_m: balanced triples first, then those the fingertip
//    pads face squarely, then the more robust (epsilon, the request's friction).
//  * Reasons. No surface (the particle), all normals parallel (the Table 1 plane), no critical
//    point, or no balanced triple are stated outcomes, not errors.
//  * reason_if_empty is also set, with the best flagged candidates returned, when none is both
//    reachable and collision-free (style_support.h).
#pragma once

#include <array>

#include "plugins/common/style_support.h"
#include "server/plugin/sdk/grasp_style.h"

namespace graspd::styles {

inline constexpr std::array<plugin::OptionSpec, 13> kThreePointOptions = {{
    {"sample_count", OptionType::kInteger, "1", "surface samples", 1500, nullptr, 64, 50000},
    {"critical_tolerance", OptionType::kDouble, "1",
     "sine of the angle between the normal and the line to the centre (eq. 46)", 0.08, nullptr,
     0.001, 0.5},
    {"normal_tolerance", OptionType::kDouble, "1",
     "chord distance between a matched normal and its target (eqs. 43, 47)", 0.08, nullptr, 0.005,
     0.5},
    {"min_separation_m", OptionType::kDouble, "m", "smallest distance between two contacts", 0.02,
     nullptr, 0.0, 0.2},
    {"max_triples", OptionType::kInteger, "1", "triples given to the hand placement", 24, nullptr,
     1, 500},
    {"use_paper_centre", OptionType::kBool, "", "use the paper's Cm (eq. 45) as the centre", 0.0,
     nullptr, 0.0, 1.0},
    {"allow_relaxed", OptionType::kBool, "", "fall back to eq. 47 when no symmetric triple exists",
     1.0, nullptr, 0.0, 1.0},
    {"tolerance_widenings", OptionType::kInteger, "1",
     "retries with both tolerances x2, x3, ... when no triple is found", 2, nullptr, 0, 5},
    kReachToleranceOption,
    kCollisionToleranceOption,
    kCheckCollisionsOption,
    kComputeVolumeOption,
    kMinPadAlignmentOption,
}};

class ThreePointStyle final : public plugin::GraspStyle {
 public:
  plugin::StyleResult Plan(const plugin::StyleRequest& request) const override;
};

}  // namespace graspd::styles
