// graspd/server/metrics/epsilon.h: the Ferrari-Canny quality epsilon and the force-closure
// test of a grasp, from its primitive wrenches (wrench_space.h).
//
// Math. With the normal forces bounded (Ferrari and Canny, "Planning optimal grasps", 1992):
//   L1:   sum_i (normal force of contact i) <= 1  ->  W1   = conv( U_i {w_ij} )
//   Linf: each normal force <= 1                  ->  Winf = P_1 (+) ... (+) P_k,
//         P_i = conv({0} U {w_ij}), (+) the Minkowski sum.
// epsilon is the radius of the largest origin-centred ball inside W: the smallest wrench
// (in units of normal force, torques divided by rho) that the worst disturbance direction
// needs, max(0, min_F b_F) over W's facets F. Winf includes 0 in each P_i because a contact
// may push with any normal force in [0, 1]; summing only the cone edges (the formula often
// quoted) would force every contact to push with exactly 1. W1 lies inside Winf, which lies
// inside k W1, so eps1 <= epsinf <= k eps1, and both are > 0 exactly when the grasp is force
// closure.
//
// Force closure: the origin strictly inside W1 (the primitive wrenches positively span R^6),
// decided as eps1 > kForceClosureMargin; affine rank below 6 (wrench_space.h) is never force
// closure. Point contacts with friction transmit no moment about their normals, so e.g. two
// antipodal contacts never are (no torque about their common line).
//
// Method (kFacetEnumeration, our own, exact up to rounding). epsilon = min over unit u of the
// support function h(u) = max_{w in W} u.w, and that minimum is attained at a facet normal;
// since h(u) >= epsilon for every unit u, the minimum of min(h(u), h(-u)) over any candidate
// set that contains all facet normals is epsilon exactly - candidates need not be checked.
// Candidates come from the structure of contact wrench sets, never from the full hull:
//   W1:   a facet meets each contact's polygon in nothing, a vertex, an edge or the whole
//         polygon; its hyperplane is the affine span of a choice (none | vertex | edge |
//         polygon plane) per contact adding up to 6 affinely independent points.
//   Winf: a facet is a sum of faces of the pyramids P_i; its normal is orthogonal to a
//         choice per contact (none | one of 2m edges | one of m+1 2-faces | the whole P_i)
//         whose directions add up to 5 independent ones. The Minkowski sum (prod_i (m_i + 1)
//         points) is never formed and h_inf(u) = sum_i max(0, max_j u.w_ij) is evaluated
//         directly, so Linf works for any number of contacts at polynomial cost (about
//         C(k,5) (2m)^5 candidates).
// (A basis-exchange argument shows every facet admits such a choice, including degenerate
// ones: a face that adds fewer dimensions than its own always has a sub-face - a vertex, an
// edge, a 2-face - that adds exactly those.) The search keeps an orthonormal basis of the
// complement of the directions chosen so far (Householder updates) and computes each
// candidate's normal inside it; h is evaluated with an early exit once neither u nor -u can
// beat the best so far.
// kQhull: W1 = qhull of the primitive wrenches, grown only as far as its facet nearest the
// origin (ConvexHull6::ComputeInscribedBall); Winf = qhull of the explicit Minkowski sum
// (limited to kMaxMinkowskiPoints points). kAuto: W1 by enumeration while its candidate count
// is at most auto_enumeration_factor * N^3 (N wrenches), else qhull; Linf always by
// enumeration. The rule comes from costs measured on the development machine (metrics_bench):
// enumeration ~0.08 us per candidate; so 3 contacts with 8 edges (899 candidates, N = 24)
// enumerate in ~90 us against ~800 us of qhull (the symmetric triple is degenerate enough
// that the nearest-facet hull falls back to the whole one), and 4 contacts with 8 edges
// (30214 candidates, N = 32) go to qhull (~1.2 ms against ~2.9 ms). With 7 contacts (N = 56)
// the nearest-facet hull takes ~3 ms where the whole hull takes 14-26 ms.
//
// Units: epsilon in units of normal force (dimensionless for unit normal force). Deterministic,
// no allocation in the enumeration; thread-safe given one ConvexHull6 per thread.
#pragma once

#include "server/metrics/convex_hull.h"
#include "server/metrics/wrench_space.h"

namespace graspd::metrics {

// eps1 at or below this (normal-force units; facet offsets carry ~1e-15 of rounding) is not
// force closure: the origin is on W1's boundary or outside it.
inline constexpr double kForceClosureMargin = 1e-9;
// The largest explicit Minkowski sum HullMethod::kQhull builds for Linf.
inline constexpr int kMaxMinkowskiPoints = 20000;

enum class HullMethod { kAuto, kFacetEnumeration, kQhull };

struct EpsilonOptions {
  HullMethod method = HullMethod::kAuto;
  // kAuto enumerates W1 while candidates <= auto_enumeration_factor * N^3 (see above).
  double auto_enumeration_factor = 0.5;
  // Linf enumeration refuses grasps with more candidate normals than this (~1 s of work).
  double max_linf_candidates = 2e7;
};

// Candidate normals the enumeration visits (an upper bound; dependent choices are skipped).
double CountUnionFacetCandidates(const WrenchSpace& wrenches);
double CountMinkowskiFacetCandidates(const WrenchSpace& wrenches);

// The method eps1 uses: options.method, with kAuto resolved by the rule above.
HullMethod ResolveL1Method(const WrenchSpace& wrenches, const EpsilonOptions& options = {});

// eps1. `hull` is used only when qhull is chosen.
// @throws std::runtime_error if qhull fails (see convex_hull.h).
double EpsilonL1(const WrenchSpace& wrenches, ConvexHull6& hull,
                 const EpsilonOptions& options = {});
double EpsilonL1(const WrenchSpace& wrenches, const EpsilonOptions& options = {});

// epsinf.
// @throws std::invalid_argument if the enumeration would exceed max_linf_candidates, or kQhull
//   would need more than kMaxMinkowskiPoints points.
// @throws std::runtime_error if qhull fails.
double EpsilonLInf(const WrenchSpace& wrenches, ConvexHull6& hull,
                   const EpsilonOptions& options = {});
double EpsilonLInf(const WrenchSpace& wrenches, const EpsilonOptions& options = {});

// eps1 > kForceClosureMargin.
// @throws std::runtime_error if qhull fails.
bool IsForceClosure(const WrenchSpace& wrenches, ConvexHull6& hull,
                    const EpsilonOptions& options = {});
bool IsForceClosure(const WrenchSpace& wrenches, const EpsilonOptions& options = {});

}  // namespace graspd::metrics
