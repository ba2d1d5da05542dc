#include "server/geometry/mesh_object.h"

#include <algorithm>
#include <cmath>

#include "server/common/check.h"
#include "server/geometry/bounding_volumes.h"
#include "server/geometry/detail/half_edges.h"
#include "server/geometry/mass_properties.h"
#include "server/geometry/mesh_simplify.h"
#include "server/geometry/seeded_random.h"

namespace graspd::geometry {

struct MeshObject::Parts {
  TriangleMesh mesh;
  MeshRepairReport report;
  std::string name;
  ObjectSummary summary;
  std::vector<Eigen::Vector3d> face_normals, vertex_normals;
  std::vector<std::array<Eigen::Vector3d, 3>> edge_normals;
  std::vector<double> area_cdf;
  TriangleMesh planning_mesh;
};

namespace {

// Angle-weighted vertex normals and per-side edge normals (the sum of the faces on both sides;
// a boundary side keeps its own face's normal).
void PseudoNormals(const TriangleMesh& mesh, const std::vector<Eigen::Vector3d>& face_normals,
                   std::vector<Eigen::Vector3d>* vertex_normals,
                   std::vector<std::array<Eigen::Vector3d, 3>>* edge_normals) {
  vertex_normals->assign(mesh.vertices.size(), Eigen::Vector3d::Zero());
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d& p = mesh.corner(f, k);
      const Eigen::Vector3d a = mesh.corner(f, (k + 1) % 3) - p;
      const Eigen::Vector3d b = mesh.corner(f, (k + 2) % 3) - p;
      const double na = a.norm(), nb = b.norm();
      if (na == 0.0 || nb == 0.0) continue;
      const double angle = std::acos(std::clamp(a.dot(b) / (na * nb), -1.0, 1.0));
      (*vertex_normals)[static_cast<std::size_t>(mesh.triangles[f][static_cast<std::size_t>(k)])] +=
          angle * face_normals[f];
    }
  }
  const std::vector<detail::HalfEdge> half =
      detail::GroupHalfEdges(mesh.triangles, mesh.vertices.size());
  edge_normals->assign(mesh.triangles.size(), {});
  for (std::size_t i = 0; i < half.size();) {
    std::size_t j = i + 1;
    while (j < half.size() && half[j].lo == half[i].lo && half[j].hi == half[i].hi)
      ++j;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::size_t k = i; k < j; ++k)
      sum += face_normals[static_cast<std::size_t>(half[k].triangle)];
    for (std::size_t k = i; k < j; ++k) {
      (*edge_normals)[static_cast<std::size_t>(half[k].triangle)]
                     [static_cast<std::size_t>(half[k].side)] = sum;
    }
    i = j;
  }
}

}  // namespace

std::shared_ptr<const MeshObject> MeshObject::Create(ValidatedMesh validated, std::string name,
                                                     const MeshObjectOptions& options) {
  GRASPD_CHECK_ARG(!validated.mesh.triangles.empty(), "MeshObject \"" + name + "\": no triangles");
  GRASPD_CHECK_ARG(options.planning_max_triangles >= 32,
                   "MeshObjectOptions.planning_max_triangles must be at least 32");
  Parts parts;
  parts.mesh = std::move(validated.mesh);
  parts.report = std::move(validated.report);
  parts.name = std::move(name);
  const TriangleMesh& mesh = parts.mesh;

  parts.summary.surface = MeshSurfaceIntegrals(mesh);
  parts.summary.paper_centre = parts.summary.surface.centroid();
  if (parts.report.closed) parts.summary.solid = MeshVolumeIntegrals(mesh);
  parts.summary.bounding_box = BoundingBox(mesh);
  parts.summary.bounding_sphere = ComputeBoundingSphere(mesh.vertices);

  parts.face_normals.resize(mesh.triangles.size());
  parts.area_cdf.resize(mesh.triangles.size());
  double total = 0.0;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    parts.face_normals[i] = TriangleNormal(mesh, i);
    total += TriangleArea(mesh, i);
    parts.area_cdf[i] = total;
  }
  PseudoNormals(mesh, parts.face_normals, &parts.vertex_normals, &parts.edge_normals);
  parts.planning_mesh = SimplifyToTriangleBudget(mesh, options.planning_max_triangles).mesh;
  return std::shared_ptr<const MeshObject>(new MeshObject(std::move(parts)));
}

MeshObject::MeshObject(Parts parts)
    : ObjectModel(ObjectKind::kMesh, parts.name, std::move(parts.summary)),
      mesh_(std::move(parts.mesh)),
      report_(std::move(parts.report)),
      bvh_(mesh_),
      face_normals_(std::move(parts.face_normals)),
      vertex_normals_(std::move(parts.vertex_normals)),
      edge_normals_(std::move(parts.edge_normals)),
      area_cdf_(std::move(parts.area_cdf)),
      planning_mesh_(std::move(parts.planning_mesh)) {}

