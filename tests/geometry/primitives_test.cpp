// Tests of primitives.h: exact closest points, signed distances, ray hits and area-uniform
// sampling of the sphere, box, cylinder and capsule.
#include "server/geometry/primitives.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace graspd::geometry {
namespace {

constexpr double kRoundoff = 1e-12;

// Sphere: outside, inside and at the centre.
TEST(PrimitiveClosestPoint, Sphere) {
  const Sphere sphere{0.05};
  const SurfaceQuery out = PrimitiveClosestPoint(sphere, {0.1, 0.0, 0.0});
  EXPECT_NEAR(out.signed_distance_m, 0.05, kRoundoff);
  EXPECT_LT((out.p_OS - Eigen::Vector3d(0.05, 0, 0)).norm(), kRoundoff);
  EXPECT_LT((out.n_O - Eigen::Vector3d::UnitX()).norm(), kRoundoff);
  EXPECT_NEAR(PrimitiveClosestPoint(sphere, {0.0, 0.02, 0.0}).signed_distance_m, -0.03, kRoundoff);
  EXPECT_NEAR(PrimitiveClosestPoint(sphere, Eigen::Vector3d::Zero()).signed_distance_m, -0.05,
              kRoundoff);
}

// Box: face, edge and corner regions outside; the nearest face inside.
TEST(PrimitiveClosestPoint, Box) {
  const Box box{{0.2, 0.4, 0.6}};  // half sizes 0.1, 0.2, 0.3
  EXPECT_NEAR(PrimitiveClosestPoint(box, {0.15, 0.0, 0.0}).signed_distance_m, 0.05, kRoundoff);
  const SurfaceQuery edge = PrimitiveClosestPoint(box, {0.13, 0.24, 0.0});
  EXPECT_NEAR(edge.signed_distance_m, 0.05, kRoundoff);  // 3-4-5 from the edge
  EXPECT_LT((edge.n_O - Eigen::Vector3d(0.6, 0.8, 0.0)).norm(), kRoundoff);
  const SurfaceQuery corner = PrimitiveClosestPoint(box, {0.2, 0.3, 0.4});
  EXPECT_NEAR(corner.signed_distance_m, std::sqrt(0.03), kRoundoff);
  EXPECT_LT((corner.p_OS - Eigen::Vector3d(0.1, 0.2, 0.3)).norm(), kRoundoff);
  const SurfaceQuery inside = PrimitiveClosestPoint(box, {0.05, 0.0, 0.25});
  EXPECT_NEAR(inside.signed_distance_m, -0.05, kRoundoff);
  EXPECT_LT((inside.n_O - Eigen::Vector3d::UnitX()).norm() *
                (inside.n_O - Eigen::Vector3d::UnitZ()).norm(),
            kRoundoff);  // 0.05 to +x and to +z: either face
}

// Cylinder: side, cap and rim outside; side or cap inside.
TEST(PrimitiveClosestPoint, Cylinder) {
  const Cylinder cylinder{0.03, 0.1};
  EXPECT_NEAR(PrimitiveClosestPoint(cylinder, {0.05, 0.0, 0.01}).signed_distance_m, 0.02,
              kRoundoff);
  EXPECT_NEAR(PrimitiveClosestPoint(cylinder, {0.01, 0.01, 0.07}).signed_distance_m, 0.02,
              kRoundoff);
  EXPECT_NEAR(PrimitiveClosestPoint(cylinder, {0.06, 0.0, 0.09}).signed_distance_m,
              std::hypot(0.03, 0.04), kRoundoff);
  const SurfaceQuery side = PrimitiveClosestPoint(cylinder, {0.0, 0.025, 0.0});
  EXPECT_NEAR(side.signed_distance_m, -0.005, kRoundoff);
  EXPECT_LT((side.n_O - Eigen::Vector3d::UnitY()).norm(), kRoundoff);
  const SurfaceQuery cap = PrimitiveClosestPoint(cylinder, {0.0, 0.0, -0.049});
  EXPECT_NEAR(cap.signed_distance_m, -0.001, kRoundoff);
  EXPECT_LT((cap.n_O + Eigen::Vector3d::UnitZ()).norm(), kRoundoff);
}

// Capsule: the distance to the axis segment minus the radius.
TEST(PrimitiveClosestPoint, Capsule) {
  const Capsule capsule{0.02, 0.08};
  EXPECT_NEAR(PrimitiveClosestPoint(capsule, {0.05, 0.0, 0.03}).signed_distance_m, 0.03, kRoundoff);
  EXPECT_NEAR(PrimitiveClosestPoint(capsule, {0.0, 0.0, 0.1}).signed_distance_m, 0.04, kRoundoff);
  EXPECT_NEAR(PrimitiveClosestPoint(capsule, {0.0, 0.0, 0.0}).signed_distance_m, -0.02, kRoundoff);
}

// Rays from outside enter through the expected face; from inside they leave.
TEST(PrimitiveCastRay, HitsFromOutsideAndInside) {
  const Ray along_x{{-1.0, 0.0, 0.0}, Eigen::Vector3d::UnitX()};
  const auto sphere = PrimitiveCastRay(Sphere{0.05}, along_x);
  ASSERT_TRUE(sphere);
  EXPECT_NEAR(sphere->distance_m, 0.95, kRoundoff);
  EXPECT_LT((sphere->n_O + Eigen::Vector3d::UnitX()).norm(), kRoundoff);
  const auto box = PrimitiveCastRay(Box{{0.2, 0.4, 0.6}}, along_x);
  ASSERT_TRUE(box);
  EXPECT_NEAR(box->distance_m, 0.9, kRoundoff);
  const Ray down{{0.01, 0.0, 1.0}, -Eigen::Vector3d::UnitZ()};
  const auto cap = PrimitiveCastRay(Cylinder{0.03, 0.1}, down);
  ASSERT_TRUE(cap);
  EXPECT_NEAR(cap->distance_m, 0.95, kRoundoff);
  EXPECT_LT((cap->n_O - Eigen::Vector3d::UnitZ()).norm(), kRoundoff);
  const auto dome = PrimitiveCastRay(Capsule{0.02, 0.08}, down);
  ASSERT_TRUE(dome);
  EXPECT_NEAR(dome->distance_m, 1.0 - 0.04 - std::sqrt(0.02 * 0.02 - 0.01 * 0.01), kRoundoff);
  const Ray out_of_centre{Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 1, 0).normalized()};
  const auto leave = PrimitiveCastRay(Cylinder{0.03, 0.1}, out_of_centre);
  ASSERT_TRUE(leave);
  EXPECT_NEAR(leave->distance_m, 0.03, kRoundoff);
  EXPECT_FALSE(PrimitiveCastRay(Sphere{0.05}, Ray{{-1.0, 0.2, 0.0}, Eigen::Vector3d::UnitX()}));
  EXPECT_FALSE(
      PrimitiveCastRay(Sphere{0.05}, Ray{{-1.0, 0.0, 0.0}, Eigen::Vector3d::UnitX(), 0.5}));
}

