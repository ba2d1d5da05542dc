// graspd/plugins/three_point/three_point_search.h: the search of style one (paper sec. 7.1):
// critical surface points (eq. 46) and triples of them in equilibrium (eqs. 43, 47).
//
// Math. A sample (p, n) is critical when its normal line passes near the centre c:
//   sin_angle(p) = |(p - c) x n| / |p - c| <= critical_tolerance               (eq. 46)
// (the paper's (H - Cm) ^ N = 0 with a tolerance; the sine is scale-free). A force along such
// a normal has no moment about c, so for critical points eq. 44 holds by itself and only the
// forces need to balance:
//   symmetric   n1 + n2 + n3 = 0, equal forces (eq. 43): for every pair (i, j) with
//               n_i . n_j near -1/2 (|n_i + n_j| = 1 is necessary) the third normal
//               -(n_i + n_j) is looked up in a NormalHash of the critical normals.
//   relaxed     n2 = n3 n1 n3^-1 = 2 (n1 . n3) n3 - n1 (eq. 47, n1 reflected about n3), with
//               F1 = F2 = 1 and F3 = -2 n1 . n3 (> 0 needs n1 . n3 < 0), which balances the
//               forces exactly: n1 + n2 = 2 (n1 . n3) n3. Tried only when no symmetric triple
//               exists, as the paper says.
// Both match normals within `normal_tolerance` (chord distance). Triples are kept when the
// contacts are at least `min_separation_m` apart (two fingertips cannot share a point) and
// their circumcircle is no wider than `max_circle_radius_m` (the open BH8's fingertips span
// about 0.15 m), then ranked by the residual |sum F_i n_i| / sum F_i + |sum F_i (p_i - c) x
// n_i| / (rho sum F_i) and thinned so that no two kept triples have all three points within
// `diversity_m` of each other.
//
// Units: metres; normals unit, outward. Deterministic for given samples.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "server/geometry/geometry_types.h"

namespace graspd::styles {

struct ThreePointSearchOptions {
  double critical_tolerance = 0.08;  // sine of the angle between n and p - c
  double normal_tolerance = 0.08;    // chord distance between a normal and its target
  double min_separation_m = 0.02;
  double max_circle_radius_m = 0.15;
  double torque_length_m = 0.05;  // rho of the moment residual
  double diversity_m = 0.005;
  int max_triples = 48;             // kept after ranking and thinning
  bool allow_relaxed = true;        // fall back to eq. 47
  std::size_t max_matches = 10000;  // stop collecting beyond this many raw matches
};

enum class TripleKind { kSymmetric, kRelaxed };

struct Triple {
  std::array<int, 3> sample{};  // indices into the critical set's samples
  std::array<double, 3> force_weight{1.0, 1.0, 1.0};
  TripleKind kind = TripleKind::kSymmetric;
  double residual = 0.0;  // force + moment residual as in the header
};

struct ThreePointSearchResult {
  std::vector<geometry::SurfaceSample> critical;  // the critical samples
  std::vector<Triple> triples;                    // best first, indices into `critical`
  TripleKind kind = TripleKind::kSymmetric;       // which rule produced them
  std::size_t raw_matches = 0;                    // before ranking and thinning
};

// Samples with a zero normal (the particle) are ignored.
ThreePointSearchResult FindEquilibriumTriples(const std::vector<geometry::SurfaceSample>& samples,
                                              const Eigen::Vector3d& centre_O,
                                              const ThreePointSearchOptions& options);

}  // namespace graspd::styles
