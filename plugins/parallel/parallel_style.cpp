// graspd/plugins/parallel/parallel_style.cpp: ParallelStyle::Plan and the plugin's entry point.
#include "plugins/parallel/parallel_style.h"

#include "plugins/common/grasp_metrics.h"
#include "plugins/parallel/parallel_search.h"
#include "server/common/strings.h"
#include "server/plugin/sdk/plugin.h"

namespace graspd::styles {
namespace {

// Eq. 50: F3 = 2 F1 = 2 F2.
constexpr std::array<double, 3> kForceWeights = {1.0, 1.0, 2.0};

std::vector<geometry::SurfaceSample> Seeds(const geometry::ObjectModel& object, int cells,
                                           std::uint64_t seed) {
  geometry::SamplingOptions sampling;
  sampling.count = cells * cells;
  sampling.seed = seed;
  // The paper searches over (s, t); meshes have no parameters and take area-uniform samples.
  sampling.method = object.parametric() != nullptr ? geometry::SamplingMethod::kParameterGrid
                                                   : geometry::SamplingMethod::kAreaUniform;
  return object.SampleSurface(sampling);
}

}  // namespace

plugin::StyleResult ParallelStyle::Plan(const plugin::StyleRequest& request) const {
  const geometry::ObjectModel& object = *request.object;
  const plugin::OptionValues& o = request.options;
  const CommonSettings settings = ReadCommonSettings(o);
  if (auto refusal = RefuseTrivialRequest(request, "nothing to squeeze")) return *refusal;
  plugin::StyleResult empty;

  ParallelSearchOptions search;
  search.axis_O = object.principal_axes().R_OP.col(0).normalized();
  search.finger_offset_m = o.Double("finger_offset_m");
  search.axis_tolerance = o.Double("axis_tolerance");
  search.antiparallel_tolerance = o.Double("antiparallel_tolerance");
  search.refine_count = static_cast<int>(o.Integer("refine_count"));
  search.refine_rounds = static_cast<int>(o.Integer("refine_rounds"));
  search.max_width_m = o.Double("max_width_m");
  const std::vector<geometry::SurfaceSample> seeds =
      Seeds(object, static_cast<int>(o.Integer("grid_cells")), request.seed);
  if (IsCancelled(request)) {
    empty.reason_if_empty = "cancelled";
    return empty;
  }
  const ParallelSearchResult found = FindParallelGrasps(object, seeds, search);
  if (found.seeds_tried == 0) {
    empty.reason_if_empty =
        Cat("no surface point has a normal orthogonal to the principal axis L_p within ",
            search.axis_tolerance, " (|n . L_p|) among ", seeds.size(), " samples");
    return empty;
  }
  if (found.grasps.empty()) {
    empty.reason_if_empty =
        Cat("no opposite pair: for none of ", found.seeds_tried,
            " candidate points x3 do both rays through x3 -/+ ", search.finger_offset_m,
            " m along L_p meet the far side with N1 = N2 = -N3 (eq. 51) within ",
            search.antiparallel_tolerance, " and a width up to ", search.max_width_m, " m");
    return empty;
  }

  PlacementOptions placement_options;
  placement_options.reach_tolerance_m = settings.reach_tolerance_m;
  placement_options.fix_spread = true;
  placement_options.spread_rad = 0.0;
  const Eigen::Vector3d centre = EquilibriumCentre(object, false);
  const MetricsContext metrics{request.friction_coefficient, centre, TorqueLength(object),
                               settings.compute_volume};
  std::vector<PendingCandidate> pending;
  for (const ParallelContacts& g : found.grasps) {
    if (IsCancelled(request)) break;
    const std::array<Eigen::Vector3d, 3> p = {g.p1, g.p2, g.p3};
    const std::array<Eigen::Vector3d, 3> n = {g.n1, g.n2, g.n3};
    const HandPlacement placed =
        PlaceHandOverLabellings(*request.hand, p, n, placement_options, kThirdOnF3Labellings, 1, 2);
    if (!placed.valid) continue;
    PendingCandidate c = CandidateFromPlacement(request, settings, placed, p, n, kForceWeights);
    AddGraspMetrics(metrics, placed.pad_alignment, c.candidate);
    c.candidate.score = placed.pad_alignment + MetricValue(c.candidate, "epsilon_l1") -
                        5.0 * (MetricValue(c.candidate, "force_residual") +
                               MetricValue(c.candidate, "moment_residual")) -
                        100.0 * c.candidate.reach_miss_m - g.residual;
    c.candidate.metrics.emplace_back("width_m", g.width_m);
    const std::string how =
        Cat("parallel forces N1 = N2 = -N3 (eq. 51), F3 = 2 F1 = 2 F2 (eq. 50), width ",
            g.width_m * 1e3, " mm");
    c.candidate.note = c.candidate.note.empty() ? how : Cat(how, "; ", c.candidate.note);
    pending.push_back(std::move(c));
  }
  return Finalise(std::move(pending), request.max_candidates,
                  IsCancelled(request) ? "cancelled before any grasp was placed"
                                       : "no opposite pair could be placed (degenerate triangles)");
}

}  // namespace graspd::styles

GRASPD_GRASP_STYLE_PLUGIN(graspd::styles::ParallelStyle, "graspd.style.parallel", "1.0.0",
                          "F1 and F2 side by side against F3, parallel forces (paper sec. 7.3)",
                          graspd::styles::kParallelOptions)
