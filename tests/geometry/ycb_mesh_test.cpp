// The 16 YCB meshes of ../shared/datasets/ycb: each loads, is closed (or repaired), and has a
// plausible size, volume, centroid and density from the masses of the dataset's README.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <string>

#include "server/geometry/mesh_object.h"
#include "tests/support/oracle.h"

namespace graspd::geometry {
namespace {

struct YcbObject {
  double mass_kg;
  Eigen::Vector3d extent_m;  // bounding box, from the README
};

// The README's table (masses in grams there) and bounding-box extents.
const std::map<std::string, YcbObject>& Objects() {
  static const std::map<std::string, YcbObject> objects{
      {"banana", {0.066, {0.109, 0.178, 0.037}}},
      {"chips_can", {0.205, {0.084, 0.086, 0.241}}},
      {"cracker_box", {0.411, {0.072, 0.164, 0.214}}},
      {"foam_brick", {0.028, {0.053, 0.078, 0.051}}},
      {"gelatin_box", {0.097, {0.089, 0.101, 0.030}}},
      {"hammer", {0.665, {0.182, 0.333, 0.033}}},
      {"master_chef_can", {0.414, {0.102, 0.102, 0.140}}},
      {"medium_clamp", {0.059, {0.089, 0.077, 0.026}}},
      {"mustard_bottle", {0.603, {0.097, 0.067, 0.191}}},
      {"pear", {0.049, {0.067, 0.100, 0.066}}},
      {"potted_meat_can", {0.370, {0.102, 0.060, 0.084}}},
      {"power_drill", {0.895, {0.184, 0.188, 0.057}}},
      {"scissors", {0.082, {0.096, 0.202, 0.016}}},
      {"strawberry", {0.018, {0.045, 0.045, 0.046}}},
      {"tennis_ball", {0.058, {0.067, 0.067, 0.067}}},
      {"tomato_soup_can", {0.349, {0.068, 0.068, 0.102}}},
  };
  return objects;
}

// The README rounds extents to 1 mm.
constexpr double kExtentTolerance_m = 1.5e-3;
// Real objects: foam (150 kg/m^3) to solid metal parts are far apart, but every YCB object
// here is between a hollow can and a full bottle.
constexpr double kMinDensity_kg_m3 = 100.0;
constexpr double kMaxDensity_kg_m3 = 3000.0;

std::filesystem::path YcbDir() {
  return graspd::testing::DatasetsDir() / "ycb";
}

class YcbMesh : public ::testing::TestWithParam<std::string> {};

// Loads, validates (with the default limits) and checks size, closure, volume and mass.
TEST_P(YcbMesh, LoadsClosedWithPlausibleMassProperties) {
  const std::filesystem::path path = YcbDir() / GetParam() / "nontextured.stl";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "no dataset at " << path;
  const YcbObject& expected = Objects().at(GetParam());

  const auto object = LoadMeshObjectFromFile(path);
  const MeshRepairReport& report = object->repair_report();
  SCOPED_TRACE(GetParam() + ": " + report.Summary());
  EXPECT_TRUE(report.closed);
  EXPECT_TRUE(object->is_closed());
  EXPECT_GE(report.input_triangles, 40000u);

  const Aabb& box = object->bounding_box();
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(box.extent()[k], expected.extent_m[k], kExtentTolerance_m) << "axis " << k;
  }
  const double volume = object->volume_m3();
  EXPECT_GT(volume, 0.05 * box.extent().prod());
  EXPECT_LT(volume, box.extent().prod());
  EXPECT_TRUE(box.Contains(object->centre_of_mass()));
  EXPECT_TRUE(box.Contains(object->paper_centre()));

  const MassProperties mass = object->MassFromTotalMass(expected.mass_kg);
  EXPECT_DOUBLE_EQ(mass.mass_kg, expected.mass_kg);
  const double density = expected.mass_kg / volume;
  EXPECT_GT(density, kMinDensity_kg_m3);
  EXPECT_LT(density, kMaxDensity_kg_m3);
  // The inertia is positive definite and obeys the triangle inequality of principal moments.
  const Eigen::Vector3d moments = object->principal_axes().moments;
  EXPECT_GT(moments.minCoeff(), 0.0);
  EXPECT_LE(moments[2], moments[0] + moments[1] + 1e-15);
  EXPECT_LE(object->planning_mesh().triangles.size(), 4096u);
  EXPECT_GE(object->planning_mesh().triangles.size(), 1000u);
}

INSTANTIATE_TEST_SUITE_P(AllSixteen, YcbMesh,
                         ::testing::Values("banana", "chips_can", "cracker_box", "foam_brick",
                                           "gelatin_box", "hammer", "master_chef_can",
                                           "medium_clamp", "mustard_bottle", "pear",
                                           "potted_meat_can", "power_drill", "scissors",
                                           "strawberry", "tennis_ball", "tomato_soup_can"));

// Samples of a YCB mesh lie on it, and distances are signed: the centre of mass of the tennis
// ball is inside, a point beyond its bounding sphere outside.
TEST(YcbMeshQueries, SamplesLieOnTheSurfaceAndSignsAreRight) {
  const std::filesystem::path path = YcbDir() / "tennis_ball" / "nontextured.stl";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "no dataset at " << path;
  const auto ball = LoadMeshObjectFromFile(path);
  for (const SurfaceSample& s : ball->SampleSurface({.count = 200, .seed = 7})) {
    EXPECT_LT(std::abs(ball->SignedDistance(s.p_OS)), 1e-9);
  }
  EXPECT_LT(ball->SignedDistance(ball->centre_of_mass()), -0.025);
  const BoundingSphere& sphere = ball->bounding_sphere();
  EXPECT_GT(ball->SignedDistance(sphere.p_OC + Eigen::Vector3d(0, 0, 2 * sphere.radius_m)), 0.0);
}

}  // namespace
}  // namespace graspd::geometry
