// graspd/server/metrics/convex_hull.cpp: the qhull_r runner behind ConvexHull6.
#include "server/metrics/convex_hull.h"

#include <algorithm>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

// qhull's headers are C; their warnings are not ours.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wold-style-cast"
#pragma GCC diagnostic ignored "-Wpedantic"
#include <libqhull_r/qhull_ra.h>
#pragma GCC diagnostic pop

#include "server/common/check.h"

namespace graspd::metrics {
namespace {

constexpr int kDim = 6;

constexpr const char* kFastOptions = "qhull Q0";
constexpr const char* kFastVolumeOptions = "qhull Q0 FA";
constexpr const char* kMergingOptions = "qhull";
constexpr const char* kMergingVolumeOptions = "qhull FA";
constexpr const char* kJoggleOptions = "qhull QJ";
constexpr const char* kJoggleVolumeOptions = "qhull QJ FA";

// The facet nearest the origin: the smallest offset b_F (qhull's hyperplane is
// normal.x + offset = 0, inside negative, so b_F = -offset).
facetT* NearestFacet(qhT* qh) {
  facetT* nearest = nullptr;
  for (facetT* f = qh->facet_list; f != nullptr && f->next != nullptr; f = f->next) {
    if (nearest == nullptr || f->offset > nearest->offset) nearest = f;
  }
  return nearest;
}

// The point furthest beyond facet f by more than tolerance, or -1 if none is.
int FurthestBeyond(const facetT* f, const double* points, int n, double tolerance) {
  int furthest = -1;
  double best = tolerance;
  for (int p = 0; p < n; ++p) {
    const double* x = points + kDim * p;
    double d = f->offset;
    for (int a = 0; a < kDim; ++a)
      d += f->normal[a] * x[a];
    if (d > best) {
      best = d;
      furthest = p;
    }
  }
  return furthest;
}

// What growing a partial hull towards the origin ended with.
struct Growth {
  bool supported = false;  // the nearest facet has every point on its inner side
  double offset = 0.0;     // that facet's b_F
};

// The loop of convex_hull.h's "Nearest facet only": qh holds the hull of the points flagged in
// in_hull; adds the furthest point beyond the nearest facet until none is. qhull reports errors
// by longjmp to qh->errexit, so this function holds no object with a destructor and keeps its
// state in *growth and in_hull, which a longjmp leaves as they were.
void GrowTowardsOrigin(qhT* qh, double* points, int n, double tolerance, char* in_hull,
                       Growth* growth) {
  growth->supported = false;
  if (setjmp(qh->errexit) != 0) {
    qh->NOerrexit = True;
    return;
  }
  qh->NOerrexit = False;
  for (;;) {
    facetT* nearest = NearestFacet(qh);
    if (nearest == nullptr || nearest->normal == nullptr) break;
    const int furthest = FurthestBeyond(nearest, points, n, tolerance);
    if (furthest < 0) {
      growth->supported = true;
      growth->offset = -nearest->offset;
      break;
    }
    // A point already in the partial hull beyond its own facet: qhull's rounding, not ours to
    // resolve here (Compute's merging passes are).
    if (in_hull[furthest] != 0) break;
    in_hull[furthest] = 1;
    if (!qh_addpoint(qh, points + kDim * furthest, nearest, False)) break;
  }
  qh->NOerrexit = True;
}

}  // namespace

struct ConvexHull6::Impl {
  qhT qh;
  FILE* err = nullptr;  // in-memory stream for qhull's messages
  char* err_buffer = nullptr;
  std::size_t err_size = 0;
  std::vector<double> points;  // qhull keeps pointers into it while a hull is alive
  bool built = false;          // qh holds a hull (or a failed attempt) to free

