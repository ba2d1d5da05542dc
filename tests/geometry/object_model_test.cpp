// Tests of the ObjectModel kinds (parametric_object.h, mesh_object.h, primitive_object.h):
// the same sphere built three ways answers the same; sampling is deterministic and on the
// surface; distances are signed; open surfaces and particles behave as documented.
#include "server/geometry/object_model.h"

#include <gtest/gtest.h>

#include <numbers>

#include "server/geometry/expression_surface.h"
#include "server/geometry/mesh_object.h"
#include "server/geometry/parametric_object.h"
#include "server/geometry/primitive_object.h"
#include "server/geometry/seeded_random.h"
#include "server/geometry/surface_library.h"
#include "tests/geometry/test_meshes.h"

namespace graspd::geometry {
namespace {

constexpr double kRadius = 0.04;
constexpr double kPi = std::numbers::pi;

std::vector<std::shared_ptr<const ObjectModel>> ThreeSpheres() {
  MeshLimits limits;
  return {ParametricObject::Create(MakeSphereSurface({kRadius})),
          PrimitiveObject::Create(Sphere{kRadius}),
          MeshObject::Create(ValidateAndRepairMesh(testing::UvSphere(kRadius, 96, 192), limits),
                             "uv sphere")};
}

// Volume, centre of mass, paper centre, area and bounds of one sphere, three ways. The mesh's
// chords lose (pi / 96)^2 / 2 ~ 5e-4 of the radius; 2e-3 relative covers it.
TEST(ObjectModel, SphereBuiltThreeWaysAgrees) {
  const double volume = 4.0 / 3.0 * kPi * kRadius * kRadius * kRadius;
  for (const auto& object : ThreeSpheres()) {
    SCOPED_TRACE(object->name());
    EXPECT_TRUE(object->is_closed());
    EXPECT_NEAR(object->volume_m3(), volume, 2e-3 * volume);
    EXPECT_NEAR(object->surface_area_m2(), 4 * kPi * kRadius * kRadius,
                2e-3 * 4 * kPi * kRadius * kRadius);
    EXPECT_LT(object->centre_of_mass().norm(), 1e-9);
    EXPECT_LT(object->paper_centre().norm(), 1e-9);
    EXPECT_NEAR(object->bounding_sphere().radius_m, kRadius, 2e-3 * kRadius);
    EXPECT_NEAR(object->bounding_box().extent().maxCoeff(), 2 * kRadius, 2e-3 * kRadius);
    const MassProperties m = object->MassFromTotalMass(0.058);
    EXPECT_NEAR(m.I_Cm_O(0, 0), 0.4 * 0.058 * kRadius * kRadius, 3e-3 * m.I_Cm_O(0, 0));
    EXPECT_FALSE(object->surface_mesh().triangles.empty());
    EXPECT_LE(object->planning_mesh().triangles.size(), 4096u);
  }
}

// Samples: on the surface (distance ~ 0), unit normals equal to the closest-point normal,
// the same for the same seed and different for another.
TEST(ObjectModel, SamplesAreOnTheSurfaceAndDeterministic) {
  for (const auto& object : ThreeSpheres()) {
    SCOPED_TRACE(object->name());
    const std::vector<SurfaceSample> samples = object->SampleSurface({.count = 300, .seed = 4});
    ASSERT_EQ(samples.size(), 300u);
    for (const SurfaceSample& s : samples) {
      const SurfaceQuery q = object->ClosestPoint(s.p_OS);
      EXPECT_LT(std::abs(q.signed_distance_m), 1e-10);
      EXPECT_NEAR(s.n_O.norm(), 1.0, 1e-12);
      EXPECT_GT(s.n_O.dot(q.n_O), 0.999);
      EXPECT_GT(s.n_O.dot(s.p_OS.normalized()), 0.99);  // outward
    }
    const auto again = object->SampleSurface({.count = 300, .seed = 4});
    const auto other = object->SampleSurface({.count = 300, .seed = 5});
    EXPECT_EQ(samples[17].p_OS, again[17].p_OS);
    EXPECT_NE(samples[17].p_OS, other[17].p_OS);
  }
}

// Area-uniform sampling of the parametric sphere: z is uniform on [-r, r] (Archimedes),
// despite the parameter grid crowding the poles.
TEST(ObjectModel, ParametricSamplingIsUniformByArea) {
  const auto sphere = ParametricObject::Create(MakeSphereSurface({1.0}));
  const int n = 20000;
  double square = 0.0;
  int top_tenth = 0;
  for (const SurfaceSample& s : sphere->SampleSurface({.count = n, .seed = 2})) {
    square += s.p_OS.z() * s.p_OS.z() / n;
    top_tenth += s.p_OS.z() > 0.8 ? 1 : 0;
  }
  EXPECT_NEAR(square, 1.0 / 3.0, 0.01);
  EXPECT_NEAR(top_tenth, 0.1 * n, 4.0 * std::sqrt(0.09 * n));
}

// The parameter grid is fixed: ceil(sqrt(count))^2 cell centres, the same every call.
TEST(ObjectModel, ParameterGridIsFixed) {
  const auto box = PrimitiveObject::Create(Box{{0.06, 0.08, 0.1}});
  const auto grid = box->SampleSurface({.count = 50, .method = SamplingMethod::kParameterGrid});
  ASSERT_EQ(grid.size(), 64u);
  EXPECT_DOUBLE_EQ(grid[0].s, 1.0 / 16.0);
  EXPECT_DOUBLE_EQ(grid[9].t, 1.5 / 8.0);
  const auto mesh = MeshObject::Create(ValidateAndRepairMesh(testing::UnitCube(), {}), "cube");
  try {
    mesh->SampleSurface({.count = 10, .method = SamplingMethod::kParameterGrid});
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no (s, t) parameters"), std::string::npos);
  }
  EXPECT_THROW(mesh->SampleSurface({.count = 0}), std::invalid_argument);
}

// Signed distances from random points agree with |q| - r for all three (the mesh within its
// chord error), and rays from outside hit at r.
TEST(ObjectModel, SignedDistancesAndRaysAgree) {
  SeededRandom random(8);
  const auto objects = ThreeSpheres();
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Vector3d q(random.Uniform(-0.1, 0.1), random.Uniform(-0.1, 0.1),
                            random.Uniform(-0.1, 0.1));
    const double exact = q.norm() - kRadius;
    EXPECT_NEAR(objects[0]->SignedDistance(q), exact, 1e-12);
    EXPECT_NEAR(objects[1]->SignedDistance(q), exact, 1e-12);
    EXPECT_NEAR(objects[2]->SignedDistance(q), exact, 5e-4 * kRadius);
    const Ray ray{q.normalized() * 0.2, -q.normalized()};
    for (const auto& object : objects) {
      const auto hit = object->CastRay(ray);
      ASSERT_TRUE(hit) << object->name();
      EXPECT_NEAR(hit->distance_m, 0.2 - kRadius, object == objects[2] ? 5e-4 * kRadius : 1e-10);
      EXPECT_GT(hit->n_O.dot(q.normalized()), 0.99);
    }
  }
  EXPECT_THROW(objects[0]->CastRay(Ray{Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 1, 0)}),
               std::invalid_argument);
}

