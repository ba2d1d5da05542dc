// graspd/server/vision/detail/contour.cpp
#include "server/vision/detail/contour.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "server/vision/detail/rasterizer.h"

namespace graspd::vision::detail {

ContourMesh::ContourMesh(geometry::TriangleMesh m) : mesh(std::move(m)) {
  std::map<std::pair<int, int>, std::size_t> index;
  face_normals.resize(mesh.triangles.size());
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    face_normals[f] = geometry::TriangleNormal(mesh, f);
    const auto& t = mesh.triangles[f];
    for (int k = 0; k < 3; ++k) {
      const int a = t[static_cast<std::size_t>(k)];
      const int b = t[static_cast<std::size_t>((k + 1) % 3)];
      const int c = t[static_cast<std::size_t>((k + 2) % 3)];
      const std::pair<int, int> key{std::min(a, b), std::max(a, b)};
      auto [it, inserted] = index.try_emplace(key, edge_vertices.size());
      if (inserted) {
        edge_vertices.push_back({key.first, key.second});
        edge_faces.push_back({static_cast<int>(f), -1});
        edge_opposite.push_back({c, -1});
      } else {
        edge_faces[it->second][1] = static_cast<int>(f);
        edge_opposite[it->second][1] = c;
      }
    }
  }
  // Convex iff every vertex lies behind every face plane (tolerance relative to the size).
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300);
  Eigen::Vector3d hi = -lo;
  for (const Eigen::Vector3d& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const double tolerance = 1e-6 * (hi - lo).norm();
  convex = true;
  for (std::size_t f = 0; f < mesh.triangles.size() && convex; ++f) {
    const Eigen::Vector3d& n = face_normals[f];
    if (n.squaredNorm() == 0.0) continue;
    const double offset = n.dot(mesh.corner(f, 0));
    for (const Eigen::Vector3d& v : mesh.vertices) {
      if (n.dot(v) - offset > tolerance) {
        convex = false;
        break;
      }
    }
  }
}

void ExtractContour(const ContourMesh& cm, const CameraIntrinsics& camera,
                    const Eigen::Isometry3d& X_C_O, double spacing_px, int max_points,
                    std::vector<ContourSample>& out, const std::vector<char>* allowed_vertices) {
  out.clear();
  const Eigen::Vector3d c_O = X_C_O.inverse().translation();
  const std::size_t faces = cm.mesh.triangles.size();
  thread_local std::vector<signed char> toward;
  toward.resize(faces);
  for (std::size_t f = 0; f < faces; ++f) {
    toward[f] = cm.face_normals[f].dot(c_O - cm.mesh.corner(f, 0)) > 0.0 ? 1 : 0;
  }
  struct Edge {
    Eigen::Vector3d a, b;  // in O
    Eigen::Vector2d ua, ub;
    Eigen::Vector2d w;  // projection of the toward face's third vertex
    double length_px;
    int index;
  };
  thread_local std::vector<Edge> edges;
  edges.clear();
  double total_px = 0.0;
  for (std::size_t e = 0; e < cm.edge_vertices.size(); ++e) {
    const auto& faces_e = cm.edge_faces[e];
    int front = -1;
    if (faces_e[1] < 0) {
      if (toward[static_cast<std::size_t>(faces_e[0])] != 0) front = 0;
    } else if (toward[static_cast<std::size_t>(faces_e[0])] !=
               toward[static_cast<std::size_t>(faces_e[1])]) {
      front = toward[static_cast<std::size_t>(faces_e[0])] != 0 ? 0 : 1;
    }
    if (front < 0) continue;
    if (allowed_vertices != nullptr &&
        (*allowed_vertices)[static_cast<std::size_t>(cm.edge_vertices[e][0])] == 0 &&
        (*allowed_vertices)[static_cast<std::size_t>(cm.edge_vertices[e][1])] == 0) {
      continue;
    }
    const Eigen::Vector3d& a = cm.mesh.vertices[static_cast<std::size_t>(cm.edge_vertices[e][0])];
    const Eigen::Vector3d& b = cm.mesh.vertices[static_cast<std::size_t>(cm.edge_vertices[e][1])];
    const Eigen::Vector3d& w = cm.mesh.vertices[static_cast<std::size_t>(
        cm.edge_opposite[e][static_cast<std::size_t>(front)])];
    const auto ua = camera.Project(X_C_O * a);
    const auto ub = camera.Project(X_C_O * b);
    const auto uw = camera.Project(X_C_O * w);
    if (!ua || !ub || !uw) continue;
    const double length = (*ub - *ua).norm();
    if (!(length > 1e-9)) continue;
    edges.push_back({a, b, *ua, *ub, *uw, length, static_cast<int>(e)});
    total_px += length;
  }
  if (edges.empty()) return;
  const double spacing = std::max(spacing_px, total_px / std::max(1, max_points));
  // Samples at evenly spaced arc length along the whole contour, carried across edges, so
  // short edges (fine tessellations) do not each get a sample of their own.
  double carry = 0.5 * spacing;
  for (const Edge& edge : edges) {
    const Eigen::Vector2d d = (edge.ub - edge.ua) / edge.length_px;
    Eigen::Vector2d n(d.y(), -d.x());
    if (n.dot(edge.w - edge.ua) > 0.0) n = -n;
    double s = carry;
    while (s < edge.length_px) {
      const double t = s / edge.length_px;
      const Eigen::Vector3d p = edge.a + t * (edge.b - edge.a);
      // Project the 3-D point (not the 2-D interpolation) so it matches the residual's model.
      const auto u = camera.Project(X_C_O * p);
      if (u) out.push_back({edge.index, p, *u, n});
      s += spacing;
    }
    carry = s - edge.length_px;
  }
}

