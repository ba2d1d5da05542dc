// Tests of bounding_volumes.h: the sphere contains every point and is near the smallest.
#include "server/geometry/bounding_volumes.h"

#include <gtest/gtest.h>

#include "server/geometry/seeded_random.h"
#include "tests/geometry/test_meshes.h"

namespace graspd::geometry {
namespace {

// On a sphere's vertices the bounding sphere is the sphere itself (0.5 %).
TEST(ComputeBoundingSphere, TightOnASphere) {
  const TriangleMesh sphere = testing::UvSphere(0.05, 32, 64);
  const BoundingSphere b = ComputeBoundingSphere(sphere.vertices);
  EXPECT_NEAR(b.radius_m, 0.05, 0.005 * 0.05);
  EXPECT_LT(b.p_OC.norm(), 1e-3);
}

// On a box's corners: the half diagonal.
TEST(ComputeBoundingSphere, TightOnABox) {
  const TriangleMesh box = testing::BoxMesh({1, 2, 3}, {1.2, 2.4, 3.6});
  const BoundingSphere b = ComputeBoundingSphere(box.vertices);
  const double half_diagonal = 0.5 * Eigen::Vector3d(0.2, 0.4, 0.6).norm();
  EXPECT_NEAR(b.radius_m, half_diagonal, 0.005 * half_diagonal);
}

// Random clouds: every point inside; the radius is at least half the diameter (no sphere is
// smaller) and at most 5 % above Jung's bound D sqrt(3/8) on the smallest sphere.
TEST(ComputeBoundingSphere, ContainsEveryPoint) {
  SeededRandom random(1);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Eigen::Vector3d> points;
    for (int i = 0; i < 500; ++i) {
      points.emplace_back(random.Uniform(-1, 1), random.Uniform(-0.2, 0.2), random.Uniform(0, 3));
    }
    const BoundingSphere b = ComputeBoundingSphere(points);
    double diameter = 0.0;
    for (const auto& p : points) {
      EXPECT_LE((p - b.p_OC).norm(), b.radius_m);
      for (const auto& q : points)
        diameter = std::max(diameter, (p - q).norm());
    }
    EXPECT_GE(b.radius_m, 0.5 * diameter);
    EXPECT_LE(b.radius_m, 1.05 * std::sqrt(3.0 / 8.0) * diameter);
  }
  EXPECT_EQ(ComputeBoundingSphere({}).radius_m, 0.0);
}

}  // namespace
}  // namespace graspd::geometry
