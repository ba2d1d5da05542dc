#include "server/geometry/mesh.h"

namespace graspd::geometry {

Eigen::Vector3d TriangleAreaVector(const TriangleMesh& mesh, std::size_t triangle) {
  const Eigen::Vector3d& a = mesh.corner(triangle, 0);
  return (mesh.corner(triangle, 1) - a).cross(mesh.corner(triangle, 2) - a);
}

double TriangleArea(const TriangleMesh& mesh, std::size_t triangle) {
  return 0.5 * TriangleAreaVector(mesh, triangle).norm();
}

Eigen::Vector3d TriangleNormal(const TriangleMesh& mesh, std::size_t triangle) {
  const Eigen::Vector3d n = TriangleAreaVector(mesh, triangle);
  const double length = n.norm();
  return length > 0.0 ? Eigen::Vector3d(n / length) : Eigen::Vector3d::Zero();
}

double SurfaceArea(const TriangleMesh& mesh) {
  double area = 0.0;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
    area += TriangleArea(mesh, i);
  return area;
}

Aabb BoundingBox(const TriangleMesh& mesh) {
  Aabb box;
  for (const Triangle& tri : mesh.triangles) {
    for (const std::int32_t v : tri)
      box.Extend(mesh.vertices[static_cast<std::size_t>(v)]);
  }
  return box;
}

}  // namespace graspd::geometry
