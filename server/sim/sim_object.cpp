// graspd/server/sim/sim_object.cpp: body frame, mass and collision shape of an object.
#include "server/sim/sim_object.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <variant>

#include "server/common/check.h"
#include "server/common/strings.h"
#include "server/geometry/mesh_simplify.h"
#include "server/geometry/primitive_object.h"
#include "server/sim/detail/object_shape.h"

namespace graspd::sim {
namespace {

void ValidateOptions(const SimObjectOptions& o) {
  GRASPD_CHECK_ARG(std::isfinite(o.mass_kg) && o.mass_kg > 0.0,
                   Cat("SimObjectOptions.mass_kg = ", o.mass_kg, ": must be positive and finite"));
  GRASPD_CHECK_ARG(o.auto_convexity_threshold > 0.0 && o.auto_convexity_threshold <= 1.0,
                   Cat("SimObjectOptions.auto_convexity_threshold = ", o.auto_convexity_threshold,
                       ": must lie in (0, 1]"));
  GRASPD_CHECK_ARG(
      o.max_hull_vertices >= 8 && o.max_hull_vertices <= 1024,
      Cat("SimObjectOptions.max_hull_vertices = ", o.max_hull_vertices, ": must lie in [8, 1024]"));
  GRASPD_CHECK_ARG(std::isfinite(o.decomposition_concavity_m) && o.decomposition_concavity_m > 0.0,
                   Cat("SimObjectOptions.decomposition_concavity_m = ", o.decomposition_concavity_m,
                       ": must be positive and finite"));
  GRASPD_CHECK_ARG(o.max_pieces >= 1 && o.max_pieces <= 64,
                   Cat("SimObjectOptions.max_pieces = ", o.max_pieces, ": must lie in [1, 64]"));
  GRASPD_CHECK_ARG(o.decomposition_max_triangles >= 100,
                   Cat("SimObjectOptions.decomposition_max_triangles = ",
                       o.decomposition_max_triangles, ": must be at least 100"));
  GRASPD_CHECK_ARG(std::isfinite(o.margin_m) && o.margin_m > 0.0 && o.margin_m <= 0.001,
                   Cat("SimObjectOptions.margin_m = ", o.margin_m, ": must lie in (0, 0.001] m"));
}

std::unique_ptr<detail::ObjectShape> PrimitiveShape(const geometry::Primitive& primitive,
                                                    double margin, std::string& description) {
  std::unique_ptr<btCollisionShape> shape;
  if (const auto* s = std::get_if<geometry::Sphere>(&primitive)) {
    shape = std::make_unique<btSphereShape>(s->radius_m);  // the radius is the margin: exact
  } else if (const auto* b = std::get_if<geometry::Box>(&primitive)) {
    shape = std::make_unique<btBoxShape>(detail::ToBt(Eigen::Vector3d(0.5 * b->size_m)));
    shape->setMargin(margin);
  } else if (const auto* c = std::get_if<geometry::Cylinder>(&primitive)) {
    shape =
        std::make_unique<btCylinderShapeZ>(btVector3(c->radius_m, c->radius_m, 0.5 * c->length_m));
    shape->setMargin(margin);
  } else if (const auto* k = std::get_if<geometry::Capsule>(&primitive)) {
    shape = std::make_unique<btCapsuleShapeZ>(k->radius_m, k->length_m);
  }
  description = Cat(geometry::PrimitiveName(primitive), " (exact)");
  return std::make_unique<detail::ObjectShape>(
      std::move(shape), std::vector<std::unique_ptr<btCollisionShape>>{}, 1, 0);
}

std::vector<Eigen::Vector3d> InBodyFrame(const std::vector<Eigen::Vector3d>& p_O,
                                         const Eigen::Isometry3d& X_BO) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(p_O.size());
  for (const Eigen::Vector3d& p : p_O)
    out.push_back(X_BO * p);
  return out;
}

// The deepest any vertex of `points` lies inside the convex polyhedron `hull` (m): 0 when all
// of them are on its boundary.
double DeepestInside(const std::vector<Eigen::Vector3d>& points,
                     const geometry::TriangleMesh& hull) {
  std::vector<Eigen::Vector3d> normals;
  std::vector<double> offsets;
  for (std::size_t t = 0; t < hull.triangles.size(); ++t) {
    const Eigen::Vector3d n = geometry::TriangleAreaVector(hull, t);
    if (n.norm() == 0.0) continue;
    normals.push_back(n.normalized());
    offsets.push_back(normals.back().dot(hull.corner(t, 0)));
  }
  double deepest = 0.0;
  for (const Eigen::Vector3d& p : points) {
    double depth = std::numeric_limits<double>::infinity();  // to the nearest face plane
    for (std::size_t f = 0; f < normals.size(); ++f)
      depth = std::min(depth, offsets[f] - normals[f].dot(p));
    deepest = std::max(deepest, depth);
  }
  return deepest;
}

// The hull's width across its thinnest face direction (m): about zero for a flat patch, whose
// hull is a sliver however the computer rounds it.
double ThinnestWidth(const geometry::TriangleMesh& hull) {
  double width = std::numeric_limits<double>::infinity();
  for (std::size_t t = 0; t < hull.triangles.size(); ++t) {
    const Eigen::Vector3d n = geometry::TriangleAreaVector(hull, t);
    if (n.norm() == 0.0) continue;
    const Eigen::Vector3d u = n.normalized();
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const Eigen::Vector3d& v : hull.vertices) {
      lo = std::min(lo, u.dot(v));
      hi = std::max(hi, u.dot(v));
    }
    width = std::min(width, hi - lo);
  }
  return std::isfinite(width) ? width : 0.0;
}

}  // namespace

