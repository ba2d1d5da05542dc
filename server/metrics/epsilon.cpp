// graspd/server/metrics/epsilon.cpp: Ferrari-Canny epsilon and force closure.
#include "server/metrics/epsilon.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "server/common/check.h"
#include "server/metrics/detail/facet_enumeration.h"

namespace graspd::metrics {
namespace {

// epsilon from the minimum of the support function over the candidate normals.
double FromSupportMinimum(double min_support) {
  return std::isfinite(min_support) ? std::max(0.0, min_support) : 0.0;
}

bool UseEnumerationForUnion(const WrenchSpace& ws, const EpsilonOptions& options) {
  return ResolveL1Method(ws, options) == HullMethod::kFacetEnumeration;
}

// The explicit Minkowski sum of the pyramids conv({0} U {w_ij}): every choice of one point
// (or 0) per contact.
Eigen::Matrix<double, 6, Eigen::Dynamic> MinkowskiSumPoints(const WrenchSpace& ws) {
  double count = 1.0;
  for (int i = 0; i < ws.num_contacts(); ++i)
    count *= ws.points_of(i) + 1;
  GRASPD_CHECK_ARG(count <= kMaxMinkowskiPoints,
                   "EpsilonLInf: the explicit Minkowski sum would have " +
                       std::to_string(static_cast<long long>(count)) +
                       " points, above the limit of 20000; use HullMethod::kAuto");
  Eigen::Matrix<double, 6, Eigen::Dynamic> sum(6, 1);
  sum.setZero();
  for (int i = 0; i < ws.num_contacts(); ++i) {
    const int m = ws.points_of(i);
    Eigen::Matrix<double, 6, Eigen::Dynamic> next(6, sum.cols() * (m + 1));
    for (Eigen::Index s = 0; s < sum.cols(); ++s) {
      next.col(s * (m + 1)) = sum.col(s);
      for (int j = 0; j < m; ++j) {
        next.col(s * (m + 1) + 1 + j) = sum.col(s) + ws.wrench(ws.first_of(i) + j);
      }
    }
    sum.swap(next);
  }
  return sum;
}

}  // namespace

HullMethod ResolveL1Method(const WrenchSpace& wrenches, const EpsilonOptions& options) {
  if (options.method != HullMethod::kAuto) return options.method;
  const double n = wrenches.num_wrenches();
  return detail::UnionCandidateCount(wrenches) <= options.auto_enumeration_factor * n * n * n
             ? HullMethod::kFacetEnumeration
             : HullMethod::kQhull;
}

double CountUnionFacetCandidates(const WrenchSpace& wrenches) {
  return detail::UnionCandidateCount(wrenches);
}

double CountMinkowskiFacetCandidates(const WrenchSpace& wrenches) {
  return detail::MinkowskiCandidateCount(wrenches);
}

double EpsilonL1(const WrenchSpace& wrenches, ConvexHull6& hull, const EpsilonOptions& options) {
  if (wrenches.affine_rank() < 6) return 0.0;
  if (UseEnumerationForUnion(wrenches, options)) {
    return FromSupportMinimum(detail::MinSupportOverUnionFacets(wrenches));
  }
  return hull.ComputeInscribedBall(wrenches.wrenches()).radius;
}

double EpsilonL1(const WrenchSpace& wrenches, const EpsilonOptions& options) {
  if (wrenches.affine_rank() < 6) return 0.0;
  if (UseEnumerationForUnion(wrenches, options)) {
    return FromSupportMinimum(detail::MinSupportOverUnionFacets(wrenches));
  }
  ConvexHull6 hull;
  return EpsilonL1(wrenches, hull, options);
}

double EpsilonLInf(const WrenchSpace& wrenches, ConvexHull6& hull, const EpsilonOptions& options) {
  if (options.method != HullMethod::kQhull || wrenches.affine_rank() < 6) {
    return EpsilonLInf(wrenches, options);
  }
  const HullSummary summary = hull.Compute(MinkowskiSumPoints(wrenches), false);
  return summary.full_dimensional ? std::max(0.0, summary.min_offset) : 0.0;
}

double EpsilonLInf(const WrenchSpace& wrenches, const EpsilonOptions& options) {
  // Affine rank below 6: either the wrenches span less than R^6 (so does Winf) or they lie on
  // a hyperplane missing the origin, which leaves the origin a vertex of Winf; both give 0.
  if (wrenches.affine_rank() < 6) return 0.0;
  if (options.method == HullMethod::kQhull) {
    ConvexHull6 hull;
    return EpsilonLInf(wrenches, hull, options);
  }
  const double candidates = detail::MinkowskiCandidateCount(wrenches);
  GRASPD_CHECK_ARG(candidates <= options.max_linf_candidates,
                   "EpsilonLInf: " + std::to_string(static_cast<long long>(candidates)) +
                       " candidate facet normals exceed options.max_linf_candidates (" +
                       std::to_string(static_cast<long long>(options.max_linf_candidates)) +
                       "); use fewer contacts or cone edges");
  return FromSupportMinimum(detail::MinSupportOverMinkowskiFacets(wrenches));
}

bool IsForceClosure(const WrenchSpace& wrenches, ConvexHull6& hull, const EpsilonOptions& options) {
  return EpsilonL1(wrenches, hull, options) > kForceClosureMargin;
}

bool IsForceClosure(const WrenchSpace& wrenches, const EpsilonOptions& options) {
  return EpsilonL1(wrenches, options) > kForceClosureMargin;
}

}  // namespace graspd::metrics
