// Tests of server/vision/synthetic_renderer.h: coverage, noise and the hand.
#include "server/vision/synthetic_renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "server/geometry/primitive_object.h"
#include "tests/vision/synthetic_sequence.h"

namespace graspd::vision {
namespace {

namespace ts = test_scenes;

double MaskArea_px(const Image& mask) {
  double area = 0.0;
  for (std::uint8_t v : mask.data)
    area += v / 255.0;
  return area;
}

// A sphere straight ahead projects to a disk of radius f r / sqrt(d^2 - r^2); the supersampled
// coverage sums to its area within the tessellation's and the sampling's share.
TEST(SyntheticRendererTest, CoverageSumsToTheProjectedArea) {
  const StereoCalibration rig =
      MakeParallelStereoRig(640, 480, 600.0, 0.12, Eigen::Isometry3d::Identity());
  const SyntheticStereoRenderer renderer(rig, {.supersampling = 8});
  const double r = 0.05, d = 0.6;
  Scene scene;
  scene.object = geometry::PrimitiveObject::Create(
      geometry::Sphere{.radius_m = r}, {.tessellation_cells = 128, .planning_cells = 16});
  scene.X_W_O.translation() = Eigen::Vector3d(0.0, 0.0, d);
  const Image mask = renderer.RenderObjectMask(rig.left, rig.X_W_Cl, scene);
  const double radius_px = 600.0 * r / std::sqrt(d * d - r * r);
  const double expected = M_PI * radius_px * radius_px;
  // A 128-cell polygon inscribed in the outline loses about (2 pi^2 / 3) / 128^2 of the area.
  constexpr double kAreaTolerance = 2e-3;
  EXPECT_NEAR(MaskArea_px(mask) / expected, 1.0, kAreaTolerance);
}

// The same seed gives the same noisy image; another seed another one.
TEST(SyntheticRendererTest, NoiseIsSeeded) {
  const SyntheticStereoRenderer renderer(ts::TestRig(), {.noise_stddev = 2.0});
  const Scene scene{ts::Cylinder(), ts::PoseSequence(1, 1)[0], {}};
  const StereoImages a = renderer.Render(scene, 5);
  const StereoImages b = renderer.Render(scene, 5);
  const StereoImages c = renderer.Render(scene, 6);
  EXPECT_EQ(a.left.data, b.left.data);
  EXPECT_NE(a.left.data, c.left.data);
  EXPECT_NE(a.left.data, a.right.data);
}

// The hand in front of the object hides part of it (its colour appears, the object's shrinks).
TEST(SyntheticRendererTest, HandOccludesTheObject) {
  const StereoCalibration rig = ts::TestRig();
  const SyntheticStereoRenderer renderer(rig, {.supersampling = 2});
  Scene scene{ts::Cylinder(), ts::PoseSequence(1, 2)[0], {}};
  const Image alone = renderer.Render(scene).left;
  HandPose hand;
  hand.model = std::make_shared<const hand::BarrettHandModel>(hand::BarrettHandModel::Builtin());
  // The palm between the camera and the object, facing the object.
  const Eigen::Vector3d p_W = scene.X_W_O.translation();
  const Eigen::Vector3d c_W = rig.X_W_Cl.translation();
  hand.X_W_H.linear() =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), (p_W - c_W).normalized())
          .toRotationMatrix();
  hand.X_W_H.translation() = c_W + 0.6 * (p_W - c_W);
  scene.hand = hand;
  const Image occluded = renderer.Render(scene).left;
  const auto count = [](const Image& image, std::uint8_t b, std::uint8_t g) {
    int n = 0;
    for (int y = 0; y < image.height; ++y) {
      for (int x = 0; x < image.width; ++x)
        n += image.at(x, y, 0) == b && image.at(x, y, 1) == g;
    }
    return n;
  };
  EXPECT_GT(count(occluded, 90, 90), 100);
  EXPECT_LT(count(occluded, 40, 60), count(alone, 40, 60));
}

// Out-of-range options are refused at construction.
TEST(SyntheticRendererTest, ValidatesOptions) {
  EXPECT_THROW(SyntheticStereoRenderer(ts::TestRig(), {.supersampling = 0}), std::invalid_argument);
  EXPECT_THROW(SyntheticStereoRenderer(ts::TestRig(), {.noise_stddev = -1.0}),
               std::invalid_argument);
}

}  // namespace
}  // namespace graspd::vision
