// graspd/server/kinematic/detail/fcl_bridge.h: the only header of graspd that stands between
// graspd and FCL (the Flexible Collision Library, Debian libfcl 0.7). Internal to
// server/kinematic.
//
// Why a bridge. Debian's libfcl is compiled for baseline x86-64, where Eigen aligns its
// 32-byte fixed-size types (Isometry3d, Matrix4d, Quaterniond) to 16 bytes; graspd is compiled
// for x86-64-v3 (AVX), where the same types are aligned to 32. FCL's classes hold such types
// (CollisionObject keeps an Isometry3d), so a class laid out by one compiler setting and used by
// the other would read the wrong bytes. The FCL code therefore lives in fcl_bridge.cpp alone,
// which is compiled with EIGEN_MAX_ALIGN_BYTES=16 (as libfcl was), and this header passes only
// types whose layout does not depend on the setting: Vector3d, Matrix3d (no alignment), plain
// numbers and graspd's TriangleMesh (vectors of Vector3d). No Eigen::Isometry3d crosses it.
//
// What it offers: FCL geometries (primitives exactly, triangle meshes as a BVHModel over a
// chosen bounding volume), and the two pair queries graspd uses, collision (with FCL's
// penetration depth where it has one) and distance (with nearest points, signed for convex
// primitive pairs). Poses are Placement values: p_A = R p_B + p.
// Box against OBBRSS mesh without depth (the closure's and the plugins' test) runs graspd's own
// traversal: the same OBB overlap tests as FCL's, but a separating-axis box-triangle test at the
// leaves (tens of nanoseconds) where FCL runs libccd's MPR (microseconds); near contact, where
// hundreds of leaves are reached, that is 40x faster (bench/kinematic, tests/kinematic check it
// against FCL's answer).
#pragma once

#include <Eigen/Core>
#include <memory>

#include "server/geometry/mesh.h"

namespace graspd::kinematic::detail {

// X_AB as a rotation matrix and a translation, without over-aligned storage.
struct Placement {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
};

// The bounding volume of a mesh's tree. OBBRSS is the default (collision by its OBB, distance
// by its RSS); box-mesh overlap tests on it take graspd's fast path (fcl_bridge.cpp: the tree's
// OBBs, then a separating-axis box-triangle test instead of FCL's libccd MPR per triangle).
// The others are the benchmarks' baselines; kObbRssFcl is the same tree through FCL's own
// traversal.
enum class BoundingVolume { kObbRss, kAabb, kRss, kObb, kObbRssFcl };

// One FCL collision geometry, immutable and shareable across threads (FCL's queries only read
// it).
class FclGeometry {
 public:
  // Box of full edge lengths `size` along its axes, centred on its frame.
  static std::shared_ptr<const FclGeometry> Box(const Eigen::Vector3d& size);
  static std::shared_ptr<const FclGeometry> Sphere(double radius);
  // Cylinder and capsule along z, centred; `length` is the cylinder's height, and the
  // capsule's distance between its hemisphere centres (FCL's lz in both cases).
  static std::shared_ptr<const FclGeometry> Cylinder(double radius, double length);
  static std::shared_ptr<const FclGeometry> Capsule(double radius, double length);
  // A BVHModel over the mesh's triangles (built here, once).
  // @throws std::invalid_argument if the mesh has no triangles or FCL refuses it.
  static std::shared_ptr<const FclGeometry> Mesh(const geometry::TriangleMesh& mesh,
                                                 BoundingVolume bv = BoundingVolume::kObbRss);

  ~FclGeometry();
  FclGeometry(const FclGeometry&) = delete;
  FclGeometry& operator=(const FclGeometry&) = delete;

  bool is_mesh() const { return is_mesh_; }

  // Impl is defined in fcl_bridge.cpp only, so only the factories above can make one.
  struct Impl;
  FclGeometry(std::unique_ptr<Impl> impl, bool is_mesh);
  const Impl& impl() const { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
  bool is_mesh_ = false;
};

struct PairCollision {
  bool colliding = false;
  // FCL's deepest contact penetration (m, >= 0) when contacts were asked for; for a mesh it is
  // per triangle (how far one triangle pokes into the shape), not the depth of the solids.
  double penetration_m = 0.0;
  // Where that deepest contact is (W), when contacts were asked for and there is one.
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
};

// Whether a (at X_Wa) and b (at X_Wb) overlap; with want_depth, FCL's contact depth too.
PairCollision Collide(const FclGeometry& a, const Placement& X_Wa, const FclGeometry& b,
                      const Placement& X_Wb, bool want_depth);

struct PairDistance {
  // Smallest distance (m). Positive when apart. When the solids overlap: minus the
  // penetration depth if `signed_distance` was asked for and both are primitives (FCL's
  // GJK/EPA), else 0 (FCL's mesh distance stops at the first overlapping triangle).
  double distance_m = 0.0;
  Eigen::Vector3d p_Wa = Eigen::Vector3d::Zero();  // nearest point on a, in W
  Eigen::Vector3d p_Wb = Eigen::Vector3d::Zero();  // nearest point on b, in W
};

// abs_error_m: FCL may stop once the answer is within this of the true distance (0: exact).
PairDistance Distance(const FclGeometry& a, const Placement& X_Wa, const FclGeometry& b,
                      const Placement& X_Wb, bool signed_distance, double abs_error_m = 0.0);

}  // namespace graspd::kinematic::detail
