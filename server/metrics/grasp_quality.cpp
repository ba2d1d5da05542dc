// graspd/server/metrics/grasp_quality.cpp: every metric of a grasp in one call.
#include "server/metrics/grasp_quality.h"

#include <algorithm>

#include "server/metrics/gws_volume.h"

namespace graspd::metrics {

GraspQuality EvaluateGraspQuality(std::span<const Contact> contacts,
                                  const GraspQualityOptions& options,
                                  GraspQualityWorkspace& workspace) {
  WrenchSpace& ws = workspace.wrenches;
  ws.Assign(contacts, options.friction, options.torque);  // validates everything

  GraspQuality q;
  q.torque_length_m = ws.torque_length_m();
  q.residuals = EqualForceResiduals(contacts, options.torque);
  q.grasp_matrix = GraspMatrixSingularValues(contacts, options.torque);
  if (ws.affine_rank() < 6) return q;  // flat wrench space: no closure, epsilon and volume 0

  // With the volume wanted, qhull runs anyway and its facets give eps1 for free; otherwise
  // the cheaper of the two methods (epsilon.h) is used.
  const HullMethod method = options.compute_volume && options.epsilon.method == HullMethod::kAuto
                                ? HullMethod::kQhull
                                : ResolveL1Method(ws, options.epsilon);
  if (method == HullMethod::kFacetEnumeration) {
    EpsilonOptions forced = options.epsilon;
    forced.method = HullMethod::kFacetEnumeration;
    q.epsilon_l1 = EpsilonL1(ws, workspace.hull, forced);
    if (options.compute_volume) q.gws_volume = GraspWrenchSpaceVolume(ws, workspace.hull);
  } else if (!options.compute_volume) {
    q.epsilon_l1 = workspace.hull.ComputeInscribedBall(ws.wrenches()).radius;
  } else {
    const HullSummary hull = workspace.hull.Compute(ws.wrenches(), /*want_volume=*/true);
    if (hull.full_dimensional) {
      q.epsilon_l1 = std::max(0.0, hull.min_offset);
      q.gws_volume = hull.volume;
    }
  }
  q.force_closure = q.epsilon_l1 > kForceClosureMargin;
  if (options.compute_epsilon_linf)
    q.epsilon_linf = EpsilonLInf(ws, workspace.hull, options.epsilon);
  return q;
}

}  // namespace graspd::metrics