MeshObject::~MeshObject() = default;

std::vector<SurfaceSample> MeshObject::SampleSurface(const SamplingOptions& options) const {
  CheckSamplingOptions(options);
  GRASPD_CHECK_ARG(
      options.method == SamplingMethod::kAreaUniform,
      "mesh object \"" + name() + "\" has no (s, t) parameters: sample it with kAreaUniform");
  SeededRandom random(options.seed);
  std::vector<SurfaceSample> out(static_cast<std::size_t>(options.count));
  const double total = area_cdf_.back();
  for (SurfaceSample& sample : out) {
    const double pick = random.Uniform(0.0, total);
    const auto it = std::upper_bound(area_cdf_.begin(), area_cdf_.end(), pick);
    const std::size_t f = static_cast<std::size_t>(std::min<std::ptrdiff_t>(
        it - area_cdf_.begin(), static_cast<std::ptrdiff_t>(area_cdf_.size()) - 1));
    const double r1 = std::sqrt(random.Uniform()), r2 = random.Uniform();
    sample.p_OS = (1.0 - r1) * mesh_.corner(f, 0) + r1 * (1.0 - r2) * mesh_.corner(f, 1) +
                  r1 * r2 * mesh_.corner(f, 2);
    sample.n_O = face_normals_[f];
    sample.triangle = static_cast<std::int32_t>(f);
  }
  return out;
}

SurfaceQuery MeshObject::ClosestPoint(const Eigen::Vector3d& q) const {
  const BvhClosest c = bvh_.ClosestPoint(q);
  const auto f = static_cast<std::size_t>(c.triangle);
  const Triangle& tri = mesh_.triangles[f];
  Eigen::Vector3d pseudo;
  switch (c.feature) {
    case TriangleFeature::kFace:
      pseudo = face_normals_[f];
      break;
    case TriangleFeature::kEdgeAB:
      pseudo = edge_normals_[f][0];
      break;
    case TriangleFeature::kEdgeBC:
      pseudo = edge_normals_[f][1];
      break;
    case TriangleFeature::kEdgeCA:
      pseudo = edge_normals_[f][2];
      break;
    case TriangleFeature::kVertexA:
      pseudo = vertex_normals_[static_cast<std::size_t>(tri[0])];
      break;
    case TriangleFeature::kVertexB:
      pseudo = vertex_normals_[static_cast<std::size_t>(tri[1])];
      break;
    case TriangleFeature::kVertexC:
      pseudo = vertex_normals_[static_cast<std::size_t>(tri[2])];
      break;
  }
  SurfaceQuery out;
  out.p_OS = c.point;
  out.triangle = c.triangle;
  const Eigen::Vector3d d = q - c.point;
  const double distance = std::sqrt(c.distance_squared);
  const double sign = d.dot(pseudo) < 0.0 ? -1.0 : 1.0;
  out.signed_distance_m = sign * distance;
  if (c.feature == TriangleFeature::kFace || distance == 0.0) {
    out.n_O = c.feature == TriangleFeature::kFace ? face_normals_[f] : pseudo.normalized();
  } else {
    out.n_O = sign * d / distance;
  }
  return out;
}

std::optional<RayHit> MeshObject::CastRay(const Ray& ray) const {
  CheckRay(ray);
  const auto hit = bvh_.CastRay(ray.p_OR, ray.d_O, ray.max_distance_m);
  if (!hit) return std::nullopt;
  RayHit out;
  out.distance_m = hit->distance;
  out.p_OS = ray.p_OR + hit->distance * ray.d_O;
  out.n_O = face_normals_[static_cast<std::size_t>(hit->triangle)];
  out.triangle = hit->triangle;
  return out;
}

std::shared_ptr<const MeshObject> LoadMeshObjectFromFile(const std::filesystem::path& path,
                                                         const MeshLimits& limits,
                                                         const MeshObjectOptions& options,
                                                         std::optional<MeshFormat> format) {
  return MeshObject::Create(LoadMeshFromFile(path, limits, format), path.string(), options);
}

std::shared_ptr<const MeshObject> LoadMeshObjectFromBytes(std::string_view bytes, MeshFormat format,
                                                          const MeshLimits& limits,
                                                          std::string_view name, double scale_to_m,
                                                          const MeshObjectOptions& options) {
  return MeshObject::Create(LoadMeshFromBytes(bytes, format, limits, name, scale_to_m),
                            std::string(name), options);
}

}  // namespace graspd::geometry
