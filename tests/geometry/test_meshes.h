// graspd/tests/geometry/test_meshes.h: small meshes built by hand for the geometry tests.
//
// Written independently of the library's tessellator so that tests of validation, loading and
// mass properties do not depend on the code they check.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "server/geometry/mesh.h"

namespace graspd::geometry::testing {

// An axis-aligned box [lo, hi] as 12 outward triangles on 8 shared vertices.
inline TriangleMesh BoxMesh(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) {
    m.vertices.emplace_back((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(),
                            (i & 4) ? hi.z() : lo.z());
  }
  // Each face as two triangles, counter-clockwise seen from outside.
  m.triangles = {{0, 2, 3}, {0, 3, 1},   // z = lo
                 {4, 5, 7}, {4, 7, 6},   // z = hi
                 {0, 1, 5}, {0, 5, 4},   // y = lo
                 {2, 6, 7}, {2, 7, 3},   // y = hi
                 {0, 4, 6}, {0, 6, 2},   // x = lo
                 {1, 3, 7}, {1, 7, 5}};  // x = hi
  return m;
}

inline TriangleMesh UnitCube() {
  return BoxMesh(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones());
}

// The same triangles with every corner its own vertex, as an STL file stores them.
inline TriangleMesh Unindexed(const TriangleMesh& mesh) {
  TriangleMesh out;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const auto base = static_cast<std::int32_t>(out.vertices.size());
    for (int k = 0; k < 3; ++k)
      out.vertices.push_back(mesh.corner(i, k));
    out.triangles.push_back({base, base + 1, base + 2});
  }
  return out;
}

// A UV sphere of radius r with n_lat bands and n_lon sectors, built as a closed, outward,
// indexed mesh with single pole vertices.
inline TriangleMesh UvSphere(double r, int n_lat, int n_lon) {
  TriangleMesh m;
  const double pi = 3.14159265358979323846;
  m.vertices.emplace_back(0, 0, -r);  // south pole: 0
  for (int i = 1; i < n_lat; ++i) {
    const double polar = pi - pi * i / n_lat;
    for (int j = 0; j < n_lon; ++j) {
      const double az = 2 * pi * j / n_lon;
      m.vertices.emplace_back(r * std::sin(polar) * std::cos(az),
                              r * std::sin(polar) * std::sin(az), r * std::cos(polar));
    }
  }
  m.vertices.emplace_back(0, 0, r);  // north pole
  const auto north = static_cast<std::int32_t>(m.vertices.size() - 1);
  auto ring = [n_lon](int i, int j) { return 1 + (i - 1) * n_lon + ((j % n_lon) + n_lon) % n_lon; };
  for (int j = 0; j < n_lon; ++j)
    m.triangles.push_back({0, ring(1, j + 1), ring(1, j)});
  for (int i = 1; i + 1 < n_lat; ++i) {
    for (int j = 0; j < n_lon; ++j) {
      m.triangles.push_back({ring(i, j), ring(i, j + 1), ring(i + 1, j + 1)});
      m.triangles.push_back({ring(i, j), ring(i + 1, j + 1), ring(i + 1, j)});
    }
  }
  for (int j = 0; j < n_lon; ++j) {
    m.triangles.push_back({ring(n_lat - 1, j), ring(n_lat - 1, j + 1), north});
  }
  return m;
}

}  // namespace graspd::geometry::testing
