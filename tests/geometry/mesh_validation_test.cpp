// Tests of mesh_validation.h: each problem a mesh can have is either repaired (and reported)
// or refused with a message naming it.
#include "server/geometry/mesh_validation.h"

#include <gtest/gtest.h>

#include "server/geometry/mass_properties.h"
#include "tests/geometry/test_meshes.h"

namespace graspd::geometry {
namespace {

using testing::BoxMesh;
using testing::Unindexed;
using testing::UnitCube;

constexpr double kRoundoff = 1e-12;
// A 5 cm cube: inside every default limit.
TriangleMesh SmallCube() {
  return BoxMesh(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(0.05));
}

std::string ErrorOf(const TriangleMesh& mesh, const MeshLimits& limits = {}) {
  try {
    ValidateAndRepairMesh(mesh, limits, "test mesh");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no throw";
}

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// A clean mesh passes unchanged and says so.
TEST(ValidateAndRepairMesh, CleanMeshNeedsNoRepair) {
  const ValidatedMesh out = ValidateAndRepairMesh(SmallCube(), {});
  EXPECT_TRUE(out.report.closed);
  EXPECT_FALSE(out.report.repaired());
  EXPECT_EQ(out.report.Summary(), "no repairs");
  EXPECT_EQ(out.mesh.triangles.size(), 12u);
  EXPECT_NEAR(MeshVolumeIntegrals(out.mesh).measure, 1.25e-4, kRoundoff);
}

// STL-style soup: every corner its own vertex; welding restores 8 vertices.
TEST(ValidateAndRepairMesh, WeldsAnUnindexedSoup) {
  const ValidatedMesh out = ValidateAndRepairMesh(Unindexed(SmallCube()), {});
  EXPECT_EQ(out.mesh.vertices.size(), 8u);
  EXPECT_EQ(out.report.welded_vertices, 28u);
  EXPECT_TRUE(Contains(out.report.Summary(), "welded 28 vertices")) << out.report.Summary();
  EXPECT_TRUE(out.report.closed);
}

// Vertices a little apart (within the tolerance) are welded; beyond it they are not.
TEST(ValidateAndRepairMesh, WeldToleranceIsHonoured) {
  TriangleMesh soup = Unindexed(SmallCube());
  for (std::size_t i = 0; i < soup.vertices.size(); ++i) {
    soup.vertices[i] += Eigen::Vector3d::Constant(1e-8 * static_cast<double>(i % 3));
  }
  EXPECT_TRUE(ValidateAndRepairMesh(soup, {}).report.closed);  // 1e-7 default
  MeshLimits exact;
  exact.weld_tolerance_m = 0.0;
  exact.fill_holes = false;
  EXPECT_TRUE(Contains(ErrorOf(soup, exact), "the mesh is open"));
}

// A NaN coordinate cannot be repaired.
TEST(ValidateAndRepairMesh, RefusesNanVertices) {
  TriangleMesh mesh = SmallCube();
  mesh.vertices[3].y() = std::nan("");
  const std::string e = ErrorOf(mesh);
  EXPECT_TRUE(Contains(e, "test mesh: vertex 3 is not finite")) << e;
  EXPECT_TRUE(Contains(e, "nan")) << e;
  mesh.vertices[3].y() = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(Contains(ErrorOf(mesh), "vertex 3 is not finite"));
}

// No triangles: refused.
TEST(ValidateAndRepairMesh, RefusesAnEmptyMesh) {
  EXPECT_TRUE(Contains(ErrorOf(TriangleMesh{}), "test mesh: the mesh has no triangles"));
  TriangleMesh degenerate;
  degenerate.vertices = {Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX() * 0.01};
  degenerate.triangles = {{0, 0, 1}};
  EXPECT_TRUE(Contains(ErrorOf(degenerate), "no triangles are left"));
}

// An open box (one face missing) is refused when filling is off, and repaired when on.
TEST(ValidateAndRepairMesh, OpenMeshRefusedOrFilled) {
  TriangleMesh open = SmallCube();
  open.triangles.erase(open.triangles.begin(), open.triangles.begin() + 2);  // the z = 0 face
  MeshLimits no_fill;
  no_fill.fill_holes = false;
  const std::string e = ErrorOf(open, no_fill);
  EXPECT_TRUE(Contains(e, "the mesh is open: 4 boundary edges in 1 hole")) << e;
  EXPECT_TRUE(Contains(e, "fill_holes = false")) << e;
  EXPECT_TRUE(Contains(e, "require_closed = false")) << e;

  const ValidatedMesh filled = ValidateAndRepairMesh(open, {});
  EXPECT_TRUE(filled.report.closed);
  EXPECT_EQ(filled.report.holes_filled, 1u);
  EXPECT_TRUE(Contains(filled.report.Summary(), "filled 1 hole with 2 triangles"))
      << filled.report.Summary();
  EXPECT_NEAR(MeshVolumeIntegrals(filled.mesh).measure, 1.25e-4, kRoundoff);

  no_fill.require_closed = false;
  const ValidatedMesh kept = ValidateAndRepairMesh(open, no_fill);
  EXPECT_FALSE(kept.report.closed);
  EXPECT_EQ(kept.report.boundary_edges, 4u);
}

// A hole larger than max_hole_edges stays open and is refused, naming the limit.
TEST(ValidateAndRepairMesh, LargeHoleIsRefused) {
  TriangleMesh open = testing::UvSphere(0.05, 16, 64);
  // Drop the south cap: a 64-edge hole.
  open.triangles.erase(open.triangles.begin(), open.triangles.begin() + 64);
  MeshLimits limits;
  limits.max_hole_edges = 32;
  const std::string e = ErrorOf(open, limits);
  EXPECT_TRUE(Contains(e, "1 hole (the largest has 64 edges)")) << e;
  EXPECT_TRUE(Contains(e, "max_hole_edges = 32")) << e;
  limits.max_hole_edges = 64;
  const ValidatedMesh filled = ValidateAndRepairMesh(open, limits);
  EXPECT_TRUE(filled.report.closed);
  // The cap's 64 triangles met at the pole; ear clipping closes the flat ring with 62.
  EXPECT_EQ(filled.report.hole_triangles_added, 62u);
}

// A mesh a kilometre wide, and one in millimetres, are refused with the limit (and a hint).
TEST(ValidateAndRepairMesh, AbsurdSizesAreRefused) {
  const std::string km = ErrorOf(BoxMesh(Eigen::Vector3d::Zero(), {1000.0, 1.0, 1.0}));
  EXPECT_TRUE(Contains(km, "the mesh is 1000 m across")) << km;
  EXPECT_TRUE(Contains(km, "max_extent_m = 5 m")) << km;
  const std::string mm = ErrorOf(BoxMesh(Eigen::Vector3d::Zero(), {60.0, 40.0, 20.0}));
  EXPECT_TRUE(Contains(mm, "is it in millimetres?")) << mm;
  const std::string tiny = ErrorOf(BoxMesh(Eigen::Vector3d::Zero(), {1e-4, 1e-4, 1e-4}));
  EXPECT_TRUE(Contains(tiny, "less than min_extent_m = 0.001 m")) << tiny;
}

// More triangles than the limit: refused before any work.
TEST(ValidateAndRepairMesh, TooManyTrianglesAreRefused) {
  MeshLimits limits;
  limits.max_triangles = 10;
  EXPECT_TRUE(Contains(ErrorOf(SmallCube(), limits),
                       "the mesh has 12 triangles, more than max_triangles = 10"));
}

// Indices past the vertex array: refused.
TEST(ValidateAndRepairMesh, BadIndicesAreRefused) {
  TriangleMesh mesh = SmallCube();
  mesh.triangles[5][1] = 99;
  EXPECT_TRUE(Contains(ErrorOf(mesh), "triangle 5 refers to vertex 99 but there are 8 vertices"));
}

// Degenerate triangles, duplicates and opposite coincident pairs are removed and counted.
TEST(ValidateAndRepairMesh, RemovesDegenerateAndDuplicateTriangles) {
  TriangleMesh mesh = SmallCube();
  mesh.triangles.push_back({0, 0, 5});          // degenerate
  mesh.triangles.push_back(mesh.triangles[3]);  // duplicate
  mesh.triangles.push_back({1, 2, 4});          // a fin: this ...
  mesh.triangles.push_back({1, 4, 2});          // ... and its reverse
  const ValidatedMesh out = ValidateAndRepairMesh(mesh, {});
  EXPECT_EQ(out.report.degenerate_triangles_removed, 1u);
  EXPECT_EQ(out.report.duplicate_triangles_removed, 1u);
  EXPECT_EQ(out.report.opposite_pairs_removed, 1u);
  EXPECT_EQ(out.mesh.triangles.size(), 12u);
  EXPECT_TRUE(out.report.closed);
  const std::string summary = out.report.Summary();
  EXPECT_TRUE(Contains(summary, "removed 1 degenerate triangle (a repeated vertex)")) << summary;
  EXPECT_TRUE(Contains(summary, "zero-thickness fins")) << summary;
}

// A flipped triangle is turned back; an inside-out mesh is reversed as a whole.
TEST(ValidateAndRepairMesh, FixesOrientation) {
  TriangleMesh one_flipped = SmallCube();
  std::swap(one_flipped.triangles[7][1], one_flipped.triangles[7][2]);
  const ValidatedMesh fixed = ValidateAndRepairMesh(one_flipped, {});
  EXPECT_EQ(fixed.report.triangles_flipped, 1u);
  EXPECT_NEAR(MeshVolumeIntegrals(fixed.mesh).measure, 1.25e-4, kRoundoff);

  TriangleMesh inside_out = SmallCube();
  for (Triangle& t : inside_out.triangles)
    std::swap(t[1], t[2]);
  const ValidatedMesh reversed = ValidateAndRepairMesh(inside_out, {});
  EXPECT_EQ(reversed.report.components_reversed, 1u);
  EXPECT_TRUE(
      Contains(reversed.report.Summary(), "reversed 1 component whose normals pointed inward"));
  EXPECT_NEAR(MeshVolumeIntegrals(reversed.mesh).measure, 1.25e-4, kRoundoff);
}

// Three triangles on one edge: refused as non-manifold, with the edge's position.
TEST(ValidateAndRepairMesh, RefusesNonManifoldEdges) {
  TriangleMesh mesh = SmallCube();
  mesh.vertices.emplace_back(0.025, -0.05, 0.0);
  mesh.triangles.push_back({0, 1, 8});  // a flap on the cube's edge 0-1
  const std::string e = ErrorOf(mesh);
  EXPECT_TRUE(Contains(e, "1 edge shared by more than two triangles (non-manifold)")) << e;
  EXPECT_TRUE(Contains(e, "(0, 0, 0) - (0.05, 0, 0) has 3 triangles")) << e;
}

// Two cubes touching at one corner are kept, with a pinch-vertex warning.
TEST(ValidateAndRepairMesh, WarnsAboutPinchVertices) {
  TriangleMesh a = SmallCube();
  const TriangleMesh b = BoxMesh(Eigen::Vector3d::Constant(0.05), Eigen::Vector3d::Constant(0.1));
  const auto offset = static_cast<std::int32_t>(a.vertices.size());
  a.vertices.insert(a.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (const Triangle& t : b.triangles)
    a.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  const ValidatedMesh out = ValidateAndRepairMesh(a, {});
  EXPECT_EQ(out.report.pinch_vertices, 1u);
  EXPECT_EQ(out.report.components, 2u);  // touching at a vertex, not across an edge
  EXPECT_TRUE(Contains(out.report.Summary(), "kept 1 pinch vertex")) << out.report.Summary();
  EXPECT_NEAR(MeshVolumeIntegrals(out.mesh).measure, 2.5e-4, kRoundoff);
}

// A Moebius strip cannot be oriented.
TEST(ValidateAndRepairMesh, RefusesNonOrientableSurfaces) {
  TriangleMesh strip;
  const int n = 12;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * 3.14159265358979 * i / n;
    for (const double w : {-0.01, 0.01}) {
      strip.vertices.emplace_back((0.05 + w * std::cos(a / 2)) * std::cos(a),
                                  (0.05 + w * std::cos(a / 2)) * std::sin(a), w * std::sin(a / 2));
    }
  }
  for (int i = 0; i < n; ++i) {
    const int a0 = 2 * i, a1 = 2 * i + 1;
    // The last band joins the first with the sides swapped: the half twist.
    const int b0 = i + 1 < n ? 2 * (i + 1) : 1, b1 = i + 1 < n ? 2 * (i + 1) + 1 : 0;
    strip.triangles.push_back({a0, b0, b1});
    strip.triangles.push_back({a0, b1, a1});
  }
  MeshLimits limits;
  limits.require_closed = false;
  EXPECT_TRUE(Contains(ErrorOf(strip, limits), "not orientable"));
}

// Unusable limits are refused, naming the field.
TEST(MeshLimits, CheckNamesTheField) {
  MeshLimits limits;
  limits.max_extent_m = -1.0;
  EXPECT_TRUE(Contains(ErrorOf(SmallCube(), limits), "MeshLimits.max_extent_m = -1"));
}

}  // namespace
}  // namespace graspd::geometry
