// graspd/client/report/object_scene.h: a campaign object's surface as a triangle mesh for the
// viewer, built by the same code the server builds it with.
//
// The campaign stores each object's canonical description (request_parts.h). The shape is
// rebuilt from it into a v1::ObjectSpec, preferring the campaign file itself when it is still
// there and describes the same object (a mesh is identified by the SHA-256 of its bytes, so
// only the file has them), then made into a geometry::ObjectModel by
// service::BuildObject, exactly as graspd does; its surface mesh is what the viewer draws.
// Frame O, metres.
#pragma once

#include <cstddef>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

namespace graspd::client::report {

// A mesh with more triangles is simplified to this budget (vertex clustering, the planner's
// own method): a few hundred kB of report per object at most.
inline constexpr std::size_t kMaxViewerTriangles = 20000;

struct ObjectMeshes {
  // name -> {"positions_m": [x, y, z, ...], "triangles": [i, j, k, ...], "closed": bool}
  std::map<std::string, nlohmann::json> meshes;
  // name -> why there is no mesh (an object_id, a mesh file that is gone or changed, ...)
  std::map<std::string, std::string> missing;
};

// `objects`: the campaign settings' "objects" list (canonical JSON); `campaign_file`: the
// campaign's source path (may be empty or gone). Never throws for a bad object: it is listed
// in `missing` with the reason.
ObjectMeshes BuildObjectMeshes(const nlohmann::json& objects, const std::string& campaign_file);

}  // namespace graspd::client::report
