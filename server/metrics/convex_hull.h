// graspd/server/metrics/convex_hull.h: convex hulls of point sets in R^6 with reentrant qhull
// (libqhull_r, C API), reduced to the numbers the metrics need.
//
// Math. For points x_k the hull conv{x_k} has facets {x : a_F . x = b_F} with outward unit
// normals a_F. The signed distance from the origin to the boundary is
//   min_offset = min_F b_F,
// positive iff the origin is strictly inside. volume is the hull's 6-volume.
//
// How qhull is run. First "qhull Q0" (no facet merging; about 3x faster than the default
// "C-0 Qx" merging for wrench sets, whose friction polygons are coplanar by construction),
// then the result is verified: no flipped facet and every input point on the inner side of
// every facet within kHullVerifyTolerance. If qhull reports a precision error or the check
// fails, the hull is recomputed with qhull's default merging options ("C-0 Qx"), and if
// merging fails too (it can on nearly degenerate input: QH6271 "wide merge") with "QJ", which
// joggles the input by ~1e-11 relative (qhull's default seed, so deterministic) and so gives
// offsets and volumes to about that accuracy. Input qhull finds flat (QH6154, singular) is
// reported as not full-dimensional, not as an error. No output is produced; qhull's messages
// go to an in-memory stream and are quoted in exceptions.
//
// Nearest facet only (InscribedBall). eps1 needs only the facet of W nearest the origin, not all
// of them: a 6-contact wrench hull (48 points) has about 2500 facets, while the facets near the
// origin are spanned by a dozen or two of the points. InscribedBall grows a hull of a subset S
// towards the origin. It starts from the support points of the 12 directions +-e_k and then
// repeats: take the facet F of hull(S) nearest the origin (offset b); if some point lies
// beyond F by more than kHullVerifyTolerance, add the furthest one (qhull's qh_addpoint) and
// repeat; else stop. At the stop, hull(S) lies inside hull(all), so the ball of radius b about
// the origin lies inside hull(all), and F's hyperplane has every point on its inner side, so
// no larger ball does: the radius is max(0, b) exactly (up to the tolerance), whether or not
// the origin is inside. Each step adds a point, so it ends. The final partial hull is checked
// like a "Q0" hull (no flipped facet, its points inside every facet); if it fails, qhull errs,
// or a point comes up twice, the answer comes from Compute instead. On the sim's closing
// contacts (32-56 wrenches) it used 12-19 points and 3-9 steps, about 13x less time than
// Compute (bench/metrics: BM_EpsilonL1_6Contacts_*).
//
// Units: those of the points. Memory: each run frees the last run's hull, short memory
// included, so a reused object stays at one hull's size. Threading: a ConvexHull6 owns one qhT
// (qhull's per-call state) and must be used by one thread at a time; distinct objects are
// independent (qhull_r has no globals).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

namespace graspd::metrics {

// Points may be outside a facet by this much (relative to the largest |coordinate|, plus an
// absolute 1e-12) before a "Q0" hull is rejected; qhull's own rounding bound is ~1e-14.
inline constexpr double kHullVerifyTolerance = 1e-10;

// Which qhull pass produced a hull (see above).
enum class HullPass { kUnmerged, kMerged, kJoggled };

struct HullSummary {
  bool full_dimensional = false;  // false: the points span less than R^6 (all else 0)
  double min_offset = 0.0;        // signed distance from the origin to the boundary
  double volume = 0.0;            // 6-volume; computed only when asked for
  int num_facets = 0;             // qhull's facets (simplicial unless merging was needed)
  HullPass pass = HullPass::kUnmerged;
};

// The largest origin-centred ball inside a hull: Ferrari and Canny's eps1 for a wrench set.
struct InscribedBall {
  bool full_dimensional = false;  // false: the points span less than R^6 (radius 0)
  double radius = 0.0;            // max(0, signed distance from the origin to the boundary)
  bool refined = false;           // true: a partial hull (above); false: Compute's whole hull
  int points_used = 0;            // points in the partial hull (all of them after a fallback)
  int num_facets = 0;             // facets of the hull that gave the radius
};

class ConvexHull6 {
 public:
  ConvexHull6();
  ~ConvexHull6();
  ConvexHull6(ConvexHull6&&) noexcept;
  ConvexHull6& operator=(ConvexHull6&&) noexcept;
  ConvexHull6(const ConvexHull6&) = delete;
  ConvexHull6& operator=(const ConvexHull6&) = delete;

  // Hull of the columns of points (6 x n). Fewer than 7 points are never full-dimensional.
  // @throws std::invalid_argument if a coordinate is not finite.
  // @throws std::runtime_error quoting qhull if all three passes fail (not seen in testing).
  HullSummary Compute(const Eigen::Ref<const Eigen::Matrix<double, 6, Eigen::Dynamic>>& points,
                      bool want_volume);

  // The ball above from the nearest facet only; same contract as Compute.
  InscribedBall ComputeInscribedBall(
      const Eigen::Ref<const Eigen::Matrix<double, 6, Eigen::Dynamic>>& points);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  // ComputeInscribedBall's buffers, kept so that a reused hull does not allocate.
  std::vector<char> in_hull_;
  std::vector<int> order_;
};

}  // namespace graspd::metrics
