// graspd/plugins/common/grasp_metrics.h: the analytic metrics every style attaches to its
// candidates (server/metrics), under one set of names.
//
// What. EvaluateGraspQuality on the candidate's contacts, with the inward normals the metrics
// take (-outward_normal_O), the request's friction coefficient and torques about the object's
// centre scaled by its bounding-sphere radius (so scores of one object compare); plus the
// paper's residuals with the style's own force weights (eq. 43 and eq. 44, or eq. 50's
// F3 = 2 F1 = 2 F2), which the equal-force residuals of GraspQuality do not know about.
// Names and units (candidate.metrics):
//   force_closure     1 or 0                epsilon_l1, epsilon_linf  normal-force units
//   gws_volume        (normal force)^6, only when asked (a qhull run per candidate)
//   grasp_matrix_sigma_min, grasp_matrix_isotropy   dimensionless (torques / rho)
//   force_residual    |sum F_i n_i| / sum F_i, in [0, 1], with the style's weights
//   moment_residual   |sum (p_i - c) x F_i n_i| / (rho sum F_i)
//   reach_miss_m      m;  pad_alignment  cos, in [-1, 1] (hand_placement.h)
//   friction_cone_edges  edges of the linearised cones used (8; 6 beyond three contacts)
// epsilon_linf is computed for up to three contacts only: beyond that its exact enumeration
// grows quickly and the palm contacts of style two add little to it. Beyond three contacts the
// cones have kManyContactConeEdges edges instead of 8: style two's six contacts with 8 edges
// make a 48-point 6-D hull that took ~12 ms per grasp (nearly coplanar palm contacts), 6
// edges ~1.5 ms, and epsilon moved by about 1 %.
//
// Thread-safety: one workspace per call.
#pragma once

#include <Eigen/Core>

#include "server/metrics/grasp_quality.h"
#include "server/plugin/sdk/grasp_style.h"

namespace graspd::styles {

inline constexpr int kManyContactConeEdges = 6;

struct MetricsContext {
  double friction_coefficient = 0.5;
  Eigen::Vector3d centre_O = Eigen::Vector3d::Zero();  // torques and eq. 44 about this point
  double torque_length_m = 1.0;                        // rho
  bool compute_volume = false;
};

// Appends the metrics above to candidate.metrics (reach_miss_m from candidate.reach_miss_m).
// Returns the quality. A metric failure (e.g. qhull) is not fatal: it is written into
// candidate.note and the quality is left at its zero defaults.
metrics::GraspQuality AddGraspMetrics(const MetricsContext& context, double pad_alignment,
                                      plugin::GraspCandidate& candidate);

// The metric `name` of a candidate, or `fallback` when it has none.
double MetricValue(const plugin::GraspCandidate& candidate, std::string_view name,
                   double fallback = 0.0);

}  // namespace graspd::styles
