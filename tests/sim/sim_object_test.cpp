// Tests of server/sim/sim_object.h: body frames, mass properties and collision shapes of
// primitives and meshes.
#include "server/sim/sim_object.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "server/geometry/mesh_object.h"
#include "server/geometry/parametric_object.h"
#include "server/geometry/primitive_object.h"
#include "server/geometry/surface_library.h"
#include "tests/support/oracle.h"

namespace graspd::sim {
namespace {

constexpr double kTight = 1e-12;

std::shared_ptr<const geometry::MeshObject> Ycb(const std::string& name) {
  const std::filesystem::path path =
      graspd::testing::DatasetsDir() / "ycb" / name / "nontextured.stl";
  if (!std::filesystem::exists(path)) return nullptr;
  return geometry::LoadMeshObjectFromFile(path);
}

// A primitive keeps its own frame (B = O, centred) and an exact Bullet shape.
TEST(SimObjectTest, PrimitiveIsExactInItsOwnFrame) {
  const auto cylinder = geometry::PrimitiveObject::Create(geometry::Cylinder{0.035, 0.12});
  SimObjectOptions options;
  options.mass_kg = 0.3;
  const auto object = SimObject::Create(cylinder, options);
  EXPECT_TRUE(object->X_OB().isApprox(Eigen::Isometry3d::Identity(), kTight));
  EXPECT_DOUBLE_EQ(object->mass_kg(), 0.3);
  // I_zz = m r^2 / 2, I_xx = m (3 r^2 + L^2) / 12 for a solid cylinder.
  EXPECT_NEAR(object->inertia_B().z(), 0.3 * 0.035 * 0.035 / 2.0, 1e-9);
  EXPECT_NEAR(object->inertia_B().x(), 0.3 * (3 * 0.035 * 0.035 + 0.12 * 0.12) / 12.0, 1e-9);
  EXPECT_EQ(object->collision_description(), "cylinder (exact)");
  EXPECT_EQ(object->piece_count(), 1);
}

// Bad input is refused and bad options name their field.
TEST(SimObjectTest, RejectsBadInput) {
  EXPECT_THROW((void)SimObject::Create(nullptr), std::invalid_argument);
  SimObjectOptions options;
  options.margin_m = 0.005;
  try {
    (void)SimObject::Create(geometry::PrimitiveObject::Create(geometry::Sphere{0.04}), options);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("margin_m"), std::string::npos) << e.what();
  }
}

// A YCB mesh gets its principal-axes body frame at the centre of mass and a bounded hull.
TEST(SimObjectTest, MustardBottleHull) {
  const auto mesh = Ycb("mustard_bottle");
  if (mesh == nullptr)
    GTEST_SKIP() << "YCB dataset not found under " << graspd::testing::DatasetsDir();
  SimObjectOptions options;
  options.mass_kg = 0.603;
  options.mesh_collision = MeshCollision::kConvexHull;
  const auto object = SimObject::Create(mesh, options);
  const Eigen::Vector3d com = mesh->centre_of_mass();
  EXPECT_LT((object->X_OB().translation() - com).norm(), 1e-9);
  EXPECT_LT(
      (object->X_OB().linear().transpose() * object->X_OB().linear() - Eigen::Matrix3d::Identity())
          .norm(),
      1e-9);
  EXPECT_LE(object->hull_vertex_count(), options.max_hull_vertices);
  EXPECT_GT(object->hull_vertex_count(), 20);
  EXPECT_GT(object->convexity(), 0.8);
  EXPECT_LE(object->convexity(), 1.0);
}

// A markedly non-convex mesh is decomposed in kAuto mode, within the piece budget.
TEST(SimObjectTest, PowerDrillIsDecomposed) {
  const auto mesh = Ycb("power_drill");
  if (mesh == nullptr) GTEST_SKIP() << "YCB dataset not found";
  SimObjectOptions options;
  options.mass_kg = 0.895;
  const auto object = SimObject::Create(mesh, options);
  EXPECT_LT(object->convexity(), options.auto_convexity_threshold);
  EXPECT_GT(object->piece_count(), 1) << object->collision_description();
  EXPECT_LE(object->piece_count(), options.max_pieces);
}

// A saddle z = x^2 - y^2 over [-1, 1]^2 (scaled to 5 cm): open, curved both ways, not convex.
class Saddle final : public geometry::ParametricSurface {
 public:
  Saddle() : ParametricSurface("saddle", geometry::SurfaceTraits{}) {}
  Eigen::Vector3d Position(double s, double t) const override {
    const double x = 2.0 * s - 1.0, y = 2.0 * t - 1.0;
    return 0.05 * Eigen::Vector3d(x, y, x * x - y * y);
  }
};

// The paper's Table 1 cylinder (radius 1, height 1, open): its 1 rad arc is simulated as the
// circular segment it bounds with its chord, the whole tube as the solid cylinder with its caps
// implied - volumes and centres of mass in closed form, within the tessellation's chord error.
TEST(SimObjectTest, OpenCylinderSurfacesBecomeTheirHulls) {
  const auto arc = geometry::ParametricObject::Create(
      geometry::MakeTableOneCylinder(geometry::TableOneMapping::kPaperTable1));
  const SolidSupport arc_solid = SimulationSolid(*arc);
  ASSERT_TRUE(arc_solid.simulable) << arc_solid.description;
  EXPECT_TRUE(arc_solid.approximated);
  // Segment of angle a = 1 rad: area (a - sin a) / 2, centroid 4 sin^3(a/2) / (3 (a - sin a))
  // from the axis along the bisector.
  const double a = 1.0;
  EXPECT_NEAR(arc_solid.volume_m3, 0.5 * (a - std::sin(a)), 2e-3 * arc_solid.volume_m3);
  SimObjectOptions options;
  options.mass_kg = 2.0;
  const auto arc_object = SimObject::Create(arc, options);
  EXPECT_TRUE(arc_object->approximated_solid());
  EXPECT_NE(arc_object->collision_description().find("open surface"), std::string::npos);
  const double d = 4.0 * std::pow(std::sin(0.5 * a), 3) / (3.0 * (a - std::sin(a)));
  const Eigen::Vector3d centroid(d * std::cos(0.5 * a), d * std::sin(0.5 * a), 0.5);
  EXPECT_LT((arc_object->mass_properties().p_OCm - centroid).norm(), 2e-3);
  EXPECT_DOUBLE_EQ(arc_object->mass_kg(), 2.0);

  const auto tube = geometry::ParametricObject::Create(
      geometry::MakeTableOneCylinder(geometry::TableOneMapping::kFullSurface));
  const SolidSupport tube_solid = SimulationSolid(*tube);
  ASSERT_TRUE(tube_solid.simulable) << tube_solid.description;
  EXPECT_NEAR(tube_solid.volume_m3, std::numbers::pi, 0.01 * std::numbers::pi);
  const auto tube_object = SimObject::Create(tube, options);
  // On the axis, half-way up (within the hull computer's rounding, ~1e-5 of the size).
  EXPECT_LT((tube_object->mass_properties().p_OCm - Eigen::Vector3d(0, 0, 0.5)).norm(), 1e-4);
  // I_zz = m r^2 / 2 of the solid cylinder (the hull's polygon is a little inside the circle).
  EXPECT_NEAR(tube_object->inertia_B().maxCoeff(), 0.5 * 2.0, 0.02);
}

// No faithful solid: the particle and the plane enclose nothing, and the hull of a saddle would
// fill space the surface does not bound. Closed objects are themselves.
TEST(SimObjectTest, NoSolidWithoutAFaithfulHull) {
  for (const auto& surface : {geometry::MakeTableOneParticle(), geometry::MakeTableOnePlane()}) {
    const auto object = geometry::ParametricObject::Create(surface);
    const SolidSupport solid = SimulationSolid(*object);
    EXPECT_FALSE(solid.simulable) << object->name();
    EXPECT_THROW((void)SimObject::Create(object), std::invalid_argument) << object->name();
  }
  const auto saddle = geometry::ParametricObject::Create(std::make_shared<Saddle>());
  const SolidSupport solid = SimulationSolid(*saddle);
  EXPECT_FALSE(solid.simulable);
  EXPECT_NE(solid.description.find("not convex"), std::string::npos) << solid.description;
  try {
    (void)SimObject::Create(saddle);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("not convex"), std::string::npos) << e.what();
  }
  const SolidSupport sphere =
      SimulationSolid(*geometry::PrimitiveObject::Create(geometry::Sphere{0.04}));
  EXPECT_TRUE(sphere.simulable);
  EXPECT_FALSE(sphere.approximated);
}

}  // namespace
}  // namespace graspd::sim
