// graspd/server/kinematic/collision_object.cpp: FCL geometry of an ObjectModel, and its cache.
#include "server/kinematic/collision_object.h"

#include <algorithm>
#include <variant>

#include "server/common/check.h"
#include "server/common/strings.h"
#include "server/geometry/primitive_object.h"
#include "server/kinematic/detail/fcl_bridge.h"

namespace graspd::kinematic {
namespace {

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

std::shared_ptr<const detail::FclGeometry> PrimitiveGeometry(const geometry::Primitive& p) {
  return std::visit(
      Overloaded{
          [](const geometry::Sphere& s) { return detail::FclGeometry::Sphere(s.radius_m); },
          [](const geometry::Box& b) { return detail::FclGeometry::Box(b.size_m); },
          [](const geometry::Cylinder& c) {
            return detail::FclGeometry::Cylinder(c.radius_m, c.length_m);
          },
          [](const geometry::Capsule& c) {
            return detail::FclGeometry::Capsule(c.radius_m, c.length_m);
          },
      },
      p);
}

}  // namespace

CollisionObject::~CollisionObject() = default;

std::shared_ptr<const CollisionObject> CollisionObject::Create(
    std::shared_ptr<const geometry::ObjectModel> object) {
  return CreateWithBoundingVolume(std::move(object), detail::BoundingVolume::kObbRss);
}

std::shared_ptr<const CollisionObject> CollisionObject::CreateWithBoundingVolume(
    std::shared_ptr<const geometry::ObjectModel> object, detail::BoundingVolume bv) {
  GRASPD_CHECK_ARG(object != nullptr, "CollisionObject: the object is null");
  std::shared_ptr<CollisionObject> out(new CollisionObject());
  if (object->kind() == geometry::ObjectKind::kPrimitive) {
    const auto& primitive = static_cast<const geometry::PrimitiveObject&>(*object);
    out->fcl_ = PrimitiveGeometry(primitive.primitive());
    out->exact_penetration_ = true;
  } else {
    const geometry::TriangleMesh& mesh = object->surface_mesh();
    GRASPD_CHECK_ARG(mesh.triangle_count() > 0,
                     Cat("CollisionObject: ", object->name(),
                         " has no surface triangles (a point has nothing to collide with)"));
    out->fcl_ = detail::FclGeometry::Mesh(mesh, bv);
    out->triangles_ = mesh.triangle_count();
  }
  out->object_ = std::move(object);
  return out;
}

std::shared_ptr<const CollisionObject> CollisionObjectCache::Get(
    std::shared_ptr<const geometry::ObjectModel> object) {
  GRASPD_CHECK_ARG(object != nullptr, "CollisionObjectCache: the object is null");
  const geometry::ObjectModel* key = object.get();
  {
    std::lock_guard lock(mutex_);
    auto it = entries_.find(key);
    if (it != entries_.end()) {
      it->second.last_use = ++clock_;
      return it->second.object;
    }
  }
  // Built outside the lock: a 65k-triangle tree takes tens of milliseconds, and other objects'
  // lookups need not wait for it. Two threads may build the same object once each; the first
  // stored wins.
  std::shared_ptr<const CollisionObject> built = CollisionObject::Create(object);
  std::lock_guard lock(mutex_);
  auto [it, inserted] = entries_.try_emplace(key, Entry{built, 0});
  it->second.last_use = ++clock_;
  while (entries_.size() > std::max<std::size_t>(capacity_, 1)) {
    auto oldest = entries_.begin();
    for (auto e = entries_.begin(); e != entries_.end(); ++e)
      if (e->second.last_use < oldest->second.last_use) oldest = e;
    entries_.erase(oldest);
  }
  return it->second.object;
}

std::size_t CollisionObjectCache::size() const {
  std::lock_guard lock(mutex_);
  return entries_.size();
}

}  // namespace graspd::kinematic