SolidSupport SimulationSolid(const geometry::ObjectModel& object) {
  SolidSupport out;
  if (object.is_closed()) {
    out.simulable = true;
    out.volume_m3 = object.volume_m3();
    out.description = "the closed object itself";
    return out;
  }
  const std::vector<Eigen::Vector3d>& points = object.planning_mesh().vertices;
  const double diagonal = object.bounding_box().diagonal();
  const geometry::TriangleMesh hull = detail::ConvexHullMesh(points);
  const double volume = hull.triangles.empty() ? 0.0 : geometry::MeshVolumeIntegrals(hull).measure;
  if (!(diagonal > 0.0) || hull.triangles.empty() ||
      !(ThinnestWidth(hull) > kMinHullWidthRatio * diagonal)) {
    out.description = Cat("the open surface '", object.name(),
                          "' encloses no volume (a point, a curve or a flat patch): no solid to "
                          "simulate");
    return out;
  }
  const double deepest = DeepestInside(points, hull);
  if (deepest > kSurfaceOnHullTolerance * diagonal) {
    out.description = Cat("the open surface '", object.name(),
                          "' is not convex: its convex hull would fill ", deepest * 1000.0,
                          " mm of space the surface does not bound, so it is no faithful solid");
    return out;
  }
  out.simulable = true;
  out.approximated = true;
  out.volume_m3 = volume;
  out.description =
      Cat("the convex hull of the open surface '", object.name(),
          "': the surface closed by flat faces across its open boundary (", volume, " m^3)");
  return out;
}

SimObject::~SimObject() = default;

std::shared_ptr<const SimObject> SimObject::CreateFromHull(std::shared_ptr<SimObject> out) {
  const geometry::ObjectModel& object = *out->object_;
  const SolidSupport solid = SimulationSolid(object);
  GRASPD_CHECK_ARG(solid.simulable, Cat("SimObject::Create: ", solid.description));
  const geometry::TriangleMesh hull = detail::ConvexHullMesh(object.planning_mesh().vertices);
  out->mass_ =
      geometry::MassFromTotalMass(geometry::MeshVolumeIntegrals(hull), out->options_.mass_kg);
  const geometry::PrincipalAxes axes =
      geometry::ComputePrincipalAxes(out->mass_.I_Cm_O, out->mass_.p_OCm);
  out->X_OB_ = Eigen::Isometry3d::Identity();
  out->X_OB_.linear() = axes.R_OP;
  out->X_OB_.translation() = axes.p_OP;
  out->inertia_B_ = axes.moments;
  out->approximated_ = true;
  const std::vector<Eigen::Vector3d> points = detail::ReduceHull(
      InBodyFrame(hull.vertices, out->X_OB_.inverse()), out->options_.max_hull_vertices);
  const int n = static_cast<int>(points.size());
  out->shape_ =
      std::make_unique<detail::ObjectShape>(detail::MakeHullShape(points, out->options_.margin_m),
                                            std::vector<std::unique_ptr<btCollisionShape>>{}, 1, n);
  out->description_ = Cat("convex hull of the open surface (", n,
                          " vertices): an approximation, the surface closed by flat faces");
  return out;
}

