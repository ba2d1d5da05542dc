// graspd/server/geometry/triangle_geometry.h: closest point on a triangle, ray-triangle hits.
//
// What. The two kernels every mesh query is made of, robust to zero-area triangles.
//  * ClosestPointOnTriangle: the point of triangle abc nearest to q, the barycentric weights
//    (u, v, w) with p = u a + v b + w c, and which feature it lies on (the Voronoi region of
//    q), so a caller can pick the right pseudo-normal for the sign of a distance.
//  * IntersectRayTriangle: Moller-Trumbore, two-sided (a ray from inside a closed mesh finds
//    the face it leaves through).
// Units: metres; any frame, as long as all arguments share it.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products
#include <optional>

namespace graspd::geometry {

enum class TriangleFeature { kFace, kVertexA, kVertexB, kVertexC, kEdgeAB, kEdgeBC, kEdgeCA };

struct TriangleClosestPoint {
  Eigen::Vector3d point;
  Eigen::Vector3d barycentric;  // (u, v, w), sums to 1
  TriangleFeature feature;
};

TriangleClosestPoint ClosestPointOnTriangle(const Eigen::Vector3d& q, const Eigen::Vector3d& a,
                                            const Eigen::Vector3d& b, const Eigen::Vector3d& c);

struct TriangleHit {
  double distance;  // ray parameter lambda (metres when the direction is a unit vector)
  double v;         // barycentric weight of b
  double w;         // barycentric weight of c
};

// First hit with lambda in [0, max_distance]; nullopt when the ray misses or is parallel.
std::optional<TriangleHit> IntersectRayTriangle(const Eigen::Vector3d& origin,
                                                const Eigen::Vector3d& direction,
                                                double max_distance, const Eigen::Vector3d& a,
                                                const Eigen::Vector3d& b, const Eigen::Vector3d& c);

}  // namespace graspd::geometry
