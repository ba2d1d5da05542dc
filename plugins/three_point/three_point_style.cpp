// graspd/plugins/three_point/three_point_style.cpp: ThreePointStyle::Plan and the plugin's entry
// point.
#include "plugins/three_point/three_point_style.h"

#include <algorithm>
#include <cmath>

#include "plugins/common/grasp_metrics.h"
#include "plugins/three_point/three_point_search.h"
#include "server/common/strings.h"
#include "server/plugin/sdk/plugin.h"

namespace graspd::styles {
namespace {

// Widened tolerances stop here (a sine of 0.5 is 30 deg).
constexpr double kMaxWidenedTolerance = 0.5;

// All sample normals within this angle's cosine of their mean: a flat surface.
constexpr double kFlatCosine = 0.9995;

bool AllNormalsParallel(const std::vector<geometry::SurfaceSample>& samples) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& s : samples)
    mean += s.n_O;
  if (mean.norm() == 0.0) return false;
  mean.normalize();
  for (const auto& s : samples) {
    if (s.n_O.dot(mean) < kFlatCosine) return false;
  }
  return true;
}

double Score(const plugin::GraspCandidate& c, double pad_alignment) {
  return pad_alignment + MetricValue(c, "epsilon_l1") -
         5.0 * (MetricValue(c, "force_residual") + MetricValue(c, "moment_residual")) -
         100.0 * c.reach_miss_m;
}

}  // namespace

plugin::StyleResult ThreePointStyle::Plan(const plugin::StyleRequest& request) const {
  const geometry::ObjectModel& object = *request.object;
  const plugin::OptionValues& o = request.options;
  const CommonSettings settings = ReadCommonSettings(o);
  if (auto refusal =
          RefuseTrivialRequest(request, "there are no normals for fingertips to push along"))
    return *refusal;
  plugin::StyleResult empty;

  geometry::SamplingOptions sampling;
  sampling.count = static_cast<int>(o.Integer("sample_count"));
  sampling.seed = request.seed;
  const std::vector<geometry::SurfaceSample> samples = object.SampleSurface(sampling);
  if (AllNormalsParallel(samples)) {
    empty.reason_if_empty =
        "every surface normal points the same way (a plane): no three normal forces can sum to "
        "zero (eq. 43) or be symmetric about a third (eq. 47)";
    return empty;
  }

  const Eigen::Vector3d centre = EquilibriumCentre(object, o.Bool("use_paper_centre"));
  ThreePointSearchOptions search;
  search.critical_tolerance = o.Double("critical_tolerance");
  search.normal_tolerance = o.Double("normal_tolerance");
  search.min_separation_m = o.Double("min_separation_m");
  search.max_triples = static_cast<int>(o.Integer("max_triples"));
  search.allow_relaxed = o.Bool("allow_relaxed");
  search.torque_length_m = TorqueLength(object);
  // Widen eq. 46's and eqs. 43/47's tolerances step by step until triples appear: the strict
  // ones suit smooth surfaces, meshes and irregular shapes need looser ones.
  const int widenings = static_cast<int>(o.Integer("tolerance_widenings"));
  const double critical0 = search.critical_tolerance, normal0 = search.normal_tolerance;
  ThreePointSearchResult found;
  double widening = 1.0;
  for (int w = 0; w <= widenings; ++w) {
    widening = 1.0 + w;
    search.critical_tolerance = std::min(kMaxWidenedTolerance, widening * critical0);
    search.normal_tolerance = std::min(kMaxWidenedTolerance, widening * normal0);
    found = FindEquilibriumTriples(samples, centre, search);
    if (!found.triples.empty() || IsCancelled(request)) break;
  }
  if (found.critical.size() < 3) {
    empty.reason_if_empty =
        Cat("only ", found.critical.size(), " of ", samples.size(),
            " surface samples are critical points (normal within sine ", search.critical_tolerance,
            " of the line to the centre, eq. 46): three are needed");
    return empty;
  }
  if (found.triples.empty()) {
    empty.reason_if_empty =
        Cat("no three of the ", found.critical.size(),
            " critical points (eq. 46) have normals that sum to zero (eq. 43)",
            search.allow_relaxed ? " or are symmetric about a third (eq. 47)" : "", " within ",
            search.normal_tolerance, ", at least ", search.min_separation_m,
            " m apart and within the hand's span");
    return empty;
  }

  PlacementOptions placement_options;
  placement_options.reach_tolerance_m = settings.reach_tolerance_m;
  MetricsContext metrics{request.friction_coefficient, centre, TorqueLength(object),
                         settings.compute_volume};
  std::vector<PendingCandidate> pending;
  int good = 0;
  for (const Triple& triple : found.triples) {
    // Triples come best-balanced first: once max_candidates good grasps exist, the rest would
    // only trade balance for pad alignment.
    if (IsCancelled(request) || good >= request.max_candidates) break;
    std::array<Eigen::Vector3d, 3> p, n;
    for (int k = 0; k < 3; ++k) {
      p[k] = found.critical[triple.sample[k]].p_OS;
      n[k] = found.critical[triple.sample[k]].n_O;
    }
    // Symmetric triples: any contact may be F3. Eq. 47: the axis (index 2) is F3.
    const HandPlacement best =
        triple.kind == TripleKind::kSymmetric
            ? PlaceHandOverLabellings(*request.hand, p, n, placement_options, kAllLabellings)
            : PlaceHandOverLabellings(*request.hand, p, n, placement_options, kThirdOnF3Labellings);
    if (!best.valid) continue;
    PendingCandidate c = CandidateFromPlacement(request, settings, best, p, n, triple.force_weight);
    AddGraspMetrics(metrics, best.pad_alignment, c.candidate);
    c.candidate.score = Score(c.candidate, best.pad_alignment);
    const std::string how = triple.kind == TripleKind::kSymmetric
                                ? "three critical points with normals summing to zero (eqs. 43, 46)"
                                : Cat("two equal forces symmetric about the third (eq. 47), F3 = ",
                                      triple.force_weight[2]);
    c.candidate.note = c.candidate.note.empty() ? how : Cat(how, "; ", c.candidate.note);
    good += c.good() ? 1 : 0;
    pending.push_back(std::move(c));
  }
  return Finalise(std::move(pending), request.max_candidates,
                  IsCancelled(request)
                      ? "cancelled before any triple was placed"
                      : "no balanced triple could be placed (degenerate triangles)");
}

}  // namespace graspd::styles

GRASPD_GRASP_STYLE_PLUGIN(graspd::styles::ThreePointStyle, "graspd.style.three_point", "1.0.0",
                          "three fingertips in equilibrium at critical points (paper sec. 7.1)",
                          graspd::styles::kThreePointOptions)
