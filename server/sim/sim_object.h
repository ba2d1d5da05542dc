// graspd/server/sim/sim_object.h: an object ready for the physics world - its rigid-body
// frame, mass, inertia and collision shape, built once and shared by every trial.
//
// What. SimObject wraps a closed geometry::ObjectModel with:
//  * mass properties from the model at uniform density (ObjectModel::MassFromTotalMass);
//  * the body frame B Bullet needs: origin at the centre of mass, axes along the principal
//    axes of inertia (geometry::ComputePrincipalAxes, so the frame is deterministic). For the
//    primitives (centred on O, axis along z_O) B = O;
//  * a collision shape in B:
//      primitives  exact Bullet shapes: sphere (radius = margin, exact), box, cylinder and
//                  capsule (margins inside the shape, faces exact, edges rounded by margin_m);
//      meshes      from the planning mesh (ObjectModel::planning_mesh, <= 4096 triangles):
//        kConvexHull     one convex hull, reduced to at most max_hull_vertices support points
//                        (their directions a Fibonacci sphere, so the reduction is
//                        deterministic); margin_m outside it;
//        kDecomposition  an approximate convex decomposition (HACD, libbullet-extras), each
//                        piece a hull as above, as a compound shape;
//        kAuto           the hull when the object is nearly convex (solid volume / hull volume
//                        >= auto_convexity_threshold), else the decomposition.
//      open surfaces  (a parametric surface without volume, e.g. the paper's Table 1 cylinder)
//                  the convex hull of the planning mesh, when it is a faithful solid
//                  (SimulationSolid below): the surface lies on the hull's boundary and the
//                  hull only closes it with flat faces (a tube's caps, an arc's chord). Mass
//                  and inertia are then the hull's at uniform density, and
//                  collision_description says that the solid is an approximation.
// Margins are at most 1 mm (checked): Bullet's default (4 cm) would fatten small objects.
//
// Friction is per body and per trial (TrialRequest); Bullet combines a pair by multiplying the
// two coefficients.
//
// Frames: O object, B body (server/common/frames.h). Units SI. Thread safety: immutable after
// Create, shared across threads; HACD (which keeps global state) runs under a mutex.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <string>

#include "server/geometry/mass_properties.h"
#include "server/geometry/object_model.h"

namespace graspd::sim {

namespace detail {
class ObjectShape;
}

enum class MeshCollision { kAuto, kConvexHull, kDecomposition };

struct SimObjectOptions {
  double mass_kg = 0.3;  // total mass at uniform density
  MeshCollision mesh_collision = MeshCollision::kAuto;
  double auto_convexity_threshold = 0.85;
  int max_hull_vertices = 96;  // per hull; the GJK support cost is linear in it
  // HACD: the largest concavity a piece may keep (m), and at most this many pieces.
  double decomposition_concavity_m = 0.004;
  int max_pieces = 16;
  int decomposition_max_triangles = 1500;  // the planning mesh is simplified to this for HACD
  double margin_m = 0.0005;
};

// Whether and as what `object` can be simulated. Closed objects: as themselves. Open surfaces:
// as the convex hull of their planning mesh when that hull is a faithful solid - it has a
// volume (not flat: its width across every face direction exceeds kMinHullWidthRatio of the
// bounding-box diagonal) and every vertex of the surface lies on its boundary (within
// kSurfaceOnHullTolerance of the diagonal: a convex surface, whose hull only adds flat faces
// across its open boundary). No solid for a particle, a plane, a saddle or an open cup: the
// hull would invent material where the surface has none, or there is no volume at all.
struct SolidSupport {
  bool simulable = false;
  bool approximated = false;  // an open surface closed by its convex hull
  double volume_m3 = 0.0;     // of the solid that is simulated
  std::string description;    // what is simulated, or why nothing can be
};
inline constexpr double kMinHullWidthRatio = 1e-3;
inline constexpr double kSurfaceOnHullTolerance = 1e-3;
SolidSupport SimulationSolid(const geometry::ObjectModel& object);

class SimObject {
 public:
  // @throws std::invalid_argument if `object` is null or has no solid to simulate
  //         (SimulationSolid: the message says why), or an option is out of range (the message
  //         names it).
  // @throws std::runtime_error if the convex decomposition fails.
  static std::shared_ptr<const SimObject> Create(
      std::shared_ptr<const geometry::ObjectModel> object, const SimObjectOptions& options = {});
  ~SimObject();
  SimObject(const SimObject&) = delete;
  SimObject& operator=(const SimObject&) = delete;

  const geometry::ObjectModel& object() const { return *object_; }
  const SimObjectOptions& options() const { return options_; }
  const geometry::MassProperties& mass_properties() const { return mass_; }
  double mass_kg() const { return mass_.mass_kg; }
  const Eigen::Isometry3d& X_OB() const { return X_OB_; }
  const Eigen::Vector3d& inertia_B() const { return inertia_B_; }  // principal moments, kg m^2
  // Pieces (1 for a single hull or primitive) and vertices over all hulls (0 for primitives).
  int piece_count() const;
  int hull_vertex_count() const;
  // Solid volume / convex hull volume of the planning mesh (1 for primitives).
  double convexity() const { return convexity_; }
  // "cylinder (exact)", "convex hull (96 vertices)", "HACD decomposition (7 pieces, ...)",
  // "convex hull of the open surface (...)".
  const std::string& collision_description() const { return description_; }
  // The object is an open surface simulated as its convex hull (SimulationSolid).
  bool approximated_solid() const { return approximated_; }

  const detail::ObjectShape& shape() const { return *shape_; }

 private:
  SimObject() = default;
  // An open surface as its convex hull (SimulationSolid), into `out` (object and options set).
  static std::shared_ptr<const SimObject> CreateFromHull(std::shared_ptr<SimObject> out);

  std::shared_ptr<const geometry::ObjectModel> object_;
  SimObjectOptions options_;
  geometry::MassProperties mass_;
  Eigen::Isometry3d X_OB_ = Eigen::Isometry3d::Identity();
  Eigen::Vector3d inertia_B_ = Eigen::Vector3d::Zero();
  double convexity_ = 1.0;
  bool approximated_ = false;
  std::string description_;
  std::unique_ptr<detail::ObjectShape> shape_;
};

}  // namespace graspd::sim
