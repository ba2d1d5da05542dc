// graspd/plugins/common/style_support.cpp: the shared pieces of the grasp styles.
#include "plugins/common/style_support.h"

#include <algorithm>
#include <limits>

#include "server/common/strings.h"

namespace graspd::styles {

CommonSettings ReadCommonSettings(const plugin::OptionValues& options) {
  CommonSettings s;
  s.reach_tolerance_m = options.Double(kReachToleranceOption.name);
  s.collision_tolerance_m = options.Double(kCollisionToleranceOption.name);
  s.check_collisions = options.Bool(kCheckCollisionsOption.name);
  s.compute_volume = options.Bool(kComputeVolumeOption.name);
  s.min_pad_alignment = options.Double(kMinPadAlignmentOption.name);
  return s;
}

bool IsCancelled(const plugin::StyleRequest& request) {
  return request.cancelled != nullptr && request.cancelled->load(std::memory_order_relaxed);
}

Eigen::Vector3d EquilibriumCentre(const geometry::ObjectModel& object, bool use_paper_centre) {
  if (use_paper_centre) return object.paper_centre();
  return object.is_closed() ? object.centre_of_mass() : object.reference_centre();
}

double TorqueLength(const geometry::ObjectModel& object) {
  return std::max(1e-3, object.bounding_sphere().radius_m);
}

plugin::JointTargets ToJointTargets(const hand::HandState& state) {
  plugin::JointTargets j;
  j.spread_rad = state.spread;
  j.proximal_rad = state.proximal;
  j.distal_rad = state.distal;
  return j;
}

void ApplyPadCheck(const CommonSettings& settings, double pad_alignment,
                   PendingCandidate& pending) {
  if (pad_alignment >= settings.min_pad_alignment) return;
  pending.pads_away = true;
  std::string& note = pending.candidate.note;
  note += Cat(note.empty() ? "" : "; ", "a pad faces away from the surface (cos ", pad_alignment,
              " < ", settings.min_pad_alignment, ")");
}

void ApplyCollisionCheck(const plugin::StyleRequest& request, const CommonSettings& settings,
                         const hand::HandState& state, const Eigen::Isometry3d& X_OH,
                         bool check_palm, PendingCandidate& pending) {
  if (!settings.check_collisions) return;
  HandCollisionOptions options;
  options.tolerance_m = settings.collision_tolerance_m;
  options.check_palm = check_palm;
  const HandCollision hit =
      CheckHandCollision(*request.object, *request.hand, state, X_OH, options);
  if (!hit.colliding) return;
  pending.colliding = true;
  std::string& note = pending.candidate.note;
  note += Cat(note.empty() ? "" : "; ", "collides: ", hit.where, " ", -hit.deepest_m * 1e3,
              " mm inside the object");
}

PendingCandidate CandidateFromPlacement(const plugin::StyleRequest& request,
                                        const CommonSettings& settings,
                                        const HandPlacement& placement,
                                        const std::array<Eigen::Vector3d, 3>& p_O,
                                        const std::array<Eigen::Vector3d, 3>& n_O,
                                        const std::array<double, 3>& force_weights) {
  PendingCandidate pending;
  plugin::GraspCandidate& c = pending.candidate;
  constexpr plugin::ContactLink kLinks[3] = {
      plugin::ContactLink::kFinger1, plugin::ContactLink::kFinger2, plugin::ContactLink::kFinger3};
  for (int k = 0; k < 3; ++k) {
    const int i = placement.finger_contact[k];
    c.contacts.push_back({kLinks[k], p_O[i], n_O[i].normalized(), force_weights[i]});
  }
  c.M_OH = placement.M_OH;
  c.joints = ToJointTargets(placement.state);
  c.reachable = placement.reachable;
  c.reach_miss_m = placement.max_miss_m;
  if (!placement.reachable) {
    c.note =
        Cat("unreachable: a fingertip misses its contact by ", placement.max_miss_m * 1e3, " mm");
  }
  ApplyCollisionCheck(request, settings, placement.state, placement.X_OH, true, pending);
  ApplyPadCheck(settings, placement.pad_alignment, pending);
  return pending;
}

plugin::StyleResult Finalise(std::vector<PendingCandidate> pending, int max_candidates,
                             std::string why_none) {
  plugin::StyleResult result;
  if (pending.empty()) {
    result.reason_if_empty = std::move(why_none);
    return result;
  }
  std::stable_sort(pending.begin(), pending.end(),
                   [](const PendingCandidate& a, const PendingCandidate& b) {
                     if (a.good() != b.good()) return a.good();
                     return a.candidate.score > b.candidate.score;
                   });
  const bool any_good = pending.front().good();
  int unreachable = 0, colliding = 0, pads_away = 0;
  double best_miss = std::numeric_limits<double>::infinity();
  for (const PendingCandidate& p : pending) {
    unreachable += p.candidate.reachable ? 0 : 1;
    colliding += p.colliding ? 1 : 0;
    pads_away += p.pads_away ? 1 : 0;
    best_miss = std::min(best_miss, p.candidate.reach_miss_m);
  }
  for (PendingCandidate& p : pending) {
    if (static_cast<int>(result.candidates.size()) >= max_candidates) break;
    if (any_good && !p.good()) break;  // flagged ones only when nothing good exists
    result.candidates.push_back(std::move(p.candidate));
  }
  if (!any_good) {
    result.reason_if_empty =
        Cat("no reachable, collision-free grasp touching with the pads among ", pending.size(),
            " candidates (", unreachable, " unreachable, the nearest missing by ", best_miss * 1e3,
            " mm; ", colliding, " with the hand inside the object, ", pads_away,
            " touching with the back or side of a pad); the best flagged ones are returned");
  }
  return result;
}

std::optional<plugin::StyleResult> RefuseTrivialRequest(const plugin::StyleRequest& request,
                                                        std::string_view no_surface_consequence) {
  plugin::StyleResult empty;
  if (request.max_candidates <= 0) {
    empty.reason_if_empty = "max_candidates is 0";
    return empty;
  }
  if (request.object->surface_area_m2() <= 0.0) {
    empty.reason_if_empty = Cat("the object has no surface (a point, like the paper's particle): ",
                                no_surface_consequence);
    return empty;
  }
  return std::nullopt;
}

}  // namespace graspd::styles
