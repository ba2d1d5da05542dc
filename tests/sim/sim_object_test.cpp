// Tests of server/sim/sim_object.h: body frames, mass properties and collision shapes of
// primitives and meshes.
#include "server/sim/sim_object.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "server/geometry/mesh_object.h"
#include "server/geometry/primitive_object.h"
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

// An open surface has no mass, so it cannot be simulated; bad options name their field.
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

}  // namespace
}  // namespace graspd::sim
