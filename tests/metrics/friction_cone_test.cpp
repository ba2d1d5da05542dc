// graspd/tests/metrics/friction_cone_test.cpp: the linearised friction cone and its basis.
#include "server/metrics/friction_cone.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

namespace graspd::metrics {
namespace {

// The tangent basis is orthonormal and right-handed with n for arbitrary normals.
TEST(FrictionCone, TangentBasisIsRightHandedOrthonormal) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> gauss;
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Vector3d n = Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)).normalized();
    const TangentBasis b = MakeTangentBasis(n);
    EXPECT_NEAR(b.t1_O.norm(), 1.0, 1e-15);
    EXPECT_NEAR(b.t2_O.norm(), 1.0, 1e-15);
    EXPECT_NEAR(b.t1_O.dot(n), 0.0, 1e-15);
    EXPECT_NEAR(b.t2_O.dot(b.t1_O), 0.0, 1e-15);
    EXPECT_TRUE(b.t1_O.cross(b.t2_O).isApprox(n, 1e-14));
  }
  // The documented choice on an axis: n = -x takes e_y (the first smallest |n_a|).
  const TangentBasis b = MakeTangentBasis({-1, 0, 0});
  EXPECT_TRUE(b.t1_O.isApprox(Eigen::Vector3d(0, 0, -1)));
}

// Every edge has unit normal component and tangential length mu; edges are evenly spaced.
TEST(FrictionCone, EdgesLieOnTheCone) {
  const Eigen::Vector3d n = Eigen::Vector3d(1, 2, -2).normalized();
  const TangentBasis basis = MakeTangentBasis(n);
  const FrictionCone cone{0.7, 8};
  for (int j = 0; j < cone.edges; ++j) {
    const Eigen::Vector3d f = ConeEdgeForce(n, basis, cone, j);
    EXPECT_NEAR(f.dot(n), 1.0, 1e-15);
    EXPECT_NEAR((f - n).norm(), 0.7, 1e-15);
    const Eigen::Vector3d next = ConeEdgeForce(n, basis, cone, (j + 1) % cone.edges);
    EXPECT_NEAR((f - n).dot(next - n), 0.49 * std::cos(2.0 * M_PI / 8.0), 1e-15);
  }
}

}  // namespace
}  // namespace graspd::metrics
