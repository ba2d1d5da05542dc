// Tests of mesh_bvh.h and triangle_geometry.h: the tree answers exactly as testing every
// triangle does, and the triangle kernels agree with brute-force sampling.
#include "server/geometry/mesh_bvh.h"

#include <gtest/gtest.h>

#include "server/geometry/seeded_random.h"
#include "tests/geometry/test_meshes.h"

namespace graspd::geometry {
namespace {

Eigen::Vector3d RandomPoint(SeededRandom& random, double half) {
  return {random.Uniform(-half, half), random.Uniform(-half, half), random.Uniform(-half, half)};
}

// The closest point on a triangle is no farther than any of 2000 points sampled on it.
TEST(ClosestPointOnTriangle, BeatsSampledPoints) {
  SeededRandom random(3);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d a = RandomPoint(random, 1), b = RandomPoint(random, 1),
                          c = RandomPoint(random, 1), q = RandomPoint(random, 2);
    const TriangleClosestPoint cp = ClosestPointOnTriangle(q, a, b, c);
    EXPECT_NEAR(cp.barycentric.sum(), 1.0, 1e-12);
    EXPECT_LT((cp.barycentric.x() * a + cp.barycentric.y() * b + cp.barycentric.z() * c - cp.point)
                  .norm(),
              1e-12);
    const double best = (cp.point - q).norm();
    for (int k = 0; k < 2000; ++k) {
      double u = random.Uniform(), v = random.Uniform();
      if (u + v > 1) u = 1 - u, v = 1 - v;
      EXPECT_GE((a + u * (b - a) + v * (c - a) - q).norm(), best - 1e-12);
    }
  }
}

// Degenerate triangles (a point, a segment) still give the right closest point.
TEST(ClosestPointOnTriangle, HandlesDegenerateTriangles) {
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), q(0.5, 1, 0);
  const TriangleClosestPoint segment = ClosestPointOnTriangle(q, a, b, Eigen::Vector3d(0.5, 0, 0));
  EXPECT_LT((segment.point - Eigen::Vector3d(0.5, 0, 0)).norm(), 1e-12);
  const TriangleClosestPoint point = ClosestPointOnTriangle(q, a, a, a);
  EXPECT_LT((point.point - a).norm(), 1e-12);
}

// The tree's closest points and ray hits equal the brute-force ones on a sphere mesh.
TEST(TriangleBvh, MatchesBruteForce) {
  const TriangleMesh mesh = testing::UvSphere(0.05, 40, 80);
  const TriangleBvh bvh(mesh);
  EXPECT_EQ(bvh.triangle_count(), mesh.triangles.size());
  SeededRandom random(9);
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::Vector3d q = RandomPoint(random, 0.1);
    const BvhClosest tree = bvh.ClosestPoint(q);
    const BvhClosest brute = ClosestPointBruteForce(mesh, q);
    EXPECT_NEAR(tree.distance_squared, brute.distance_squared, 1e-18);
    const Eigen::Vector3d d = RandomPoint(random, 1).normalized();
    const auto tree_hit = bvh.CastRay(q, d, 1.0);
    const auto brute_hit = CastRayBruteForce(mesh, q, d, 1.0);
    ASSERT_EQ(tree_hit.has_value(), brute_hit.has_value());
    EXPECT_EQ(bvh.AnyHit(q, d, 1.0), brute_hit.has_value());
    if (tree_hit) {
      EXPECT_NEAR(tree_hit->distance, brute_hit->distance, 1e-12);
    }
  }
}

// Rays along the axes (zero direction components) and a max distance short of the surface.
TEST(TriangleBvh, AxisAlignedAndShortRays) {
  const TriangleMesh cube = testing::UnitCube();
  const TriangleBvh bvh(cube);
  const auto hit = bvh.CastRay({0.5, 0.5, -1.0}, Eigen::Vector3d::UnitZ(), 10.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance, 1.0, 1e-12);
  EXPECT_FALSE(bvh.CastRay({0.5, 0.5, -1.0}, Eigen::Vector3d::UnitZ(), 0.5));
  EXPECT_FALSE(bvh.CastRay({2.0, 0.5, -1.0}, Eigen::Vector3d::UnitZ(), 10.0));
  EXPECT_TRUE(bvh.AnyHit({0.5, 0.5, -1.0}, Eigen::Vector3d::UnitZ(), 10.0));
  EXPECT_FALSE(bvh.AnyHit({0.5, 0.5, -1.0}, Eigen::Vector3d::UnitZ(), 0.5));
  EXPECT_FALSE(bvh.AnyHit({2.0, 0.5, -1.0}, Eigen::Vector3d::UnitZ(), 10.0));
  const auto inside = bvh.CastRay({0.5, 0.5, 0.5}, Eigen::Vector3d::UnitX(), 10.0);
  ASSERT_TRUE(inside);
  EXPECT_NEAR(inside->distance, 0.5, 1e-12);
  EXPECT_THROW(TriangleBvh(TriangleMesh{}), std::invalid_argument);
}

}  // namespace
}  // namespace graspd::geometry
