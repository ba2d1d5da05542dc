#include "server/geometry/triangle_geometry.h"

#include <algorithm>
#include <cmath>

namespace graspd::geometry {
namespace {

// Closest point on segment pq to x, with its parameter in [0, 1].
double SegmentParameter(const Eigen::Vector3d& x, const Eigen::Vector3d& p,
                        const Eigen::Vector3d& q) {
  const Eigen::Vector3d d = q - p;
  const double dd = d.squaredNorm();
  if (dd <= 0.0) return 0.0;
  return std::clamp((x - p).dot(d) / dd, 0.0, 1.0);
}

// For zero-area triangles the face region is meaningless: take the best of the three edges.
TriangleClosestPoint ClosestOnEdges(const Eigen::Vector3d& q, const Eigen::Vector3d& a,
                                    const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const double tab = SegmentParameter(q, a, b);
  const double tbc = SegmentParameter(q, b, c);
  const double tca = SegmentParameter(q, c, a);
  const Eigen::Vector3d pab = a + tab * (b - a);
  const Eigen::Vector3d pbc = b + tbc * (c - b);
  const Eigen::Vector3d pca = c + tca * (a - c);
  const double dab = (q - pab).squaredNorm();
  const double dbc = (q - pbc).squaredNorm();
  const double dca = (q - pca).squaredNorm();
  if (dab <= dbc && dab <= dca) {
    return {pab, {1.0 - tab, tab, 0.0}, TriangleFeature::kEdgeAB};
  }
  if (dbc <= dca) return {pbc, {0.0, 1.0 - tbc, tbc}, TriangleFeature::kEdgeBC};
  return {pca, {tca, 0.0, 1.0 - tca}, TriangleFeature::kEdgeCA};
}

}  // namespace

// The Voronoi-region walk: vertex regions first, then edge regions, then the face. Each test
// uses dot products of the edge vectors with q - vertex, so no normal is divided by.
TriangleClosestPoint ClosestPointOnTriangle(const Eigen::Vector3d& q, const Eigen::Vector3d& a,
                                            const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, aq = q - a;
  const double d1 = ab.dot(aq), d2 = ac.dot(aq);
  if (d1 <= 0.0 && d2 <= 0.0) return {a, {1.0, 0.0, 0.0}, TriangleFeature::kVertexA};

  const Eigen::Vector3d bq = q - b;
  const double d3 = ab.dot(bq), d4 = ac.dot(bq);
  if (d3 >= 0.0 && d4 <= d3) return {b, {0.0, 1.0, 0.0}, TriangleFeature::kVertexB};

  const Eigen::Vector3d cq = q - c;
  const double d5 = ab.dot(cq), d6 = ac.dot(cq);
  if (d6 >= 0.0 && d5 <= d6) return {c, {0.0, 0.0, 1.0}, TriangleFeature::kVertexC};

  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 && d1 - d3 > 0.0) {
    const double v = d1 / (d1 - d3);
    return {a + v * ab, {1.0 - v, v, 0.0}, TriangleFeature::kEdgeAB};
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 && d2 - d6 > 0.0) {
    const double w = d2 / (d2 - d6);
    return {a + w * ac, {1.0 - w, 0.0, w}, TriangleFeature::kEdgeCA};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 && (d4 - d3) + (d5 - d6) > 0.0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {b + w * (c - b), {0.0, 1.0 - w, w}, TriangleFeature::kEdgeBC};
  }
  const double sum = va + vb + vc;
  // sum is |ab x ac|^2 scaled: zero (or round-off) for a sliver; fall back to its edges.
  if (!(sum > 1e-30 * ab.squaredNorm() * ac.squaredNorm()) || !(sum > 0.0)) {
    return ClosestOnEdges(q, a, b, c);
  }
  const double v = vb / sum, w = vc / sum;
  return {a + v * ab + w * ac, {1.0 - v - w, v, w}, TriangleFeature::kFace};
}

std::optional<TriangleHit> IntersectRayTriangle(const Eigen::Vector3d& origin,
                                                const Eigen::Vector3d& direction,
                                                double max_distance, const Eigen::Vector3d& a,
                                                const Eigen::Vector3d& b,
                                                const Eigen::Vector3d& c) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a;
  const Eigen::Vector3d p = direction.cross(e2);
  const double det = e1.dot(p);
  // Parallel (or zero-area) within round-off of the triangle's own scale: no single hit.
  if (std::abs(det) <= 1e-14 * e1.squaredNorm() * e2.norm() * direction.norm()) {
    return std::nullopt;
  }
  const double inv = 1.0 / det;
  const Eigen::Vector3d s = origin - a;
  const double v = s.dot(p) * inv;
  if (v < 0.0 || v > 1.0) return std::nullopt;
  const Eigen::Vector3d qv = s.cross(e1);
  const double w = direction.dot(qv) * inv;
  if (w < 0.0 || v + w > 1.0) return std::nullopt;
  const double lambda = e2.dot(qv) * inv;
  if (lambda < 0.0 || lambda > max_distance) return std::nullopt;
  return TriangleHit{lambda, v, w};
}

}  // namespace graspd::geometry
