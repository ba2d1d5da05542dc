// graspd/server/kinematic/collision_object.h: an object ready for FCL queries, built once per
// ObjectModel and shared.
//
// What. CollisionObject wraps a geometry::ObjectModel with its FCL geometry:
//   primitive   the exact FCL shape (sphere, box, cylinder, capsule: centred on O with the axis
//               along z_O, as server/geometry/primitives.h has them; FCL's capsule length is the
//               distance between the hemisphere centres, the same as graspd's);
//   mesh        a BVHModel<OBBRSS> over the full-resolution mesh (OBB for overlap tests, RSS for
//               distances; FCL's whole-hand collision tests on the 65k-triangle mustard bottle
//               took 7x longer over RSS and 14-19x over AABB trees, bench/kinematic; box tests
//               take graspd's SAT fast path over it, detail/fcl_bridge.h);
//   parametric  a BVHModel<OBBRSS> over its welded tessellation (surface_mesh(), 64 cells per
//               direction by default: the chord error, about 1.2e-3 of the radius, is the
//               error of the collision surface).
// Building a 65k-triangle tree takes tens of milliseconds, so objects are built once:
// CollisionObjectCache keeps one per ObjectModel while the model lives.
//
// Penetration. FCL measures how deep two convex primitives overlap (GJK/EPA signed distance),
// so for primitive objects the depth is FCL's. For meshes it is not: FCL's mesh distance is 0 on
// any overlap and its contact depths are per triangle. has_exact_penetration() says which; the
// clearance queries (hand_clearance.h) then bound the depth from below by the deepest point of
// the hand shape inside the solid (ObjectModel::SignedDistance at sample points).
//
// Frame O, metres. Immutable after Create; queries are const and thread-safe.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>

#include "server/geometry/object_model.h"

namespace graspd::kinematic {

namespace detail {
class FclGeometry;
enum class BoundingVolume;
}  // namespace detail

class CollisionObject {
 public:
  // @throws std::invalid_argument if `object` is null or has no surface triangles (the
  //         paper's particle).
  static std::shared_ptr<const CollisionObject> Create(
      std::shared_ptr<const geometry::ObjectModel> object);
  // The same with a mesh tree over another bounding volume (benchmark baselines).
  static std::shared_ptr<const CollisionObject> CreateWithBoundingVolume(
      std::shared_ptr<const geometry::ObjectModel> object, detail::BoundingVolume bv);
  ~CollisionObject();
  CollisionObject(const CollisionObject&) = delete;
  CollisionObject& operator=(const CollisionObject&) = delete;

  const geometry::ObjectModel& object() const { return *object_; }
  const std::shared_ptr<const geometry::ObjectModel>& object_ptr() const { return object_; }
  // True for primitives: FCL's signed distance gives the overlap depth.
  bool has_exact_penetration() const { return exact_penetration_; }
  // Triangles in the FCL tree (0 for a primitive shape).
  std::size_t triangle_count() const { return triangles_; }

  const detail::FclGeometry& fcl() const { return *fcl_; }

 private:
  CollisionObject() = default;

  std::shared_ptr<const geometry::ObjectModel> object_;
  std::shared_ptr<const detail::FclGeometry> fcl_;
  bool exact_penetration_ = false;
  std::size_t triangles_ = 0;
};

// One CollisionObject per ObjectModel, for the `capacity` most recently used models (a
// CollisionObject keeps its model alive, so the cache is bounded rather than weak). Keyed by the
// model's address; the entry holds the model, so the address cannot be reused while cached.
// Thread-safe; a tree is built outside the lock.
class CollisionObjectCache {
 public:
  explicit CollisionObjectCache(std::size_t capacity = 32) : capacity_(capacity) {}
  // @throws as CollisionObject::Create.
  std::shared_ptr<const CollisionObject> Get(std::shared_ptr<const geometry::ObjectModel> object);
  std::size_t size() const;

 private:
  struct Entry {
    std::shared_ptr<const CollisionObject> object;
    std::uint64_t last_use = 0;
  };
  std::size_t capacity_;
  mutable std::mutex mutex_;
  std::uint64_t clock_ = 0;
  std::map<const geometry::ObjectModel*, Entry> entries_;
};

}  // namespace graspd::kinematic
