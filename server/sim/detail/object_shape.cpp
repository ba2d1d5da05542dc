// graspd/server/sim/detail/object_shape.cpp: hulls, hull reduction and HACD for object shapes.
#include "server/sim/detail/object_shape.h"

#include <HACD/hacdHACD.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>

#include "server/common/strings.h"
#include "server/geometry/sphere_directions.h"

namespace graspd::sim::detail {
namespace {

struct Hull {
  btConvexHullComputer computer;
  explicit Hull(const std::vector<Eigen::Vector3d>& points) {
    if (points.empty()) return;
    computer.compute(points.front().data(), static_cast<int>(sizeof(Eigen::Vector3d)),
                     static_cast<int>(points.size()), 0.0, 0.0);
  }
};

std::vector<Eigen::Vector3d> SupportPoints(const std::vector<Eigen::Vector3d>& hull,
                                           int directions) {
  std::vector<int> chosen;
  chosen.reserve(static_cast<std::size_t>(directions));
  for (int i = 0; i < directions; ++i) {
    const Eigen::Vector3d d = geometry::FibonacciDirection(i, directions);
    int best = 0;
    double best_dot = -std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < hull.size(); ++k) {
      const double dot = d.dot(hull[k]);
      if (dot > best_dot) {
        best_dot = dot;
        best = static_cast<int>(k);
      }
    }
    chosen.push_back(best);
  }
  std::sort(chosen.begin(), chosen.end());
  chosen.erase(std::unique(chosen.begin(), chosen.end()), chosen.end());
  std::vector<Eigen::Vector3d> out;
  out.reserve(chosen.size());
  for (int k : chosen)
    out.push_back(hull[static_cast<std::size_t>(k)]);
  return out;
}

std::mutex& HacdMutex() {
  static std::mutex mutex;
  return mutex;
}

}  // namespace

std::vector<Eigen::Vector3d> ConvexHullVertices(const std::vector<Eigen::Vector3d>& points) {
  Hull hull(points);
  std::vector<Eigen::Vector3d> out;
  out.reserve(static_cast<std::size_t>(hull.computer.vertices.size()));
  for (int i = 0; i < hull.computer.vertices.size(); ++i) {
    out.push_back(FromBt(hull.computer.vertices[i]));
  }
  return out;
}

double ConvexHullVolume(const std::vector<Eigen::Vector3d>& points) {
  Hull hull(points);
  const btConvexHullComputer& c = hull.computer;
  if (c.vertices.size() < 4) return 0.0;
  const btVector3 ref = c.vertices[0];
  double six_volume = 0.0;
  for (int f = 0; f < c.faces.size(); ++f) {
    const btConvexHullComputer::Edge* start = &c.edges[c.faces[f]];
    const btVector3 a = c.vertices[start->getSourceVertex()] - ref;
    const btConvexHullComputer::Edge* e = start->getNextEdgeOfFace();
    while (e->getTargetVertex() != start->getSourceVertex()) {
      const btVector3 b = c.vertices[e->getSourceVertex()] - ref;
      const btVector3 d = c.vertices[e->getTargetVertex()] - ref;
      six_volume += a.dot(b.cross(d));
      e = e->getNextEdgeOfFace();
    }
  }
  return std::abs(six_volume) / 6.0;
}

geometry::TriangleMesh ConvexHullMesh(const std::vector<Eigen::Vector3d>& points) {
  Hull hull(points);
  const btConvexHullComputer& c = hull.computer;
  geometry::TriangleMesh mesh;
  if (c.vertices.size() < 4) return mesh;
  for (int i = 0; i < c.vertices.size(); ++i)
    mesh.vertices.push_back(FromBt(c.vertices[i]));
  double six_volume = 0.0;
  const Eigen::Vector3d& ref = mesh.vertices.front();
  for (int f = 0; f < c.faces.size(); ++f) {
    const btConvexHullComputer::Edge* start = &c.edges[c.faces[f]];
    const int a = start->getSourceVertex();
    const btConvexHullComputer::Edge* e = start->getNextEdgeOfFace();
    while (e->getTargetVertex() != a) {
      const geometry::Triangle t = {a, e->getSourceVertex(), e->getTargetVertex()};
      const Eigen::Vector3d u = mesh.vertices[static_cast<std::size_t>(t[0])] - ref;
      const Eigen::Vector3d v = mesh.vertices[static_cast<std::size_t>(t[1])] - ref;
      const Eigen::Vector3d w = mesh.vertices[static_cast<std::size_t>(t[2])] - ref;
      six_volume += u.dot(v.cross(w));
      mesh.triangles.push_back(t);
      e = e->getNextEdgeOfFace();
    }
  }
  if (six_volume == 0.0) return {};
  if (six_volume < 0.0) {  // the computer's faces turn the other way: make them outward
    for (geometry::Triangle& t : mesh.triangles)
      std::swap(t[1], t[2]);
  }
  return mesh;
}

