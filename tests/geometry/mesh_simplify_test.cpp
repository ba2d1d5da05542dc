// Tests of mesh_simplify.h: the budget is met, vertices stay near the surface, and the
// volume of a closed mesh changes little.
#include "server/geometry/mesh_simplify.h"

#include <gtest/gtest.h>

#include "server/geometry/mass_properties.h"
#include "tests/geometry/test_meshes.h"

namespace graspd::geometry {
namespace {

// Clustering a dense sphere to 2000 triangles: within budget, every vertex within one cell
// diagonal of the sphere, volume within 5 %.
TEST(SimplifyToTriangleBudget, MeetsTheBudgetAndStaysClose) {
  const double r = 0.05;
  const TriangleMesh dense = testing::UvSphere(r, 128, 256);
  const SimplifiedMesh simple = SimplifyToTriangleBudget(dense, 2000);
  EXPECT_LE(simple.mesh.triangles.size(), 2000u);
  EXPECT_GE(simple.mesh.triangles.size(), 1000u);
  ASSERT_GT(simple.cell_size_m, 0.0);
  for (const Eigen::Vector3d& v : simple.mesh.vertices) {
    EXPECT_LT(std::abs(v.norm() - r), std::sqrt(3.0) * simple.cell_size_m);
  }
  const double volume = MeshVolumeIntegrals(dense).measure;
  EXPECT_NEAR(MeshVolumeIntegrals(simple.mesh).measure, volume, 0.05 * volume);
}

// A mesh already within budget comes back unchanged.
TEST(SimplifyToTriangleBudget, SmallMeshIsUnchanged) {
  const TriangleMesh cube = testing::UnitCube();
  const SimplifiedMesh same = SimplifyToTriangleBudget(cube, 100);
  EXPECT_EQ(same.cell_size_m, 0.0);
  EXPECT_EQ(same.mesh.triangles, cube.triangles);
  EXPECT_THROW(SimplifyToTriangleBudget(cube, 2), std::invalid_argument);
}

// Clustering is deterministic and drops triangles that collapse.
TEST(SimplifyByVertexClustering, DeterministicAndDropsCollapsedTriangles) {
  const TriangleMesh sphere = testing::UvSphere(0.05, 32, 64);
  const TriangleMesh a = SimplifyByVertexClustering(sphere, 0.01);
  const TriangleMesh b = SimplifyByVertexClustering(sphere, 0.01);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_LT(a.triangles.size(), sphere.triangles.size());
  for (const Triangle& t : a.triangles) {
    EXPECT_TRUE(t[0] != t[1] && t[1] != t[2] && t[2] != t[0]);
  }
  EXPECT_THROW(SimplifyByVertexClustering(sphere, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace graspd::geometry
