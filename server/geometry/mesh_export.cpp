#include "server/geometry/mesh_export.h"

#include <cstdint>
#include <cstdio>
#include <cstring>

namespace graspd::geometry {
namespace {

void AppendFloat(std::string& out, double value) {
  const float f = static_cast<float>(value);
  char bytes[4];
  std::memcpy(bytes, &f, 4);
  out.append(bytes, 4);
}

// "x y z" with `digits` significant digits each.
std::string Triple(const Eigen::Vector3d& p, int digits) {
  char buffer[128];
  std::snprintf(buffer, sizeof buffer, "%.*g %.*g %.*g", digits, p.x(), digits, p.y(), digits,
                p.z());
  return buffer;
}

}  // namespace

std::string WriteBinaryStl(const TriangleMesh& mesh) {
  std::string out(80, '\0');
  std::memcpy(out.data(), "graspd binary STL", 17);
  const auto count = static_cast<std::uint32_t>(mesh.triangles.size());
  char count_bytes[4];
  std::memcpy(count_bytes, &count, 4);
  out.append(count_bytes, 4);
  out.reserve(84 + 50 * mesh.triangles.size());
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const Eigen::Vector3d n = TriangleNormal(mesh, i);
    for (int k = 0; k < 3; ++k)
      AppendFloat(out, n[k]);
    for (int c = 0; c < 3; ++c) {
      for (int k = 0; k < 3; ++k)
        AppendFloat(out, mesh.corner(i, c)[k]);
    }
    out.append(2, '\0');  // attribute byte count
  }
  return out;
}

std::string WriteAsciiStl(const TriangleMesh& mesh) {
  std::string out = "solid graspd\n";
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const Eigen::Vector3d n = TriangleNormal(mesh, i);
    out += "facet normal " + Triple(n, 9) + "\n outer loop\n";
    for (int c = 0; c < 3; ++c) {
      out += "  vertex " + Triple(mesh.corner(i, c), 17) + "\n";
    }
    out += " endloop\nendfacet\n";
  }
  out += "endsolid graspd\n";
  return out;
}

std::string WriteObj(const TriangleMesh& mesh) {
  std::string out = "# graspd\n";
  for (const Eigen::Vector3d& p : mesh.vertices) {
    out += "v " + Triple(p, 17) + "\n";
  }
  for (const Triangle& t : mesh.triangles) {
    out += "f " + std::to_string(t[0] + 1) + " " + std::to_string(t[1] + 1) + " " +
           std::to_string(t[2] + 1) + "\n";
  }
  return out;
}

std::string WriteAsciiPly(const TriangleMesh& mesh) {
  std::string out = "ply\nformat ascii 1.0\ncomment graspd\nelement vertex " +
                    std::to_string(mesh.vertices.size()) +
                    "\nproperty double x\nproperty double y\nproperty double z\nelement face " +
                    std::to_string(mesh.triangles.size()) +
                    "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const Eigen::Vector3d& p : mesh.vertices) {
    out += Triple(p, 17) + "\n";
  }
  for (const Triangle& t : mesh.triangles) {
    out += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) +
           "\n";
  }
  return out;
}

}  // namespace graspd::geometry
