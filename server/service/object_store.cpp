// graspd/server/service/object_store.cpp
#include "server/service/object_store.h"

namespace graspd::service {

std::int64_t ObjectStore::EstimateBytes(const BuiltObject& object) {
  const auto& mesh = object.model->surface_mesh();
  return static_cast<std::int64_t>(mesh.vertices.size() * sizeof(Eigen::Vector3d) * 3 +
                                   mesh.triangles.size() * 64) +
         4096;
}

bool ObjectStore::Put(const std::string& id, std::shared_ptr<const BuiltObject> object) {
  std::lock_guard lock(mutex_);
  if (auto it = entries_.find(id); it != entries_.end()) {
    recency_.splice(recency_.begin(), recency_, it->second.recency);
    return true;
  }
  const std::int64_t bytes = EstimateBytes(*object);
  recency_.push_front(id);
  entries_.emplace(id, Entry{std::move(object), bytes, recency_.begin()});
  bytes_ += bytes;
  EvictLocked();
  return false;
}

std::shared_ptr<const BuiltObject> ObjectStore::Get(const std::string& id) {
  std::lock_guard lock(mutex_);
  auto it = entries_.find(id);
  if (it == entries_.end()) return nullptr;
  recency_.splice(recency_.begin(), recency_, it->second.recency);
  return it->second.object;
}

std::size_t ObjectStore::size() const {
  std::lock_guard lock(mutex_);
  return entries_.size();
}

void ObjectStore::EvictLocked() {
  // Keep at least the newest object, whatever its size.
  while (bytes_ > capacity_bytes_ && entries_.size() > 1) {
    const std::string victim = recency_.back();
    recency_.pop_back();
    auto it = entries_.find(victim);
    bytes_ -= it->second.bytes;
    entries_.erase(it);
  }
}

}  // namespace graspd::service