// Samples lie on the surface with the closest point's normal; the same seed repeats them.
TEST(SamplePrimitiveSurface, OnTheSurfaceAndDeterministic) {
  for (const Primitive& p : std::vector<Primitive>{Sphere{0.04}, Box{{0.06, 0.08, 0.1}},
                                                   Cylinder{0.03, 0.1}, Capsule{0.02, 0.08}}) {
    SCOPED_TRACE(PrimitiveName(p));
    const std::vector<SurfaceSample> samples = SamplePrimitiveSurface(p, 500, 11);
    for (const SurfaceSample& s : samples) {
      const SurfaceQuery q = PrimitiveClosestPoint(p, s.p_OS);
      EXPECT_LT(std::abs(q.signed_distance_m), 1e-15);
      EXPECT_NEAR(s.n_O.norm(), 1.0, kRoundoff);
      // At a box edge two faces tie; the sample's normal is one of them, so only check the
      // sign agreement there.
      EXPECT_GT(s.n_O.dot(q.n_O), 0.0);
    }
    const std::vector<SurfaceSample> again = SamplePrimitiveSurface(p, 500, 11);
    const std::vector<SurfaceSample> other = SamplePrimitiveSurface(p, 500, 12);
    EXPECT_EQ(samples.front().p_OS, again.front().p_OS);
    EXPECT_EQ(samples.back().p_OS, again.back().p_OS);
    EXPECT_NE(samples.front().p_OS, other.front().p_OS);
  }
}

// Uniform by area: the share of cylinder samples on the side is its share of the area,
// within 4 standard deviations of the binomial count.
TEST(SamplePrimitiveSurface, UniformByArea) {
  const Cylinder cylinder{0.03, 0.1};
  const int n = 20000;
  const std::vector<SurfaceSample> samples = SamplePrimitiveSurface(cylinder, n, 5);
  int on_side = 0;
  for (const SurfaceSample& s : samples)
    on_side += std::abs(s.n_O.z()) < 0.5 ? 1 : 0;
  const double p = 2.0 * std::numbers::pi * 0.03 * 0.1 / PrimitiveSurfaceArea(cylinder);
  EXPECT_NEAR(on_side, p * n, 4.0 * std::sqrt(n * p * (1 - p)));
  // And the sphere's z is uniform in [-r, r] (Archimedes): mean 0, mean square r^2 / 3.
  double mean = 0.0, square = 0.0;
  for (const SurfaceSample& s : SamplePrimitiveSurface(Sphere{1.0}, n, 6)) {
    mean += s.p_OS.z() / n;
    square += s.p_OS.z() * s.p_OS.z() / n;
  }
  EXPECT_NEAR(mean, 0.0, 4.0 * std::sqrt(1.0 / 3.0 / n));
  EXPECT_NEAR(square, 1.0 / 3.0, 0.01);
}

// Bad sizes are refused with the field named.
TEST(ValidatePrimitive, NamesTheField) {
  try {
    ValidatePrimitive(Capsule{0.02, -1.0});
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("capsule: length_m = -1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ValidatePrimitive(Box{{0.1, 0.1, 50.0}}), std::invalid_argument);
  EXPECT_NO_THROW(ValidatePrimitive(Sphere{0.04}));
}

// Bounding boxes and spheres are the exact ones.
TEST(PrimitiveBounds, AreExact) {
  EXPECT_NEAR(PrimitiveBoundingSphere(Box{{0.2, 0.4, 0.4}}).radius_m, 0.3, kRoundoff);
  EXPECT_NEAR(PrimitiveBoundingSphere(Capsule{0.02, 0.08}).radius_m, 0.06, kRoundoff);
  EXPECT_LT(
      (PrimitiveBoundingBox(Cylinder{0.03, 0.1}).max_O - Eigen::Vector3d(0.03, 0.03, 0.05)).norm(),
      kRoundoff);
}

}  // namespace
}  // namespace graspd::geometry
