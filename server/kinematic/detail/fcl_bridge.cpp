// graspd/server/kinematic/detail/fcl_bridge.cpp: FCL behind plain types. Compiled with
// EIGEN_MAX_ALIGN_BYTES=16 (server/kinematic/CMakeLists.txt), the setting libfcl was built with;
// see fcl_bridge.h for why.
#include "server/kinematic/detail/fcl_bridge.h"

#if !defined(EIGEN_MAX_ALIGN_BYTES) || EIGEN_MAX_ALIGN_BYTES != 16
#error "fcl_bridge.cpp must be compiled with EIGEN_MAX_ALIGN_BYTES=16 (Debian libfcl's layout)"
#endif

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

namespace graspd::kinematic::detail {

struct FclGeometry::Impl {
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  // Set for the two kinds the box-mesh fast path below handles.
  const fcl::Boxd* box = nullptr;
  const fcl::BVHModel<fcl::OBBRSSd>* obbrss_mesh = nullptr;
};

FclGeometry::FclGeometry(std::unique_ptr<Impl> impl, bool is_mesh)
    : impl_(std::move(impl)), is_mesh_(is_mesh) {}
FclGeometry::~FclGeometry() = default;

namespace {

std::shared_ptr<const FclGeometry> Wrap(std::shared_ptr<fcl::CollisionGeometryd> g, bool mesh);

template <typename BV>
std::shared_ptr<fcl::CollisionGeometryd> BuildMesh(const geometry::TriangleMesh& mesh) {
  auto model = std::make_shared<fcl::BVHModel<BV>>();
  std::vector<fcl::Vector3d> points(mesh.vertices.begin(), mesh.vertices.end());
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(mesh.triangles.size());
  for (const geometry::Triangle& t : mesh.triangles) {
    triangles.emplace_back(static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]),
                           static_cast<std::size_t>(t[2]));
  }
  if (model->beginModel(static_cast<int>(triangles.size()), static_cast<int>(points.size())) !=
          fcl::BVH_OK ||
      model->addSubModel(points, triangles) != fcl::BVH_OK || model->endModel() != fcl::BVH_OK) {
    throw std::invalid_argument("FCL refused the mesh (" + std::to_string(triangles.size()) +
                                " triangles)");
  }
  model->computeLocalAABB();
  return model;
}

fcl::Transform3d ToFcl(const Placement& X) {
  fcl::Transform3d T = fcl::Transform3d::Identity();
  T.linear() = X.R;
  T.translation() = X.p;
  return T;
}

}  // namespace

std::shared_ptr<const FclGeometry> FclGeometry::Box(const Eigen::Vector3d& size) {
  auto g = std::make_shared<fcl::Boxd>(size.x(), size.y(), size.z());
  g->computeLocalAABB();
  auto out = Wrap(g, false);
  const_cast<Impl&>(out->impl()).box = g.get();
  return out;
}

std::shared_ptr<const FclGeometry> FclGeometry::Sphere(double radius) {
  auto g = std::make_shared<fcl::Sphered>(radius);
  g->computeLocalAABB();
  return Wrap(g, false);
}

std::shared_ptr<const FclGeometry> FclGeometry::Cylinder(double radius, double length) {
  auto g = std::make_shared<fcl::Cylinderd>(radius, length);
  g->computeLocalAABB();
  return Wrap(g, false);
}

std::shared_ptr<const FclGeometry> FclGeometry::Capsule(double radius, double length) {
  auto g = std::make_shared<fcl::Capsuled>(radius, length);
  g->computeLocalAABB();
  return Wrap(g, false);
}

std::shared_ptr<const FclGeometry> FclGeometry::Mesh(const geometry::TriangleMesh& mesh,
                                                     BoundingVolume bv) {
  if (mesh.triangles.empty()) throw std::invalid_argument("FCL mesh: the mesh has no triangles");
  switch (bv) {
    case BoundingVolume::kObbRss: {
      auto g = BuildMesh<fcl::OBBRSSd>(mesh);
      auto out = Wrap(g, true);
      const_cast<Impl&>(out->impl()).obbrss_mesh =
          static_cast<const fcl::BVHModel<fcl::OBBRSSd>*>(g.get());
      return out;
    }
    case BoundingVolume::kObbRssFcl:
      return Wrap(BuildMesh<fcl::OBBRSSd>(mesh), true);
    case BoundingVolume::kAabb:
      return Wrap(BuildMesh<fcl::AABBd>(mesh), true);
    case BoundingVolume::kRss:
      return Wrap(BuildMesh<fcl::RSSd>(mesh), true);
    case BoundingVolume::kObb:
      return Wrap(BuildMesh<fcl::OBBd>(mesh), true);
  }
  throw std::invalid_argument("FCL mesh: unknown bounding volume");
}

namespace {
std::shared_ptr<const FclGeometry> Wrap(std::shared_ptr<fcl::CollisionGeometryd> g, bool mesh) {
  auto impl = std::make_unique<FclGeometry::Impl>();
  impl->geometry = std::move(g);
  return std::make_shared<const FclGeometry>(std::move(impl), mesh);
}
}  // namespace

