// graspd/plugins/base_plane/base_plane_style.h: grasp style two of the paper (sec. 7.2), plugin
// graspd.style.base_plane: the palm on the object, the fingers wrapped around it.
//
// Style. The plane pi_b divides the object in the middle: through the centre, spanned by the
// principal axis L_p and the second principal axis (the least-squares plane of the object's
// points: its normal n_b is the axis of the largest moment, R_OP.col(2)). Palm sites are surface
// points whose normals lie in pi_b (eq. 48, N ^ pi_b ~ 0, read as |n . n_b| <= plane_tolerance),
// chosen by farthest-point sampling from the one nearest the centre so that they spread over
// the object (4 x max_palm_sites candidates, tried in that order until max_palm_sites gave a
// grasp: farthest points are often edges and tips where the palm has no room). At a site x0 (normal
// n0) three points 25 mm apart (an equilateral triangle on the tangent plane, projected onto the
// surface) must have normals within palm_normal_tolerance of n0: they are the palm contacts. The
// palm's centre goes to their centroid and its normal along the normal of their plane pi_1 = x1 ^
// x2 ^ x3 ^ e_inf (oriented into the object): the hand frame's z axis is -n (the palm presses on
// the object). The hand is then moved out along n until no point of the palm disk is inside the
// object (a convex surface bulges between the three points). The hand's turn about its palm normal
// puts F3's side (+y) along n_b projected on the palm (the fingers wrap the object's thinnest
// direction), and with both_yaws a quarter turn from that too. Each finger then closes along its
// coupled curve (finger_closing.h) at each spread tried, and stops where it first touches: that is
// its contact. Contacts: the 3 palm points (ContactLink::kPalm) + the fingers that touched, all
// with force weight 1. The candidate is reachable when all three fingers touched.
//
// Options (name, unit, default, range):
//   sample_count           1    1000    [64, 50000]  surface samples for the palm sites
//   palm_spacing_m         m    0.025   [0.005, 0.08] side of the palm contact triangle
//   plane_tolerance        1    0.15    [0, 1]       largest |n . n_b| of a palm site (eq. 48)
//   palm_normal_tolerance  rad  0.6     [0, 1.5]     largest angle of a palm contact normal
//                                                    from the site's
//   max_palm_sites         1    8       [1, 100]     palm sites that give a grasp (up to
//                                                    4x as many are tried)
//   spread_count           1    4       [1, 13]      spreads tried, evenly in [0, spread_max_rad]
//   spread_max_rad         rad  1.5708  [0, 3.1416]  largest spread tried (default pi/2)
//   closing_step_rad       rad  0.02    [0.002, 0.2] smallest step of the finger closing
//   both_yaws              bool true                 also try the hand turned by 90 deg
//   plus reach_tolerance_m, collision_tolerance_m, check_collisions, compute_gws_volume,
//   min_pad_alignment (plugins/common/style_support.h). reach_tolerance_m is unused (fingers close
//   until they touch); reach_miss_m is the largest distance by which a finger that closed fully
//   stayed off the object (0 when every finger touched).
//
// Choices where the paper is ambiguous:
//  * pi_b is the least-squares plane (as "linear regression" says) through the centre of mass
//    (the surface centroid for open surfaces).
//  * Which three points "separated by 25 mm": an equilateral triangle of side palm_spacing_m
//    about each site, turned in 30 deg steps, projected onto the surface; the turn whose
//    normals agree best with the site's is kept if all are within palm_normal_tolerance. The
//    default 0.6 rad admits a 30 mm cylinder (a flat palm touches it along a line only; the
//    other points' distance from the palm is palm_gap_m).
//  * The palm's reference plane is the BH8's finger-joint plane z = Dw, its disk radius
//    bodies().palm_radius (the knuckles stand on it).
//  * Force weights: 1 for every contact (the paper gives none for this style); the weighted
//    residuals are reported, not used to rank. epsilon_linf is not computed (6 contacts).
//  * Score (larger is better) = epsilon_l1 + min finger pad alignment (cos between the
//    touching link's inner normal and -n) - 20 palm_gap_m (how far the palm contacts are
//    off the palm after the push-out). Per site the best yaw and spread is kept by the score
//    without epsilon (reachable, collision-free first), and only that one gets the metrics:
//    the hull of six contact cones costs milliseconds, the rest of a closing microseconds.
//  * Reasons: no surface, no normal in pi_b (the Table 1 plane: its only normal is n_b), no
//    site with a flat enough 25 mm triangle, are stated outcomes; reason_if_empty is also set
//    (with flagged candidates) when none is reachable and collision-free (style_support.h).
#pragma once

#include <array>
#include <numbers>

#include "plugins/common/style_support.h"
#include "server/plugin/sdk/grasp_style.h"

namespace graspd::styles {

inline constexpr std::array<plugin::OptionSpec, 14> kBasePlaneOptions = {{
    {"sample_count", OptionType::kInteger, "1", "surface samples for the palm sites", 1000, nullptr,
     64, 50000},
    {"palm_spacing_m", OptionType::kDouble, "m", "side of the palm contact triangle", 0.025,
     nullptr, 0.005, 0.08},
    {"plane_tolerance", OptionType::kDouble, "1", "largest |n . n_b| of a palm site (eq. 48)", 0.15,
     nullptr, 0.0, 1.0},
    {"palm_normal_tolerance", OptionType::kDouble, "rad",
     "largest angle between a palm contact's normal and the site's", 0.6, nullptr, 0.0, 1.5},
    {"max_palm_sites", OptionType::kInteger, "1", "palm sites tried", 8, nullptr, 1, 100},
    {"spread_count", OptionType::kInteger, "1", "spreads tried, evenly from 0 to spread_max_rad", 4,
     nullptr, 1, 13},
    {"spread_max_rad", OptionType::kDouble, "rad", "largest spread tried", std::numbers::pi / 2,
     nullptr, 0.0, std::numbers::pi},
    {"closing_step_rad", OptionType::kDouble, "rad", "smallest step of the finger closing", 0.02,
     nullptr, 0.002, 0.2},
    {"both_yaws", OptionType::kBool, "", "also try the hand turned by 90 deg about the palm normal",
     1.0, nullptr, 0.0, 1.0},
    kReachToleranceOption,
    kCollisionToleranceOption,
    kCheckCollisionsOption,
    kComputeVolumeOption,
    kMinPadAlignmentOption,
}};

class BasePlaneStyle final : public plugin::GraspStyle {
 public:
  plugin::StyleResult Plan(const plugin::StyleRequest& request) const override;
};

}  // namespace graspd::styles
