// Tests of mesh_loader.h and mesh_export.h: round trips through every format, and malformed,
// empty, oversized and lying inputs refused with a clear message before or by assimp.
#include "server/geometry/mesh_loader.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "server/geometry/mass_properties.h"
#include "server/geometry/mesh_export.h"
#include "tests/geometry/test_meshes.h"

// assimp 5.2's STL and PLY readers leak the mesh they were filling (1.3 KB) when they throw
// on malformed text; the leak is inside libassimp, so LeakSanitizer is told to ignore it
// there (this function only matters in sanitizer builds).
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libassimp.so\n";
}

namespace graspd::geometry {
namespace {

std::string ErrorOf(std::string_view bytes, MeshFormat format, const MeshLimits& limits = {}) {
  try {
    LoadMeshFromBytes(bytes, format, limits, "upload");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no throw";
}

// "too large" (MeshTooLargeError), "malformed" (any other std::invalid_argument) or "loaded".
std::string RefusalOf(std::string_view bytes, MeshFormat format, const MeshLimits& limits = {}) {
  try {
    LoadMeshFromBytes(bytes, format, limits, "upload");
  } catch (const MeshTooLargeError&) {
    return "too large";
  } catch (const std::invalid_argument&) {
    return "malformed";
  }
  return "loaded";
}

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// A binary STL whose header claims `count` triangles, followed by `body` bytes.
std::string StlHeader(std::uint32_t count, std::size_t body) {
  std::string bytes(80, 'x');
  char c[4];
  std::memcpy(c, &count, 4);
  bytes.append(c, 4);
  bytes.append(body, '\0');
  return bytes;
}

// Every writer's output loads back to the same solid (binary STL to float precision).
TEST(MeshLoader, RoundTripsEveryFormat) {
  const TriangleMesh sphere = testing::UvSphere(0.05, 24, 48);
  const double volume = MeshVolumeIntegrals(sphere).measure;
  const std::vector<std::pair<std::string, MeshFormat>> cases{
      {WriteBinaryStl(sphere), MeshFormat::kStl},
      {WriteAsciiStl(sphere), MeshFormat::kStl},
      {WriteObj(sphere), MeshFormat::kObj},
      {WriteAsciiPly(sphere), MeshFormat::kPly}};
  for (const auto& [bytes, format] : cases) {
    SCOPED_TRACE(std::string(MeshFormatName(format)));
    const ValidatedMesh loaded = LoadMeshFromBytes(bytes, format, {});
    EXPECT_TRUE(loaded.report.closed);
    EXPECT_EQ(loaded.mesh.triangles.size(), sphere.triangles.size());
    EXPECT_EQ(loaded.mesh.vertices.size(), sphere.vertices.size());
    // assimp keeps single-precision floats: 1e-6 relative.
    EXPECT_NEAR(MeshVolumeIntegrals(loaded.mesh).measure, volume, 1e-6 * volume);
  }
}

// OBJ quads are triangulated.
TEST(MeshLoader, TriangulatesPolygons) {
  const std::string quad_cube =
      "v 0 0 0\nv 0.05 0 0\nv 0 0.05 0\nv 0.05 0.05 0\nv 0 0 0.05\nv 0.05 0 0.05\nv 0 0.05 0.05\n"
      "v 0.05 0.05 0.05\nf 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
  const ValidatedMesh cube = LoadMeshFromBytes(quad_cube, MeshFormat::kObj, {});
  EXPECT_EQ(cube.mesh.triangles.size(), 12u);
  EXPECT_NEAR(MeshVolumeIntegrals(cube.mesh).measure, 1.25e-4, 1e-6 * 1.25e-4);  // floats
}

// Zero bytes: refused up front.
TEST(MeshLoader, RefusesEmptyData) {
  EXPECT_TRUE(Contains(ErrorOf("", MeshFormat::kStl), "upload: the mesh data is empty (0 bytes)"));
  const std::string none = ErrorOf(StlHeader(0, 0), MeshFormat::kStl);
  EXPECT_TRUE(Contains(none, "upload: cannot parse the data as stl")) << none;
  EXPECT_TRUE(Contains(none, "no facets")) << none;
}

// A header that claims 10^8 triangles is refused before assimp allocates anything: as
// malformed when its bytes cannot hold them (a lie or a truncation), as too large when they do.
TEST(MeshLoader, RefusesAHugeClaimedTriangleCount) {
  const std::string lie = StlHeader(100'000'000, 100);
  const std::string e = ErrorOf(lie, MeshFormat::kStl);
  EXPECT_TRUE(Contains(e, "claims 100000000 triangles, which need 5000000084 bytes")) << e;
  EXPECT_EQ(RefusalOf(lie, MeshFormat::kStl), "malformed");
  MeshLimits ten;
  ten.max_triangles = 10;
  const std::string eleven = StlHeader(11, 11 * 50);
  EXPECT_TRUE(Contains(ErrorOf(eleven, MeshFormat::kStl, ten),
                       "binary STL has 11 triangles, more than max_triangles = 10"))
      << ErrorOf(eleven, MeshFormat::kStl, ten);
  EXPECT_EQ(RefusalOf(eleven, MeshFormat::kStl, ten), "too large");

  const std::string ply_header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float "
      "y\nproperty float z\nelement face 100000000\nproperty list uchar int vertex_indices\n"
      "end_header\n";
  EXPECT_TRUE(Contains(ErrorOf(ply_header, MeshFormat::kPly), "3 vertices and 100000000 faces"))
      << ErrorOf(ply_header, MeshFormat::kPly);
  EXPECT_EQ(RefusalOf(ply_header, MeshFormat::kPly), "malformed");     // no data follows
  std::string ply_big = ply_header + std::string(9 + 4 * 2000, '\0');  // room for them all
  ply_big.replace(ply_big.find("face 100000000"), 14, "face 2000");
  MeshLimits thousand;
  thousand.max_triangles = 1000;
  EXPECT_EQ(RefusalOf(ply_big, MeshFormat::kPly, thousand), "too large");

  std::string obj;
  for (int i = 0; i < 20; ++i)
    obj += "f 1 2 3\n";
  EXPECT_TRUE(Contains(ErrorOf(obj, MeshFormat::kObj, ten), "20 face lines"));
  EXPECT_EQ(RefusalOf(obj, MeshFormat::kObj, ten), "too large");
}

// Malformed bytes: a truncated binary STL, garbage as PLY, garbage as STL.
TEST(MeshLoader, RefusesMalformedBytes) {
  const std::string truncated = WriteBinaryStl(testing::UnitCube()).substr(0, 84 + 50 * 5);
  const std::string t = ErrorOf(truncated, MeshFormat::kStl);
  EXPECT_TRUE(Contains(t, "claims 12 triangles, which need 684 bytes, but the data has 334")) << t;
  EXPECT_TRUE(Contains(ErrorOf("ply\nthis is not a header", MeshFormat::kPly), "end_header"));
  EXPECT_TRUE(Contains(ErrorOf("hello", MeshFormat::kStl), "too short for a binary STL"));
  const std::string bad_ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
      "end_header\n1\n2\nbanana\n";
  const std::string p = ErrorOf(bad_ply, MeshFormat::kPly);
  EXPECT_TRUE(Contains(p, "upload: ")) << p;
  EXPECT_FALSE(Contains(p, "no throw")) << p;
}

// A mesh with a NaN vertex read from a file is refused by validation.
TEST(MeshLoader, RefusesNanFromAFile) {
  const std::string obj = "v 0 0 0\nv 0.05 0 0\nv 0 nan 0\nf 1 2 3\n";
  const std::string e = ErrorOf(obj, MeshFormat::kObj);
  EXPECT_TRUE(Contains(e, "is not finite")) << e;
}

// Oversized data, unknown formats and missing files are refused.
TEST(MeshLoader, RefusesOversizedUnknownAndMissing) {
  MeshLimits limits;
  limits.max_input_bytes = 100;
  EXPECT_TRUE(Contains(ErrorOf(std::string(200, ' '), MeshFormat::kObj, limits),
                       "more than max_input_bytes = 100"));
  EXPECT_EQ(RefusalOf(std::string(200, ' '), MeshFormat::kObj, limits), "too large");
  try {
    ParseMeshFormat("3ds");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(Contains(e.what(), "unknown mesh format \"3ds\"")) << e.what();
  }
  EXPECT_EQ(ParseMeshFormat(".STL"), MeshFormat::kStl);
  EXPECT_THROW(LoadMeshFromFile("/nonexistent/graspd/mesh.stl", {}), std::invalid_argument);
}

// Files load by extension.
TEST(MeshLoader, LoadsAFileByExtension) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("graspd_geometry_test_" + std::to_string(::getpid()) + ".ply");
  {
    std::ofstream out(path, std::ios::binary);
    out << WriteAsciiPly(testing::BoxMesh(Eigen::Vector3d::Zero(), {0.1, 0.2, 0.3}));
  }
  const ValidatedMesh box = LoadMeshFromFile(path, {});
  std::filesystem::remove(path);
  EXPECT_NEAR(MeshVolumeIntegrals(box.mesh).measure, 0.006, 1e-9);
}

// Unnamed formats are told from the bytes: every writer's output, a binary STL whose free-form
// header starts with "solid", an OBJ after comments; text of no format is refused as such.
TEST(MeshLoader, GuessesTheFormatFromTheBytes) {
  const TriangleMesh cube = testing::UnitCube();
  EXPECT_EQ(GuessMeshFormat(WriteBinaryStl(cube)), MeshFormat::kStl);
  EXPECT_EQ(GuessMeshFormat(WriteAsciiStl(cube)), MeshFormat::kStl);
  EXPECT_EQ(GuessMeshFormat(WriteObj(cube)), MeshFormat::kObj);
  EXPECT_EQ(GuessMeshFormat(WriteAsciiPly(cube)), MeshFormat::kPly);
  std::string solid_header = WriteBinaryStl(cube);
  solid_header.replace(0, 6, "solid ");
  EXPECT_EQ(GuessMeshFormat(solid_header), MeshFormat::kStl);
  EXPECT_EQ(GuessMeshFormat("# exported\n\n  # again\nmtllib a.mtl\nv 0 0 0\n"), MeshFormat::kObj);
  for (const std::string garbage : {"this is not a mesh", "vertex 1 2 3\nface 1 2 3\n", ""}) {
    try {
      GuessMeshFormat(garbage, "upload");
      ADD_FAILURE() << "no throw for '" << garbage << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_TRUE(Contains(e.what(), "upload: cannot tell the mesh format")) << e.what();
      EXPECT_FALSE(Contains(e.what(), "claims")) << e.what();
    }
  }
}

// scale_to_m turns a millimetre file into metres before validation: a 50 mm cube, which is
// 50 m across read as metres (beyond max_extent_m), loads as 0.05 m with 1.25e-4 m^3.
TEST(MeshLoader, ScalesToMetresBeforeValidating) {
  const std::string millimetres =
      WriteBinaryStl(testing::BoxMesh(Eigen::Vector3d::Zero(), Eigen::Vector3d(50, 50, 50)));
  EXPECT_TRUE(Contains(ErrorOf(millimetres, MeshFormat::kStl), "max_extent_m"));
  const ValidatedMesh metres = LoadMeshFromBytes(millimetres, MeshFormat::kStl, {}, "mm", 1e-3);
  EXPECT_NEAR(MeshVolumeIntegrals(metres.mesh).measure, 1.25e-4, 1e-6 * 1.25e-4);
  EXPECT_THROW(LoadMeshFromBytes(millimetres, MeshFormat::kStl, {}, "mm", std::nan("")),
               std::invalid_argument);
  EXPECT_THROW(LoadMeshFromBytes(millimetres, MeshFormat::kStl, {}, "mm", -1.0),
               std::invalid_argument);
}

}  // namespace
}  // namespace graspd::geometry
