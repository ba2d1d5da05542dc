// graspd/server/geometry/mesh.h: an indexed triangle mesh and its elementary measures.
//
// What. Vertex positions p_OV (object frame O, metres) and triangles as three vertex indices.
// A validated mesh (mesh_validation.h) is closed, edge-manifold and consistently oriented:
// each triangle's vertices run counter-clockwise seen from outside, so the right-hand normal
// (b - a) x (c - a) points out of the solid. A raw mesh (straight from a file) promises
// nothing beyond valid indices.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "server/geometry/geometry_types.h"

namespace graspd::geometry {

using Triangle = std::array<std::int32_t, 3>;

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;  // p_OV, metres
  std::vector<Triangle> triangles;        // indices into vertices

  std::size_t triangle_count() const { return triangles.size(); }
  const Eigen::Vector3d& corner(std::size_t triangle, int k) const {
    return vertices[static_cast<std::size_t>(triangles[triangle][static_cast<std::size_t>(k)])];
  }
};

// (b - a) x (c - a): twice the area times the unit normal.
Eigen::Vector3d TriangleAreaVector(const TriangleMesh& mesh, std::size_t triangle);
// Area of one triangle (m^2).
double TriangleArea(const TriangleMesh& mesh, std::size_t triangle);
// Unit right-hand normal; zero for a zero-area triangle.
Eigen::Vector3d TriangleNormal(const TriangleMesh& mesh, std::size_t triangle);
// Total area (m^2).
double SurfaceArea(const TriangleMesh& mesh);
// Box of the vertices that some triangle uses.
Aabb BoundingBox(const TriangleMesh& mesh);

}  // namespace graspd::geometry