  Impl() {
    err = open_memstream(&err_buffer, &err_size);
    GRASPD_INVARIANT(err != nullptr, "open_memstream failed");
    qh_zero(&qh, err);
  }
  ~Impl() {
    Free();
    std::fclose(err);
    std::free(err_buffer);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  // Frees the last hull, long and short memory alike. qhull's short-memory pool does not
  // survive a run: qh_new_qhull starts new free lists, so a pool kept from the last run is never
  // reused, only grown (it once reached 740 MB over 2000 hulls of one reused object).
  void Free() {
    if (!built) return;
    int curlong = 0, totlong = 0;
    qh_freeqhull(&qh, !qh_ALL);
    qh_memfreeshort(&qh, &curlong, &totlong);
    built = false;
  }

  // One qhull run; returns qhull's exit code. The previous hull is freed first.
  int Run(int n, const char* options) {
    Free();
    built = true;
    std::fseek(err, 0, SEEK_SET);
    // qhull's C API takes the command as char*; give it a private copy.
    char command[32];
    std::snprintf(command, sizeof command, "%s", options);
    return qh_new_qhull(&qh, kDim, n, points.data(), False, command, nullptr, err);
  }

  std::string Message() {
    std::fflush(err);
    const long length = std::ftell(err);
    std::string text(err_buffer, static_cast<std::size_t>(std::max(0L, length)));
    const std::size_t end = text.find('\n', text.find("QH"));
    return text.substr(0, std::min<std::size_t>(end, 400));
  }

  // True if no facet is flipped and every input point (every flagged one, given flags) lies
  // inside every facet's half-space.
  bool Verified(int n, double tolerance, const char* only = nullptr) {
    for (facetT* f = qh.facet_list; f != nullptr && f->next != nullptr; f = f->next) {
      if (f->flipped || f->normal == nullptr) return false;
      for (int p = 0; p < n; ++p) {
        if (only != nullptr && only[p] == 0) continue;
        const double* x = &points[static_cast<std::size_t>(kDim * p)];
        double d = f->offset;
        for (int a = 0; a < kDim; ++a)
          d += f->normal[a] * x[a];
        if (d > tolerance) return false;
      }
    }
    return true;
  }

  HullSummary Summary(HullPass pass) {
    HullSummary s;
    s.full_dimensional = true;
    s.pass = pass;
    s.min_offset = std::numeric_limits<double>::infinity();
    for (facetT* f = qh.facet_list; f != nullptr && f->next != nullptr; f = f->next) {
      // qhull's hyperplane is normal.x + offset = 0 with the inside negative, so the origin
      // is at signed distance -offset inside it.
      s.min_offset = std::min(s.min_offset, -f->offset);
      ++s.num_facets;
    }
    s.volume = qh.totvol;
    return s;
  }
};

ConvexHull6::ConvexHull6() : impl_(std::make_unique<Impl>()) {}
ConvexHull6::~ConvexHull6() = default;
ConvexHull6::ConvexHull6(ConvexHull6&&) noexcept = default;
ConvexHull6& ConvexHull6::operator=(ConvexHull6&&) noexcept = default;

HullSummary ConvexHull6::Compute(
    const Eigen::Ref<const Eigen::Matrix<double, 6, Eigen::Dynamic>>& points, bool want_volume) {
  GRASPD_CHECK_ARG(points.allFinite(), "ConvexHull6: points must be finite");
  const int n = static_cast<int>(points.cols());
  if (n <= kDim) return {};
  Impl& impl = *impl_;
  impl.points.resize(static_cast<std::size_t>(kDim * n));
  Eigen::Map<Eigen::Matrix<double, 6, Eigen::Dynamic>>(impl.points.data(), kDim, n) = points;
  const double tolerance = kHullVerifyTolerance * points.cwiseAbs().maxCoeff() + 1e-12;

  int code = impl.Run(n, want_volume ? kFastVolumeOptions : kFastOptions);
  if (code == qh_ERRnone && impl.Verified(n, tolerance)) return impl.Summary(HullPass::kUnmerged);
  if (code == qh_ERRsingular) return {};  // flat input: nothing to merge
  code = impl.Run(n, want_volume ? kMergingVolumeOptions : kMergingOptions);
  if (code == qh_ERRnone) return impl.Summary(HullPass::kMerged);
  if (code == qh_ERRsingular) return {};
  // Merging can fail on nearly degenerate input (QH6271 "wide merge"); joggling avoids it.
  const std::string merge_error = impl.Message();
  code = impl.Run(n, want_volume ? kJoggleVolumeOptions : kJoggleOptions);
  if (code == qh_ERRnone) return impl.Summary(HullPass::kJoggled);
  if (code == qh_ERRsingular) return {};
  throw std::runtime_error("ConvexHull6: qhull failed (exit " + std::to_string(code) +
                           "): " + impl.Message() + " (merging pass: " + merge_error + ")");
}

InscribedBall ConvexHull6::ComputeInscribedBall(
    const Eigen::Ref<const Eigen::Matrix<double, 6, Eigen::Dynamic>>& points) {
  GRASPD_CHECK_ARG(points.allFinite(), "ConvexHull6: points must be finite");
  const int n = static_cast<int>(points.cols());
  if (n <= kDim) return {};
  const auto whole_hull = [&] {
    const HullSummary summary = Compute(points, /*want_volume=*/false);
    InscribedBall ball;
    ball.full_dimensional = summary.full_dimensional;
    ball.radius = summary.full_dimensional ? std::max(0.0, summary.min_offset) : 0.0;
    ball.points_used = n;
    ball.num_facets = summary.num_facets;
    return ball;
  };

  // The start: the support points of +-e_k, first in impl.points (qhull builds on those, and
  // the others, behind them in the same array, are added from there).
  Impl& impl = *impl_;
  in_hull_.assign(static_cast<std::size_t>(n), 0);
  order_.clear();
  for (int axis = 0; axis < kDim; ++axis) {
    for (const double sign : {1.0, -1.0}) {
      Eigen::Index support = 0;
      (sign * points.row(axis)).maxCoeff(&support);
      if (in_hull_[static_cast<std::size_t>(support)] == 0) {
        in_hull_[static_cast<std::size_t>(support)] = 1;
        order_.push_back(static_cast<int>(support));
      }
    }
  }
  const int start = static_cast<int>(order_.size());
  if (start <= kDim) return whole_hull();  // too few distinct supports for a simplex
  for (int p = 0; p < n; ++p) {
    if (in_hull_[static_cast<std::size_t>(p)] == 0) order_.push_back(p);
  }
  impl.points.resize(static_cast<std::size_t>(kDim * n));
  for (int p = 0; p < n; ++p) {
    Eigen::Map<Eigen::Matrix<double, 6, 1>>(&impl.points[static_cast<std::size_t>(kDim * p)]) =
        points.col(order_[static_cast<std::size_t>(p)]);
  }
  // in_hull_ from here on is in impl.points' order: the first `start` points.
  std::fill(in_hull_.begin(), in_hull_.end(), 0);
  std::fill(in_hull_.begin(), in_hull_.begin() + start, 1);

  const double tolerance = kHullVerifyTolerance * points.cwiseAbs().maxCoeff() + 1e-12;
  if (impl.Run(start, kFastOptions) != qh_ERRnone) return whole_hull();
  Growth growth;
  GrowTowardsOrigin(&impl.qh, impl.points.data(), n, tolerance, in_hull_.data(), &growth);
  if (!growth.supported || !impl.Verified(n, tolerance, in_hull_.data())) return whole_hull();
  InscribedBall ball;
  ball.full_dimensional = true;
  ball.radius = std::max(0.0, growth.offset);
  ball.refined = true;
  ball.points_used = static_cast<int>(std::count(in_hull_.begin(), in_hull_.end(), 1));
  ball.num_facets = impl.qh.num_facets;
  return ball;
}

}  // namespace graspd::metrics
