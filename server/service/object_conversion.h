// graspd/server/service/object_conversion.h: ObjectSpec (proto) -> geometry::ObjectModel, and
// the content address and summary of an object.
//
// Every way a client can describe an object is checked here before any geometry runs: sizes in
// their documented ranges, finite numbers, known surface names and parameters, mesh bytes
// within the limits. Errors are InvalidArgument naming the field, the value and the rule
// (RESOURCE_EXHAUSTED for data beyond the size limits).
#pragma once

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "graspd/v1/types.pb.h"
#include "server/geometry/object_model.h"

namespace graspd::service {

struct ObjectLimits {
  std::int64_t max_mesh_bytes = 64ll << 20;
  std::int64_t max_mesh_triangles = 2'000'000;
};

struct BuiltObject {
  std::shared_ptr<const geometry::ObjectModel> model;
  double mass_kg = 0.0;
  std::vector<std::string> repairs;  // what a mesh needed, in words
};

// ObjectSpec.name: at most 128 characters. InvalidArgument naming `field`.name. Cheap: runs
// before the object store is consulted, so a cached object does not skip it.
absl::Status CheckObjectName(const v1::ObjectSpec& spec, const std::string& field);

// `field` prefixes messages ("object"). The spec must not be an object_id.
absl::StatusOr<BuiltObject> BuildObject(const v1::ObjectSpec& spec, const ObjectLimits& limits,
                                        const std::string& field);

// "sha256:<hex>" of the spec's deterministic serialisation without its name.
std::string ContentAddress(const v1::ObjectSpec& spec);

v1::ObjectSummary Summarise(const BuiltObject& object, const std::string& object_id);

// The library surfaces a NamedSurface may name, with their parameters and defaults, for
// messages and documentation.
std::string DescribeNamedSurfaces();

}  // namespace graspd::service
