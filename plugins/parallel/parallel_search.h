// graspd/plugins/parallel/parallel_search.h: the search of style three (paper sec. 7.3):
// F3 on one side, F1 and F2 side by side on the other, all forces parallel.
//
// Math. With N1 = N2 = -N3 (eq. 51) and F3 = 2 F1 = 2 F2 (eq. 50) the forces cancel (eq. 49 read
// as the balance F1 N1 + F2 N2 + F3 N3 = 0), and the moments cancel when the lines of action of
// F1 and F2 lie symmetrically about that of F3. The BH8 at spread 0 has its F1 and F2
// fingertips 2 Aw = 50 mm apart and F3 midway, so the lines through x1 and x2 are 50 mm apart
// and each lies 25 mm from x3's (`finger_offset_m`), the offset running along the principal
// axis L_p (the forces are orthogonal to L_p, in the plane pi_b spanned by L_p and N3).
// For a candidate x3 with outward normal n3, |n3 . L_p| <= axis_tolerance:
//   a = unit(L_p - (L_p . n3) n3)            L_p made orthogonal to n3
//   x1, x2 = first hits of rays from outside along +n3 through x3 -/+ offset a
//            (origin x3 -/+ offset a - D n3, D beyond the bounding sphere)
// and the pair is kept when both hits lie behind x3 (0 < width <= max_width_m along n3) and
// |n1 + n3|, |n2 + n3| <= antiparallel_tolerance. The residual ranks them:
//   |n1 + n3| + |n2 + n3| + |n3 . L_p| + |w1 - w2| / offset
// (the last term: unequal widths tilt the pair of fingers). Coarse to fine: x3 runs over a
// coarse set (an (s, t) grid for parametric objects, area-uniform samples for meshes); the
// best `refine_count` distinct ones are refined `refine_rounds` times by trying points in a
// shrinking pattern around them on the tangent plane, projected back onto the surface
// (ClosestPoint), keeping any improvement.
//
// Units: metres. Deterministic for given samples.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "server/geometry/geometry_types.h"
#include "server/geometry/object_model.h"

namespace graspd::styles {

struct ParallelSearchOptions {
  Eigen::Vector3d axis_O = Eigen::Vector3d::UnitZ();  // L_p, unit
  double finger_offset_m = 0.025;
  double axis_tolerance = 0.15;          // |n3 . L_p|
  double antiparallel_tolerance = 0.15;  // |n_k + n3|
  double max_width_m = 0.25;             // the open BH8 spans about 0.3 m
  int refine_count = 6;
  int refine_rounds = 3;
  double refine_step_m = 0.004;  // first pattern radius; halves each round
  double diversity_m = 0.01;     // refined seeds at least this far apart
};

struct ParallelContacts {
  Eigen::Vector3d p3 = Eigen::Vector3d::Zero(), n3 = Eigen::Vector3d::Zero();
  Eigen::Vector3d p1 = Eigen::Vector3d::Zero(), n1 = Eigen::Vector3d::Zero();
  Eigen::Vector3d p2 = Eigen::Vector3d::Zero(), n2 = Eigen::Vector3d::Zero();
  double residual = 0.0;
  double width_m = 0.0;  // mean of the two widths along n3
};

struct ParallelSearchResult {
  std::vector<ParallelContacts> grasps;  // best first, refined
  int seeds_tried = 0;                   // x3 candidates that passed the axis test
  int pairs_found = 0;                   // of those, with both opposite hits acceptable
};

// Contacts for one x3, or false when the opposite side does not qualify.
bool OpposingPair(const geometry::ObjectModel& object, const Eigen::Vector3d& p3,
                  const Eigen::Vector3d& n3, const ParallelSearchOptions& options,
                  ParallelContacts& out);

ParallelSearchResult FindParallelGrasps(const geometry::ObjectModel& object,
                                        const std::vector<geometry::SurfaceSample>& seeds,
                                        const ParallelSearchOptions& options);

}  // namespace graspd::styles