std::vector<Eigen::Vector3d> ReduceHull(const std::vector<Eigen::Vector3d>& points,
                                        int max_vertices) {
  std::vector<Eigen::Vector3d> hull = ConvexHullVertices(points);
  if (static_cast<int>(hull.size()) <= max_vertices) return hull;
  std::vector<Eigen::Vector3d> best = SupportPoints(hull, max_vertices);
  // Denser direction sets find more distinct vertices; keep the densest that still fits.
  for (int directions = 2 * max_vertices; directions <= 32 * max_vertices; directions *= 2) {
    std::vector<Eigen::Vector3d> next = SupportPoints(hull, directions);
    if (static_cast<int>(next.size()) > max_vertices) break;
    best = std::move(next);
  }
  return best;
}

std::vector<std::vector<Eigen::Vector3d>> DecomposeHacd(const geometry::TriangleMesh& mesh,
                                                        double concavity_m, int max_pieces,
                                                        int max_vertices_per_piece) {
  const geometry::Aabb box = geometry::BoundingBox(mesh);
  const double diagonal = box.diagonal();
  std::vector<std::vector<Eigen::Vector3d>> pieces;
  std::lock_guard<std::mutex> lock(HacdMutex());
  for (int attempt = 0; attempt < 6; ++attempt, concavity_m *= 2.0) {
    // HACD scales the mesh so that its bounding-box diagonal is 2 * scale and measures the
    // concavity in those units; it also overwrites the points it is given.
    std::vector<HACD::Vec3<HACD::Real>> points;
    points.reserve(mesh.vertices.size());
    for (const Eigen::Vector3d& v : mesh.vertices)
      points.emplace_back(v.x(), v.y(), v.z());
    std::vector<HACD::Vec3<long>> triangles;
    triangles.reserve(mesh.triangles.size());
    for (const geometry::Triangle& t : mesh.triangles)
      triangles.emplace_back(t[0], t[1], t[2]);

    HACD::HACD hacd;
    const double scale = hacd.GetScaleFactor();
    hacd.SetPoints(points.data());
    hacd.SetNPoints(points.size());
    hacd.SetTriangles(triangles.data());
    hacd.SetNTriangles(triangles.size());
    hacd.SetCompacityWeight(0.1);
    hacd.SetVolumeWeight(0.0);
    hacd.SetNClusters(1);
    hacd.SetNVerticesPerCH(static_cast<std::size_t>(max_vertices_per_piece));
    hacd.SetConcavity(concavity_m * 2.0 * scale / diagonal);
    hacd.SetAddExtraDistPoints(false);
    hacd.SetAddNeighboursDistPoints(false);
    hacd.SetAddFacesPoints(false);
    hacd.Compute();

    pieces.clear();
    const std::size_t n = hacd.GetNClusters();
    for (std::size_t c = 0; c < n; ++c) {
      std::vector<HACD::Vec3<HACD::Real>> ch_points(hacd.GetNPointsCH(c));
      std::vector<HACD::Vec3<long>> ch_triangles(hacd.GetNTrianglesCH(c));
      if (ch_points.size() < 4) continue;
      hacd.GetCH(c, ch_points.data(), ch_triangles.data());
      std::vector<Eigen::Vector3d> piece;
      piece.reserve(ch_points.size());
      for (const auto& p : ch_points)
        piece.emplace_back(p.X(), p.Y(), p.Z());
      pieces.push_back(std::move(piece));
    }
    if (!pieces.empty() && static_cast<int>(pieces.size()) <= max_pieces) return pieces;
  }
  if (pieces.empty()) throw std::runtime_error("HACD decomposition produced no piece");
  // Still too many: keep the largest pieces by hull volume.
  std::stable_sort(pieces.begin(), pieces.end(), [](const auto& a, const auto& b) {
    return ConvexHullVolume(a) > ConvexHullVolume(b);
  });
  pieces.resize(static_cast<std::size_t>(max_pieces));
  return pieces;
}

std::unique_ptr<btConvexHullShape> MakeHullShape(const std::vector<Eigen::Vector3d>& points,
                                                 double margin_m) {
  auto shape = std::make_unique<btConvexHullShape>();
  for (const Eigen::Vector3d& p : points)
    shape->addPoint(ToBt(p), false);
  shape->recalcLocalAabb();
  shape->setMargin(margin_m);
  return shape;
}

}  // namespace graspd::sim::detail