namespace {

// Separating-axis test of a box (half extents h, centred at the origin, axis-aligned) and a
// triangle (v0, v1, v2) in the box's frame (Akenine-Moller, "Fast 3D triangle-box overlap
// testing", 2001): 3 box normals, the triangle's normal, 9 edge cross products.
bool BoxTriangleOverlap(const Eigen::Vector3d& h, const Eigen::Vector3d& v0,
                        const Eigen::Vector3d& v1, const Eigen::Vector3d& v2) {
  for (int k = 0; k < 3; ++k) {
    const double lo = std::min({v0[k], v1[k], v2[k]}), hi = std::max({v0[k], v1[k], v2[k]});
    if (lo > h[k] || hi < -h[k]) return false;
  }
  const Eigen::Vector3d e[3] = {v1 - v0, v2 - v1, v0 - v2};
  const Eigen::Vector3d n = e[0].cross(e[1]);
  const double d = n.dot(v0), r = h.dot(n.cwiseAbs());
  if (d > r || d < -r) return false;
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d axis = Eigen::Vector3d::Unit(k).cross(e[i]);
      const double p0 = axis.dot(v0), p1 = axis.dot(v1), p2 = axis.dot(v2);
      const double radius = h.dot(axis.cwiseAbs());
      if (std::min({p0, p1, p2}) > radius || std::max({p0, p1, p2}) < -radius) return false;
    }
  }
  return true;
}

// A box against an OBBRSS tree by the tree's OBBs and the exact SAT test at the leaves: the same
// answer as FCL's traversal (which runs libccd's MPR per triangle, microseconds each; the SAT
// test takes tens of nanoseconds), with its own stack.
bool BoxHitsMesh(const fcl::Boxd& box, const fcl::Transform3d& X_WB,
                 const fcl::BVHModel<fcl::OBBRSSd>& mesh, const fcl::Transform3d& X_WM) {
  const fcl::Transform3d X_MB = X_WM.inverse(Eigen::Isometry) * X_WB;
  fcl::OBBd obb;
  obb.axis = X_MB.linear();
  obb.To = X_MB.translation();
  obb.extent = 0.5 * box.side;
  const Eigen::Matrix3d R_BM = obb.axis.transpose();
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const fcl::BVNode<fcl::OBBRSSd>& node = mesh.getBV(stack[--top]);
    if (!node.bv.obb.overlap(obb)) continue;
    if (node.isLeaf()) {
      const fcl::Triangle& t = mesh.tri_indices[node.primitiveId()];
      const Eigen::Vector3d v0 = R_BM * (mesh.vertices[t[0]] - obb.To);
      const Eigen::Vector3d v1 = R_BM * (mesh.vertices[t[1]] - obb.To);
      const Eigen::Vector3d v2 = R_BM * (mesh.vertices[t[2]] - obb.To);
      if (BoxTriangleOverlap(obb.extent, v0, v1, v2)) return true;
      continue;
    }
    if (top + 2 > 128) throw std::runtime_error("BoxHitsMesh: tree deeper than 128 levels");
    stack[top++] = node.rightChild();
    stack[top++] = node.leftChild();
  }
  return false;
}

}  // namespace

PairCollision Collide(const FclGeometry& a, const Placement& X_Wa, const FclGeometry& b,
                      const Placement& X_Wb, bool want_depth) {
  // A box against a closed mesh: surface overlap only, as FCL's own mesh test (a box wholly
  // inside the mesh touches no triangle in either).
  if (!want_depth && a.impl().box != nullptr && b.impl().obbrss_mesh != nullptr) {
    PairCollision out;
    out.colliding = BoxHitsMesh(*a.impl().box, ToFcl(X_Wa), *b.impl().obbrss_mesh, ToFcl(X_Wb));
    return out;
  }
  fcl::CollisionRequestd request;
  request.enable_contact = want_depth;
  // With depth wanted, a few contacts give the deepest; without, the first overlap answers.
  request.num_max_contacts = want_depth ? 8 : 1;
  fcl::CollisionResultd result;
  fcl::collide(a.impl().geometry.get(), ToFcl(X_Wa), b.impl().geometry.get(), ToFcl(X_Wb), request,
               result);
  PairCollision out;
  out.colliding = result.isCollision();
  if (want_depth) {
    double deepest = -1.0;
    for (std::size_t i = 0; i < result.numContacts(); ++i) {
      const fcl::Contactd& contact = result.getContact(i);
      if (contact.penetration_depth <= deepest) continue;
      deepest = contact.penetration_depth;
      out.p_W = contact.pos;
    }
    out.penetration_m = std::max(0.0, deepest);
  }
  return out;
}

PairDistance Distance(const FclGeometry& a, const Placement& X_Wa, const FclGeometry& b,
                      const Placement& X_Wb, bool signed_distance, double abs_error_m) {
  fcl::DistanceRequestd request(true, signed_distance && !a.is_mesh() && !b.is_mesh(), 0.0,
                                abs_error_m);
  fcl::DistanceResultd result;
  fcl::distance(a.impl().geometry.get(), ToFcl(X_Wa), b.impl().geometry.get(), ToFcl(X_Wb), request,
                result);
  PairDistance out;
  out.distance_m = result.min_distance;
  out.p_Wa = result.nearest_points[0];
  out.p_Wb = result.nearest_points[1];
  return out;
}

}  // namespace graspd::kinematic::detail