// Parametric closest points refine onto the exact surface: on a box (edges, corners) and in
// the cup's cavity, which is outside the material (positive distance).
TEST(ObjectModel, ParametricClosestPointsAreExact) {
  const auto box = ParametricObject::Create(MakeBoxSurface({{0.06, 0.08, 0.1}}));
  const Primitive exact_box = Box{{0.06, 0.08, 0.1}};
  SeededRandom random(12);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d q(random.Uniform(-0.08, 0.08), random.Uniform(-0.08, 0.08),
                            random.Uniform(-0.08, 0.08));
    EXPECT_NEAR(box->SignedDistance(q), PrimitiveClosestPoint(exact_box, q).signed_distance_m, 1e-9)
        << q.transpose();
  }
  const auto cup = ParametricObject::Create(MakeCupSurface());
  EXPECT_GT(cup->SignedDistance({0.0, 0.0, 0.05}), 0.02);   // in the cavity
  EXPECT_LT(cup->SignedDistance({0.036, 0.0, 0.05}), 0.0);  // inside the wall
  EXPECT_GT(cup->SignedDistance({0.1, 0.0, 0.05}), 0.0);    // outside
  EXPECT_TRUE(cup->bounding_box().Contains(cup->centre_of_mass()));
}

// An open surface has no volume or mass (clear error), and uses its surface centroid.
TEST(ObjectModel, OpenSurfaceHasNoMass) {
  const auto plane = ParametricObject::Create(MakeTableOnePlane());
  EXPECT_FALSE(plane->is_closed());
  EXPECT_EQ(plane->volume_m3(), 0.0);
  try {
    plane->MassFromDensity(1000.0);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("is an open surface: it has no volume or mass"),
              std::string::npos);
  }
  EXPECT_THROW(plane->centre_of_mass(), std::invalid_argument);
  EXPECT_LT((plane->reference_centre() - Eigen::Vector3d(0.5, 0.5, 5.5)).norm(), 1e-12);
  EXPECT_LT((plane->paper_centre() - Eigen::Vector3d(0.5, 0.5, 5.5)).norm(), 1e-12);
  // Above the plane (on its normal's side, +z) is positive.
  EXPECT_GT(plane->SignedDistance({0.5, 0.5, 7.0}), 0.0);
  EXPECT_LT(plane->SignedDistance({0.5, 0.5, 4.0}), 0.0);
}

