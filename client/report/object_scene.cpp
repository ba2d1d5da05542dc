#include "client/report/object_scene.h"

#include <cmath>
#include <exception>
#include <filesystem>
#include <optional>

#include "client/campaign_spec.h"
#include "client/report/report_data.h"
#include "client/request_parts.h"
#include "client/yaml_reader.h"
#include "server/common/strings.h"
#include "server/geometry/mesh_simplify.h"
#include "server/service/object_conversion.h"

namespace graspd::client::report {
namespace {

using nlohmann::json;

nlohmann::json MeshJson(const geometry::TriangleMesh& mesh, bool closed) {
  constexpr double kStep_m = 1e-6;  // 1 um: far below what a screen shows
  json positions = json::array();
  for (const Eigen::Vector3d& v : mesh.vertices) {
    for (int k = 0; k < 3; ++k)
      positions.push_back(std::round(v[k] / kStep_m) * kStep_m);
  }
  json triangles = json::array();
  for (const geometry::Triangle& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k)
      triangles.push_back(t[static_cast<std::size_t>(k)]);
  }
  return {{"positions_m", std::move(positions)},
          {"triangles", std::move(triangles)},
          {"closed", closed}};
}

// The campaign file's objects by canonical JSON, if the file is still readable.
std::map<std::string, v1::ObjectSpec> SpecsFromCampaignFile(const std::string& path) {
  std::map<std::string, v1::ObjectSpec> specs;
  std::error_code ignored;
  if (path.empty() || !std::filesystem::is_regular_file(path, ignored)) return specs;
  try {
    for (const ObjectEntry& entry : LoadCampaignFile(path).objects)
      specs[entry.canonical.dump()] = entry.spec;
  } catch (const std::exception&) {
    // An edited or broken file: fall back on the stored descriptions.
  }
  return specs;
}

}  // namespace

ObjectMeshes BuildObjectMeshes(const nlohmann::json& objects, const std::string& campaign_file) {
  ObjectMeshes out;
  if (!objects.is_array()) return out;
  const std::map<std::string, v1::ObjectSpec> from_file = SpecsFromCampaignFile(campaign_file);
  for (const json& canonical : objects) {
    const std::string name = StringField(canonical, "name");
    try {
      std::optional<v1::ObjectSpec> spec;
      if (auto found = from_file.find(canonical.dump()); found != from_file.end()) {
        spec = found->second;
      } else if (canonical.contains("mesh")) {
        out.missing[name] = Cat("the mesh file is not beside the campaign file '", campaign_file,
                                "' any more, or has changed (SHA-256 ",
                                StringField(canonical["mesh"], "sha256"), ")");
        continue;
      } else if (canonical.contains("object_id")) {
        out.missing[name] = "an uploaded object (object_id): its shape is only on the server";
        continue;
      } else {
        // Canonical JSON is a valid campaign object (JSON is YAML).
        spec = ParseObject(YamlValue::Parse(canonical.dump(), "<stored object>"), "").spec;
      }
      absl::StatusOr<service::BuiltObject> built =
          service::BuildObject(*spec, service::ObjectLimits{}, "object");
      if (!built.ok()) {
        out.missing[name] = std::string(built.status().message());
        continue;
      }
      const geometry::ObjectModel& model = *built->model;
      const geometry::TriangleMesh& surface = model.surface_mesh();
      if (surface.triangle_count() <= kMaxViewerTriangles) {
        out.meshes[name] = MeshJson(surface, model.is_closed());
      } else {
        out.meshes[name] =
            MeshJson(geometry::SimplifyToTriangleBudget(surface, kMaxViewerTriangles).mesh,
                     model.is_closed());
      }
    } catch (const std::exception& error) {
      out.missing[name] = error.what();
    }
  }
  return out;
}

}  // namespace graspd::client::report
