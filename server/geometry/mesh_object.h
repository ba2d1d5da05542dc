// graspd/server/geometry/mesh_object.h: an ObjectModel for a validated triangle mesh.
//
// What. Holds the full-resolution mesh (mass properties and queries are exact for it) and
// precomputes, once:
//  * volume integrals by the divergence theorem (mass_properties.h) if the mesh is closed,
//    area integrals always; the paper centre is the area-weighted surface centroid (a mesh has
//    no (s, t); see object_model.h);
//  * a TriangleBvh for closest-point and ray queries;
//  * angle-weighted vertex pseudo-normals and edge pseudo-normals (sum of the two face
//    normals), so the sign of a distance is right whichever feature the closest point lies on
//    (Baerentzen and Aanaes, 2005): sign = sign((q - p) . pseudo-normal);
//  * a cumulative area table for area-uniform sampling (a triangle by binary search, then a
//    uniform point in it by the square-root rule);
//  * a planning mesh: SimplifyToTriangleBudget (vertex clustering, mesh_simplify.h) to
//    planning_max_triangles, for consumers that need a small mesh (collision shapes, coarse
//    searches); samples and distances always use the full mesh, which the tree makes fast.
// The repair report of the validation stays attached (repair_report()).
// Open meshes (require_closed = false) work too: no volume, and distances are signed by side.
#pragma once

#include <array>
#include <filesystem>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "server/geometry/mesh_bvh.h"
#include "server/geometry/mesh_loader.h"
#include "server/geometry/mesh_validation.h"
#include "server/geometry/object_model.h"

namespace graspd::geometry {

struct MeshObjectOptions {
  std::size_t planning_max_triangles = 4096;
};

class MeshObject final : public ObjectModel {
 public:
  // @throws std::invalid_argument if the mesh is empty or the options are out of range.
  static std::shared_ptr<const MeshObject> Create(ValidatedMesh mesh, std::string name,
                                                  const MeshObjectOptions& options = {});

  const TriangleMesh& mesh() const { return mesh_; }
  const MeshRepairReport& repair_report() const { return report_; }

  std::vector<SurfaceSample> SampleSurface(const SamplingOptions& options) const override;
  SurfaceQuery ClosestPoint(const Eigen::Vector3d& p_OQ) const override;
  std::optional<RayHit> CastRay(const Ray& ray) const override;
  const TriangleMesh& surface_mesh() const override { return mesh_; }
  const TriangleMesh& planning_mesh() const override { return planning_mesh_; }

  ~MeshObject() override;

 private:
  struct Parts;
  explicit MeshObject(Parts parts);

  TriangleMesh mesh_;
  MeshRepairReport report_;
  TriangleBvh bvh_;
  std::vector<Eigen::Vector3d> face_normals_;
  std::vector<Eigen::Vector3d> vertex_normals_;
  std::vector<std::array<Eigen::Vector3d, 3>> edge_normals_;  // per triangle side k -> k+1
  std::vector<double> area_cdf_;
  TriangleMesh planning_mesh_;
};

// Load, validate and build in one call (bytes in units of scale_to_m metres, as
// LoadMeshFromBytes). @throws std::invalid_argument as the loader does.
std::shared_ptr<const MeshObject> LoadMeshObjectFromFile(
    const std::filesystem::path& path, const MeshLimits& limits = {},
    const MeshObjectOptions& options = {}, std::optional<MeshFormat> format = std::nullopt);
std::shared_ptr<const MeshObject> LoadMeshObjectFromBytes(std::string_view bytes, MeshFormat format,
                                                          const MeshLimits& limits = {},
                                                          std::string_view name = "mesh bytes",
                                                          double scale_to_m = 1.0,
                                                          const MeshObjectOptions& options = {});

}  // namespace graspd::geometry
