// graspd/plugins/common/style_support.h: what the three grasp styles share around their
// searches: the options every style declares, the centre that equilibrium refers to, the
// contacts and pose of a placed hand as a candidate, and the final ranking.
//
// Shared options (each style's header lists them too):
//   reach_tolerance_m      m    0.002  [0, 0.05]  largest fingertip miss of a reachable grasp
//   collision_tolerance_m  m    0.002  [0, 0.05]  depth a palm or link point may have inside
//   check_collisions       bool true              test the hand against the object
//   compute_gws_volume     bool false             add gws_volume (a qhull run per candidate)
//   min_pad_alignment      1    0.0    [-1, 1]    smallest pad cos of a good grasp (0: every
//                                                  touching pad faces the surface within 90 deg)
//
// Ranking and reasons. Finalise() puts the good candidates first (reachable, collision-free,
// touching with their pads: pad_alignment >= min_pad_alignment), each group by descending
// score, and keeps max_candidates. Flagged candidates (reachable = false, or a note saying where
// the hand collides or which pad faces away) are returned only when no good one exists, and then
// reason_if_empty says why none is good: a caller that only wants usable grasps reads "a
// reachable candidate or a reason" from every result. This is graspd's reading of issue 4's
// "dropped or flagged". (A fingertip that reaches its point with the back or side of its pad
// is no grasp, so it is flagged like a miss.)
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "plugins/common/hand_collision.h"
#include "plugins/common/hand_placement.h"
#include "server/geometry/object_model.h"
#include "server/plugin/sdk/grasp_style.h"
#include "server/plugin/sdk/options.h"

namespace graspd::styles {

using plugin::OptionSpec;
using plugin::OptionType;

inline constexpr OptionSpec kReachToleranceOption{"reach_tolerance_m",
                                                  OptionType::kDouble,
                                                  "m",
                                                  "largest fingertip miss of a reachable candidate",
                                                  0.002,
                                                  nullptr,
                                                  0.0,
                                                  0.05};
inline constexpr OptionSpec kCollisionToleranceOption{
    "collision_tolerance_m",
    OptionType::kDouble,
    "m",
    "depth a palm or link point may have inside the object",
    0.002,
    nullptr,
    0.0,
    0.05};
inline constexpr OptionSpec kCheckCollisionsOption{
    "check_collisions",
    OptionType::kBool,
    "",
    "flag candidates whose palm or links enter the object",
    1.0,
    nullptr,
    0.0,
    1.0};
inline constexpr OptionSpec kMinPadAlignmentOption{
    "min_pad_alignment",
    OptionType::kDouble,
    "1",
    "smallest cos between a touching pad's normal and the push direction of a good grasp",
    0.0,
    nullptr,
    -1.0,
    1.0};
inline constexpr OptionSpec kComputeVolumeOption{"compute_gws_volume",
                                                 OptionType::kBool,
                                                 "",
                                                 "add the grasp wrench space volume metric",
                                                 0.0,
                                                 nullptr,
                                                 0.0,
                                                 1.0};

struct CommonSettings {
  double reach_tolerance_m = 0.002;
  double collision_tolerance_m = 0.002;
  bool check_collisions = true;
  bool compute_volume = false;
  double min_pad_alignment = 0.0;
};
CommonSettings ReadCommonSettings(const plugin::OptionValues& options);

bool IsCancelled(const plugin::StyleRequest& request);

// The point eq. 44/46 and the metrics take moments about: the paper's Cm (paper_centre())
// when asked, else centre_of_mass() for closed objects and reference_centre() (the surface
// centroid) for open ones (object_model.h says which to use for what).
Eigen::Vector3d EquilibriumCentre(const geometry::ObjectModel& object, bool use_paper_centre);

// The torque length of the metrics: the bounding sphere's radius, at least 1 mm.
double TorqueLength(const geometry::ObjectModel& object);

// A candidate with the flag Finalise() sorts by.
struct PendingCandidate {
  plugin::GraspCandidate candidate;
  bool colliding = false;
  bool pads_away = false;  // pad_alignment below min_pad_alignment
  bool good() const { return candidate.reachable && !colliding && !pads_away; }
};

// A three-fingertip candidate from a placement: contacts (in finger order F1, F2, F3, with
// their weights), M_OH, joints, reach, and the collision check when enabled.
PendingCandidate CandidateFromPlacement(const plugin::StyleRequest& request,
                                        const CommonSettings& settings,
                                        const HandPlacement& placement,
                                        const std::array<Eigen::Vector3d, 3>& p_O,
                                        const std::array<Eigen::Vector3d, 3>& n_O,
                                        const std::array<double, 3>& force_weights);

// Joints of a hand state as the SDK's JointTargets.
plugin::JointTargets ToJointTargets(const hand::HandState& state);

// Flags `pending` when its pad alignment is below settings.min_pad_alignment (with a note).
void ApplyPadCheck(const CommonSettings& settings, double pad_alignment, PendingCandidate& pending);

// Flags `pending` as colliding (with a note) when the hand at state/X_OH enters the object.
void ApplyCollisionCheck(const plugin::StyleRequest& request, const CommonSettings& settings,
                         const hand::HandState& state, const Eigen::Isometry3d& X_OH,
                         bool check_palm, PendingCandidate& pending);

// Ranks as the header says. `why_none` is the reason when `pending` is empty.
plugin::StyleResult Finalise(std::vector<PendingCandidate> pending, int max_candidates,
                             std::string why_none);

// The answer to a request no style can work on: max_candidates 0, or an object without a
// surface (the paper's particle). `no_surface_consequence` ends the sentence for the style
// ("nothing to squeeze"). nullopt when the style should plan.
std::optional<plugin::StyleResult> RefuseTrivialRequest(const plugin::StyleRequest& request,
                                                        std::string_view no_surface_consequence);

}  // namespace graspd::styles