int SimObject::piece_count() const {
  return shape_->pieces();
}
int SimObject::hull_vertex_count() const {
  return shape_->vertices();
}

std::shared_ptr<const SimObject> SimObject::Create(
    std::shared_ptr<const geometry::ObjectModel> object, const SimObjectOptions& options) {
  GRASPD_CHECK_ARG(object != nullptr, "SimObject::Create: object is null");
  ValidateOptions(options);
  std::shared_ptr<SimObject> out(new SimObject());
  out->object_ = object;
  out->options_ = options;
  if (!object->is_closed()) return CreateFromHull(std::move(out));
  out->mass_ = object->MassFromTotalMass(options.mass_kg);

  const auto* primitive = dynamic_cast<const geometry::PrimitiveObject*>(object.get());
  if (primitive != nullptr) {
    // Centred on O with the axis along z: the inertia is diagonal in O, so B = O.
    out->X_OB_ = Eigen::Isometry3d::Identity();
    out->X_OB_.translation() = out->mass_.p_OCm;
    out->inertia_B_ = out->mass_.I_Cm_O.diagonal();
    out->shape_ = PrimitiveShape(primitive->primitive(), options.margin_m, out->description_);
    return out;
  }

  const geometry::PrincipalAxes axes =
      geometry::ComputePrincipalAxes(out->mass_.I_Cm_O, out->mass_.p_OCm);
  out->X_OB_ = Eigen::Isometry3d::Identity();
  out->X_OB_.linear() = axes.R_OP;
  out->X_OB_.translation() = axes.p_OP;
  out->inertia_B_ = axes.moments;
  const Eigen::Isometry3d X_BO = out->X_OB_.inverse();

  const geometry::TriangleMesh& mesh = object->planning_mesh();
  const double hull_volume = detail::ConvexHullVolume(mesh.vertices);
  out->convexity_ = hull_volume > 0.0 ? std::min(1.0, object->volume_m3() / hull_volume) : 1.0;

  const bool decompose = options.mesh_collision == MeshCollision::kDecomposition ||
                         (options.mesh_collision == MeshCollision::kAuto &&
                          out->convexity_ < options.auto_convexity_threshold);
  if (!decompose) {
    std::vector<Eigen::Vector3d> hull =
        detail::ReduceHull(InBodyFrame(mesh.vertices, X_BO), options.max_hull_vertices);
    const int n = static_cast<int>(hull.size());
    out->shape_ = std::make_unique<detail::ObjectShape>(
        detail::MakeHullShape(hull, options.margin_m),
        std::vector<std::unique_ptr<btCollisionShape>>{}, 1, n);
    out->description_ = Cat("convex hull (", n, " vertices, convexity ", out->convexity_, ")");
    return out;
  }

  const geometry::SimplifiedMesh coarse = geometry::SimplifyToTriangleBudget(
      mesh, static_cast<std::size_t>(options.decomposition_max_triangles));
  const std::vector<std::vector<Eigen::Vector3d>> pieces =
      detail::DecomposeHacd(coarse.mesh, options.decomposition_concavity_m, options.max_pieces,
                            options.max_hull_vertices);
  auto compound = std::make_unique<btCompoundShape>(/*enableDynamicAabbTree=*/true,
                                                    static_cast<int>(pieces.size()));
  std::vector<std::unique_ptr<btCollisionShape>> children;
  int vertices = 0;
  for (const std::vector<Eigen::Vector3d>& piece : pieces) {
    std::vector<Eigen::Vector3d> hull =
        detail::ReduceHull(InBodyFrame(piece, X_BO), options.max_hull_vertices);
    vertices += static_cast<int>(hull.size());
    std::unique_ptr<btConvexHullShape> shape = detail::MakeHullShape(hull, options.margin_m);
    compound->addChildShape(btTransform::getIdentity(), shape.get());
    children.push_back(std::move(shape));
  }
  const int n = static_cast<int>(pieces.size());
  out->shape_ =
      std::make_unique<detail::ObjectShape>(std::move(compound), std::move(children), n, vertices);
  out->description_ = Cat("HACD decomposition (", n, " pieces, ", vertices, " vertices, convexity ",
                          out->convexity_, ")");
  return out;
}

}  // namespace graspd::sim
