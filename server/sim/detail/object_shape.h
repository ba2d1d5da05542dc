// graspd/server/sim/detail/object_shape.h: Bullet collision shapes of an object, and the
// convex-geometry helpers that build them (hulls, hull reduction, HACD decomposition).
//
// Internal to server/sim (includes Bullet). Points are in the body frame B, metres.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "server/geometry/mesh.h"
#include "server/sim/detail/bullet.h"

namespace graspd::sim::detail {

// Owns a root shape (used by the rigid body) and any children of a compound.
class ObjectShape {
 public:
  ObjectShape(std::unique_ptr<btCollisionShape> root,
              std::vector<std::unique_ptr<btCollisionShape>> children, int pieces, int vertices)
      : children_(std::move(children)),
        root_(std::move(root)),
        pieces_(pieces),
        vertices_(vertices) {}
  btCollisionShape* root() const { return root_.get(); }
  int pieces() const { return pieces_; }
  int vertices() const { return vertices_; }

 private:
  // Children outlive the compound that points at them.
  std::vector<std::unique_ptr<btCollisionShape>> children_;
  std::unique_ptr<btCollisionShape> root_;
  int pieces_ = 1;
  int vertices_ = 0;
};

// The vertices of the convex hull of `points` (btConvexHullComputer), in a fixed order.
std::vector<Eigen::Vector3d> ConvexHullVertices(const std::vector<Eigen::Vector3d>& points);
// Volume of the convex hull of `points` (m^3).
double ConvexHullVolume(const std::vector<Eigen::Vector3d>& points);
// The convex hull of `points` as a closed triangle mesh (faces fanned), outward-oriented;
// empty when the hull is flat or has fewer than four vertices.
geometry::TriangleMesh ConvexHullMesh(const std::vector<Eigen::Vector3d>& points);
// At most max_vertices points of the hull of `points`: the hull itself when small enough,
// else the support points along the densest Fibonacci set of directions that yields no more
// than max_vertices distinct points. Deterministic.
std::vector<Eigen::Vector3d> ReduceHull(const std::vector<Eigen::Vector3d>& points,
                                        int max_vertices);
// HACD pieces of a closed mesh, each a point set (its hull's vertices). At most max_pieces
// (the concavity bound is relaxed until it fits). Serialised: HACD keeps global state.
// @throws std::runtime_error if HACD yields nothing.
std::vector<std::vector<Eigen::Vector3d>> DecomposeHacd(const geometry::TriangleMesh& mesh,
                                                        double concavity_m, int max_pieces,
                                                        int max_vertices_per_piece);

// A btConvexHullShape of the points with the given margin (outside the hull).
std::unique_ptr<btConvexHullShape> MakeHullShape(const std::vector<Eigen::Vector3d>& points,
                                                 double margin_m);

}  // namespace graspd::sim::detail
