// graspd/server/service/object_store.h: uploaded objects by content address, bounded in
// memory (least recently used objects go first). Thread-safe.
#pragma once

#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "server/service/object_conversion.h"

namespace graspd::service {

class ObjectStore {
 public:
  explicit ObjectStore(std::int64_t capacity_bytes) : capacity_bytes_(capacity_bytes) {}

  // Returns whether the id was already there (the stored object is kept then).
  bool Put(const std::string& id, std::shared_ptr<const BuiltObject> object);
  std::shared_ptr<const BuiltObject> Get(const std::string& id);
  std::size_t size() const;

  // Rough memory of an object: its surface mesh dominates.
  static std::int64_t EstimateBytes(const BuiltObject& object);

 private:
  struct Entry {
    std::shared_ptr<const BuiltObject> object;
    std::int64_t bytes;
    std::list<std::string>::iterator recency;
  };
  void EvictLocked();
  const std::int64_t capacity_bytes_;
  mutable std::mutex mutex_;
  std::map<std::string, Entry> entries_;
  std::list<std::string> recency_;  // front = most recently used
  std::int64_t bytes_ = 0;
};

}  // namespace graspd::service