void FlagContourNeighbourhood(const ContourMesh& cm, const std::vector<ContourSample>& samples,
                              int rings, std::vector<char>& flags) {
  flags.assign(cm.mesh.vertices.size(), 0);
  for (const ContourSample& s : samples) {
    for (int v : cm.edge_vertices[static_cast<std::size_t>(s.edge)])
      flags[static_cast<std::size_t>(v)] = 1;
  }
  std::vector<char> next;
  for (int ring = 0; ring < rings; ++ring) {
    next = flags;
    for (const auto& [a, b] : cm.edge_vertices) {
      if (flags[static_cast<std::size_t>(a)] != 0 || flags[static_cast<std::size_t>(b)] != 0) {
        next[static_cast<std::size_t>(a)] = next[static_cast<std::size_t>(b)] = 1;
      }
    }
    flags.swap(next);
  }
}

void KeepOuterContour(const ContourMesh& cm, const CameraIntrinsics& camera,
                      const Eigen::Isometry3d& X_C_O, std::vector<ContourSample>& samples) {
  constexpr double kOutside_px = 1.5;
  constexpr int kPad = 4;
  if (samples.empty()) return;
  double u0 = 1e300, v0 = 1e300, u1 = -1e300, v1 = -1e300;
  for (const ContourSample& s : samples) {
    u0 = std::min(u0, s.u.x());
    v0 = std::min(v0, s.u.y());
    u1 = std::max(u1, s.u.x());
    v1 = std::max(v1, s.u.y());
  }
  const int x0 = static_cast<int>(std::floor(u0)) - kPad;
  const int y0 = static_cast<int>(std::floor(v0)) - kPad;
  const int w = static_cast<int>(std::ceil(u1)) + kPad - x0 + 1;
  const int h = static_cast<int>(std::ceil(v1)) + kPad - y0 + 1;
  thread_local LabelGrid grid;
  thread_local std::vector<Eigen::Vector3d> vertices_C;
  grid.Reset(w, h);
  vertices_C.resize(cm.mesh.vertices.size());
  for (std::size_t i = 0; i < vertices_C.size(); ++i)
    vertices_C[i] = X_C_O * cm.mesh.vertices[i];
  RasterizeMesh(cm.mesh, vertices_C, camera, {1.0, Eigen::Vector2d(-x0, -y0)}, 1, grid);
  std::size_t kept = 0;
  for (const ContourSample& s : samples) {
    const Eigen::Vector2d q = s.u + kOutside_px * s.n;
    const int x = static_cast<int>(std::lround(q.x())) - x0;
    const int y = static_cast<int>(std::lround(q.y())) - y0;
    const bool covered =
        x >= 0 && y >= 0 && x < w && y < h && grid.label[static_cast<std::size_t>(y * w + x)] != 0;
    if (!covered) samples[kept++] = s;
  }
  samples.resize(kept);
}

}  // namespace graspd::vision::detail
