// Tests of server/vision/detail/outline_coverage.h: the ray-cast coverage the outer-contour
// test uses agrees with rasterizing the whole mesh (the rule it replaced) on the YCB mustard
// bottle, near its outline where the answer matters and the two rules are hardest to match.
#include "server/vision/detail/outline_coverage.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <tuple>

#include "server/vision/detail/contour.h"
#include "server/vision/detail/rasterizer.h"
#include "tests/vision/synthetic_sequence.h"

namespace graspd::vision::detail {
namespace {

namespace ts = test_scenes;

struct Agreement {
  int tested = 0, covered = 0, disagree = 0;
};

// Pixels within 2 px of a change in the rasterized mask: the outline and the folds inside.
Agreement CompareNearOutline(const geometry::TriangleMesh& mesh, const OutlineCoverage& coverage,
                             const CameraIntrinsics& camera, const Eigen::Isometry3d& X_C_O) {
  std::vector<Eigen::Vector3d> vertices_C(mesh.vertices.size());
  for (std::size_t i = 0; i < vertices_C.size(); ++i)
    vertices_C[i] = X_C_O * mesh.vertices[i];
  LabelGrid grid;
  grid.Reset(camera.width, camera.height);
  RasterizeMesh(mesh, vertices_C, camera, {}, 1, grid);
  const auto label = [&](int x, int y) {
    return grid.label[static_cast<std::size_t>(y * grid.width + x)] != 0;
  };
  const Eigen::Isometry3d X_O_C = X_C_O.inverse();
  Agreement a;
  for (int y = 2; y + 2 < grid.height; ++y) {
    for (int x = 2; x + 2 < grid.width; ++x) {
      bool near_change = false;
      for (int dy = -2; dy <= 2 && !near_change; ++dy) {
        for (int dx = -2; dx <= 2 && !near_change; ++dx)
          near_change = label(x + dx, y + dy) != label(x, y);
      }
      if (!near_change) continue;
      const bool drawn = label(x, y);
      const bool cast = coverage.Covers(RayThroughPixel(camera, X_O_C, {x, y}));
      ++a.tested;
      a.covered += drawn;
      a.disagree += drawn != cast;
    }
  }
  std::printf("%d pixels near the outline, %d covered, %d disagree\n", a.tested, a.covered,
              a.disagree);
  return a;
}

// Pinhole rig: the rules are the same up to ties on triangle edges.
TEST(OutlineCoverageTest, MatchesRasterizedMeshOnMustardBottle) {
  const auto model = ts::MustardBottle();
  const ContourMesh contour_mesh(model->surface_mesh());
  const geometry::TriangleMesh& mesh = contour_mesh.mesh;
  const StereoCalibration rig = ts::TestRig();
  for (const Eigen::Isometry3d& X_W_O : ts::PoseSequence(3, 5)) {
    for (const auto& [camera, X_W_C, coverage] :
         {std::tuple{&rig.left, rig.X_W_Cl, &contour_mesh.outline},
          std::tuple{&rig.right, rig.X_W_Cr(), &contour_mesh.outline}}) {
      const Agreement a = CompareNearOutline(mesh, *coverage, *camera, X_W_C.inverse() * X_W_O);
      ASSERT_GT(a.tested, 500);
      // Both answers occur often, so a rule that always says one of them fails.
      EXPECT_GT(a.covered, a.tested / 4);
      EXPECT_LT(a.covered, 3 * a.tested / 4);
      EXPECT_LE(a.disagree, a.tested / 500) << a.disagree << " of " << a.tested;
    }
  }
}

// With distortion the rasterizer joins distorted corners by straight lines; the two rules
// still agree but for pixels within a fraction of a pixel of a triangle edge.
TEST(OutlineCoverageTest, NearlyMatchesRasterizedMeshThroughDistortion) {
  const auto model = ts::MustardBottle();
  const geometry::TriangleMesh& mesh = model->surface_mesh();
  const OutlineCoverage coverage(mesh);
  StereoCalibration rig = ts::TestRig();
  rig.left.distortion = {-0.05, 0.01, 0.0005, -0.0003, 0.0};
  for (const Eigen::Isometry3d& X_W_O : ts::PoseSequence(2, 6)) {
    const Agreement a = CompareNearOutline(mesh, coverage, rig.left, rig.X_W_Cl.inverse() * X_W_O);
    ASSERT_GT(a.tested, 500);
    EXPECT_LE(a.disagree, a.tested / 100) << a.disagree << " of " << a.tested;
  }
}

// A mesh without triangles covers nothing.
TEST(OutlineCoverageTest, EmptyMeshCoversNothing) {
  const OutlineCoverage coverage(geometry::TriangleMesh{});
  EXPECT_FALSE(coverage.Covers({Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ()}));
}

}  // namespace
}  // namespace graspd::vision::detail