// The paper's literal cylinder keeps its parameter-space centre, which is off the axis.
TEST(ObjectModel, PaperCylinderCentre) {
  const auto paper = ParametricObject::Create(MakeTableOneCylinder(TableOneMapping::kPaperTable1));
  EXPECT_LT((paper->paper_centre() - Eigen::Vector3d(std::sin(1.0), 1 - std::cos(1.0), 0.5)).norm(),
            1e-12);
  EXPECT_FALSE(paper->is_closed());
}

// The particle: one point, no area, no normal.
TEST(ObjectModel, ParticleIsAPoint) {
  const auto particle = ParametricObject::Create(MakeTableOneParticle());
  EXPECT_EQ(particle->surface_area_m2(), 0.0);
  EXPECT_LT((particle->paper_centre() - Eigen::Vector3d(3, 4, 5)).norm(), 1e-12);
  EXPECT_LT((particle->reference_centre() - Eigen::Vector3d(3, 4, 5)).norm(), 1e-12);
  EXPECT_NEAR(particle->SignedDistance({3, 4, 6}), 1.0, 1e-12);
  for (const SurfaceSample& s : particle->SampleSurface({.count = 5})) {
    EXPECT_EQ(s.p_OS, Eigen::Vector3d(3, 4, 5));
    EXPECT_EQ(s.n_O, Eigen::Vector3d::Zero());
  }
  EXPECT_FALSE(particle->CastRay(Ray{}));
  EXPECT_EQ(particle->bounding_sphere().radius_m, 0.0);
}

// The paper's centre differs from the centre of mass where the parametrisation is uneven:
// a cone's Cm is the arc-length mean of its profile, its centre of mass at h / 4.
TEST(ObjectModel, PaperCentreIsNotTheCentreOfMass) {
  const auto cone = ParametricObject::Create(MakeConeSurface({0.04, 0.08}));
  EXPECT_NEAR(cone->centre_of_mass().z(), 0.02, 1e-12);
  // By hand: s walks the base (length 0.04, z = 0) then the slant (length sqrt(0.04^2 +
  // 0.08^2), z rising to 0.08 linearly): mean z = slant share * 0.04.
  const double base = 0.04, slant = std::hypot(0.04, 0.08);
  EXPECT_NEAR(cone->paper_centre().z(), slant / (base + slant) * 0.04, 1e-12);
}

// Principal axes: L_p (the smallest moment, column 0) is the long axis of a box and of a
// capsule.
TEST(ObjectModel, PrincipalAxesFindTheLongAxis) {
  const auto box = PrimitiveObject::Create(Box{{0.3, 0.1, 0.05}});
  EXPECT_NEAR(std::abs(box->principal_axes().R_OP.col(0).x()), 1.0, 1e-12);
  const auto capsule = ParametricObject::Create(MakeCapsuleSurface({0.02, 0.1}));
  EXPECT_NEAR(std::abs(capsule->principal_axes().R_OP.col(0).z()), 1.0, 1e-9);
}

// Expression surfaces become objects too, and a surface that is NaN off the validation grid
// is refused when the object computes its integrals.
TEST(ObjectModel, ExpressionObjects) {
  ExpressionSurfaceSpec torus;
  torus.hx = "(R + r*cos(2*pi*s))*cos(2*pi*t)";
  torus.hy = "(R + r*cos(2*pi*s))*sin(2*pi*t)";
  torus.hz = "r*sin(2*pi*s)";
  torus.parameters = {{"R", 0.05}, {"r", 0.015}};
  const auto object =
      ParametricObject::Create(ExpressionSurface::Create(torus), {.quadrature = {16, 6}});
  EXPECT_NEAR(object->volume_m3(), 2 * kPi * kPi * 0.05 * 0.015 * 0.015, 1e-9);
  // NaN only for |s - 0.52| < 0.01, between the validation grid's lines at 1/2 and 9/16 (the
  // expression's scattered points find it, so they are off here: the object must find it too).
  ExpressionSurfaceSpec hidden;
  hidden.hx = "s + 0*sqrt((s - 0.52)^2 - 0.0001)";
  hidden.hy = "t";
  hidden.hz = "s*t";
  try {
    ParametricObject::Create(ExpressionSurface::Create(hidden, {.scattered_points = 0}));
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("is not finite at (s, t)"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace graspd::geometry
