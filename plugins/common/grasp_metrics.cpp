// graspd/plugins/common/grasp_metrics.cpp: AddGraspMetrics.
#include "plugins/common/grasp_metrics.h"

#include <stdexcept>
#include <vector>

#include "server/common/strings.h"

namespace graspd::styles {

metrics::GraspQuality AddGraspMetrics(const MetricsContext& context, double pad_alignment,
                                      plugin::GraspCandidate& candidate) {
  std::vector<metrics::Contact> contacts;
  std::vector<double> weights;
  for (const plugin::PlannedContact& c : candidate.contacts) {
    contacts.push_back({c.p_O, -c.outward_normal_O.normalized()});
    weights.push_back(c.force_weight);
  }
  metrics::GraspQualityOptions options;
  options.friction.mu = context.friction_coefficient;
  // Style two's six contacts with 8-edge cones give a 6-D hull of 48 points that costs tens of
  // milliseconds when the palm contacts are nearly coplanar; 6 edges cost a tenth of that and
  // move epsilon by about 1 % (an inscribed cone: slightly more conservative).
  options.friction.edges = contacts.size() > 3 ? kManyContactConeEdges : metrics::kDefaultConeEdges;
  options.torque.p_OR = context.centre_O;
  options.torque.length_m = context.torque_length_m;
  options.compute_volume = context.compute_volume;
  options.compute_epsilon_linf = contacts.size() <= 3;

  metrics::GraspQuality quality;
  metrics::EquilibriumResiduals weighted;
  try {
    metrics::GraspQualityWorkspace workspace;
    quality = metrics::EvaluateGraspQuality(contacts, options, workspace);
    weighted = metrics::WeightedForceResiduals(contacts, weights, options.torque);
  } catch (const std::exception& e) {
    candidate.note += Cat(candidate.note.empty() ? "" : "; ", "metrics failed: ", e.what());
    quality = {};
  }
  auto& m = candidate.metrics;
  m.emplace_back("force_closure", quality.force_closure ? 1.0 : 0.0);
  m.emplace_back("epsilon_l1", quality.epsilon_l1);
  if (options.compute_epsilon_linf) m.emplace_back("epsilon_linf", quality.epsilon_linf);
  if (options.compute_volume) m.emplace_back("gws_volume", quality.gws_volume);
  m.emplace_back("grasp_matrix_sigma_min", quality.grasp_matrix.sigma_min);
  m.emplace_back("grasp_matrix_isotropy", quality.grasp_matrix.isotropy);
  m.emplace_back("force_residual", weighted.force);
  m.emplace_back("moment_residual", weighted.moment);
  m.emplace_back("reach_miss_m", candidate.reach_miss_m);
  m.emplace_back("friction_cone_edges", options.friction.edges);
  m.emplace_back("pad_alignment", pad_alignment);
  return quality;
}

double MetricValue(const plugin::GraspCandidate& candidate, std::string_view name,
                   double fallback) {
  for (const auto& [key, value] : candidate.metrics) {
    if (key == name) return value;
  }
  return fallback;
}

}  // namespace graspd::styles
