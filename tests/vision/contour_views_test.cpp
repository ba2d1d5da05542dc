// Tests of server/vision/detail/contour_views.h: the stored views' contours, seen by the test
// rig's camera at poses between the stored directions, lie on the model's outer outline with
// outward normals, as the exact extraction's do, and keep the requested spacing.
#include "server/vision/detail/contour_views.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "tests/vision/synthetic_sequence.h"

namespace graspd::vision::detail {
namespace {

namespace ts = test_scenes;

constexpr int kDirections = 4000;
constexpr int kPoints = 400;

// The ray through a sub-pixel position (OutlineCoverage's rays go through pixel centres).
PixelRay RayThrough(const CameraIntrinsics& camera, const Eigen::Isometry3d& X_O_C,
                    const Eigen::Vector2d& pixel) {
  const Eigen::Vector2d xy = camera.UndistortPixel(pixel);
  return {X_O_C.translation(), X_O_C.linear() * Eigen::Vector3d(xy.x(), xy.y(), 1.0)};
}

// Share of samples that sit on the outline to within `probe_px`: the ray probe_px outside
// along n misses the model and the ray probe_px inside meets it.
double OnOutlineFraction(const ContourMesh& mesh, const CameraIntrinsics& camera,
                         const Eigen::Isometry3d& X_C_O, const std::vector<ContourSample>& samples,
                         double probe_px) {
  const Eigen::Isometry3d X_O_C = X_C_O.inverse();
  int on = 0;
  for (const ContourSample& s : samples) {
    const bool outside_clear =
        !mesh.outline.Covers(RayThrough(camera, X_O_C, s.u + probe_px * s.n));
    const bool inside_covered =
        mesh.outline.Covers(RayThrough(camera, X_O_C, s.u - probe_px * s.n));
    on += outside_clear && inside_covered;
  }
  return samples.empty() ? 0.0 : static_cast<double>(on) / static_cast<double>(samples.size());
}

struct Model {
  const char* name;
  std::shared_ptr<const geometry::ObjectModel> model;
};

// Poses of the tracking tests: a sequence 0.45-0.75 m away, each also turned by a few degrees
// so the camera's direction falls between stored views. The stored view stands in for the
// exact contour to second order in the angle (contour_views.h): at half a pixel the samples are
// on the outline about as often as the exact extraction's (whose outer test probes whole
// pixels, so on the bottle's scanned folds it too keeps some samples a fraction of a pixel in).
TEST(ContourViewsTest, SamplesLieOnTheOutlineBetweenStoredViews) {
  const StereoCalibration rig = ts::TestRig();
  for (const Model& m :
       {Model{"cylinder", ts::Cylinder()}, Model{"mustard", ts::MustardBottle()}}) {
    const ContourMesh mesh(m.model->surface_mesh());
    const geometry::Aabb& box = m.model->bounding_box();
    const Eigen::Vector3d centre = 0.5 * (box.min_O + box.max_O);
    double radius = 0.0;
    for (const Eigen::Vector3d& v : mesh.mesh.vertices)
      radius = std::max(radius, (v - centre).norm());
    const ContourViews views(mesh, centre, radius, kDirections, kPoints);
    double worst_views = 1.0, worst_exact = 1.0;
    int poses = 0;
    for (const Eigen::Isometry3d& X_W_O : ts::PoseSequence(8, 5)) {
      for (std::uint64_t turn = 0; turn < 3; ++turn) {
        const Eigen::Isometry3d X_C_O =
            rig.X_W_Cl.inverse() * ts::Perturb(X_W_O, 0.0, 0.03 * static_cast<double>(turn), turn);
        std::vector<ContourSample> stored, exact;
        views.Sample(rig.left, X_C_O, 2.0, stored);
        ExtractContour(mesh, rig.left, X_C_O, 2.0, kPoints, exact);
        if (!mesh.convex) KeepOuterContour(mesh, rig.left, X_C_O, exact);
        ASSERT_GT(stored.size(), 100u) << m.name;
        worst_views = std::min(worst_views, OnOutlineFraction(mesh, rig.left, X_C_O, stored, 0.5));
        worst_exact = std::min(worst_exact, OnOutlineFraction(mesh, rig.left, X_C_O, exact, 0.5));
        ++poses;
      }
    }
    std::printf("%s: worst share on the outline within 0.5 px: stored views %.3f, exact %.3f\n",
                m.name, worst_views, worst_exact);
    EXPECT_EQ(poses, 24);
    EXPECT_GE(worst_views, 0.8) << m.name;
    EXPECT_GE(worst_views, worst_exact - 0.03) << m.name;
  }
}

// A camera that sees the object smaller reads every k-th stored point: the samples stay about
// spacing_px apart (the pinhole's pixel spacing scales with 1 / depth), never fewer than
// needed for the fit's 6 degrees of freedom.
// The band search finds the stored direction a full scan finds, for random directions and at
// the poles, the equator and the stored directions themselves (where the band is narrowest).
TEST(ContourViewsTest, NearestDirectionAgreesWithAFullScan) {
  const auto model = ts::Cylinder();
  const ContourMesh mesh(model->surface_mesh());
  for (const int count : {1, 2, 7, 500, kDirections}) {
    const ContourViews views(mesh, Eigen::Vector3d::Zero(), 0.07, count, kPoints);
    const auto full_scan = [&](const Eigen::Vector3d& d) {
      int best = 0;
      for (int k = 1; k < count; ++k) {
        if (views.direction(k).dot(d) > views.direction(best).dot(d)) best = k;
      }
      return best;
    };
    std::vector<Eigen::Vector3d> queries = {Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ(),
                                            Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitY()};
    std::mt19937 rng(7);
    std::normal_distribution<double> gauss;
    for (int i = 0; i < 2000; ++i)
      queries.push_back(Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)).normalized());
    for (int k = 0; k < count; k += std::max(1, count / 50))
      queries.push_back(views.direction(k));
    for (const Eigen::Vector3d& d : queries) {
      const int expected = full_scan(d);
      const int found = views.NearestDirection(d);
      // Equal dot products are equally near; otherwise the very index.
      EXPECT_EQ(views.direction(found).dot(d), views.direction(expected).dot(d))
          << count << " directions, query " << d.transpose() << ": " << found << " vs " << expected;
    }
  }
}

TEST(ContourViewsTest, FarCameraReadsFewerPoints) {
  const StereoCalibration rig = ts::TestRig();
  const auto model = ts::Cylinder();
  const ContourMesh mesh(model->surface_mesh());
  const ContourViews views(mesh, Eigen::Vector3d::Zero(), 0.07, kDirections, kPoints);
  const Eigen::Isometry3d X_W_O = ts::PoseSequence(1, 9)[0];
  Eigen::Isometry3d X_C_O = rig.X_W_Cl.inverse() * X_W_O;
  std::vector<ContourSample> near, far;
  views.Sample(rig.left, X_C_O, 2.0, near);
  X_C_O.translation() *= 3.0;  // same direction, three times as far
  views.Sample(rig.left, X_C_O, 2.0, far);
  ASSERT_GT(near.size(), 100u);
  EXPECT_LT(static_cast<double>(far.size()), 0.5 * static_cast<double>(near.size()));
  EXPECT_GT(far.size(), 20u);
}

}  // namespace
}  // namespace graspd::vision::detail
