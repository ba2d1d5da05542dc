// graspd/server/geometry/geometry_types.h: the small value types every object model shares.
//
// What. Axis-aligned boxes, bounding spheres, surface samples, closest-point results, rays and
// ray hits, and the sampling options. They are plain values; nothing here allocates.
//
// Frames and units. Every position and direction is in the object frame O (see
// server/common/frames.h), in metres; normals are unit vectors in O pointing out of the
// object. Names follow the house monogram rule: p_OS is the position of point S from O's
// origin, expressed in O; n_O a unit direction expressed in O.
//
// Invariants. An Aabb built from at least one point has min_O <= max_O componentwise; an empty
// Aabb (no points) has min_O = +inf and max_O = -inf so that Extend() works from it.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products
#include <cstdint>
#include <limits>

namespace graspd::geometry {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

// An axis-aligned bounding box in O.
struct Aabb {
  Eigen::Vector3d min_O = Eigen::Vector3d::Constant(kInfinity);
  Eigen::Vector3d max_O = Eigen::Vector3d::Constant(-kInfinity);

  bool empty() const { return (min_O.array() > max_O.array()).any(); }
  void Extend(const Eigen::Vector3d& p_O) {
    min_O = min_O.cwiseMin(p_O);
    max_O = max_O.cwiseMax(p_O);
  }
  Eigen::Vector3d center() const { return 0.5 * (min_O + max_O); }
  // Edge lengths along x, y, z (m).
  Eigen::Vector3d extent() const { return max_O - min_O; }
  double diagonal() const { return extent().norm(); }
  // True if p is inside the box grown by tolerance_m on every side.
  bool Contains(const Eigen::Vector3d& p_O, double tolerance_m = 0.0) const {
    return (p_O.array() >= min_O.array() - tolerance_m).all() &&
           (p_O.array() <= max_O.array() + tolerance_m).all();
  }
};

// A sphere containing the whole surface; not always the smallest one (see bounding_volumes.h).
struct BoundingSphere {
  Eigen::Vector3d p_OC = Eigen::Vector3d::Zero();  // centre
  double radius_m = 0.0;
};

// A point on the surface with its outward unit normal. (s, t) are the surface parameters for
// parametric objects (NaN otherwise); triangle is the mesh face for mesh objects (-1 otherwise).
// The normal is zero where the surface has none (the paper's particle).
struct SurfaceSample {
  Eigen::Vector3d p_OS = Eigen::Vector3d::Zero();
  Eigen::Vector3d n_O = Eigen::Vector3d::Zero();
  double s = kNaN;
  double t = kNaN;
  std::int32_t triangle = -1;
};

// The surface point S closest to a query point Q.
//  signed_distance_m > 0 outside the solid, < 0 inside (closed objects). For open surfaces
//  the sign says on which side of the surface Q is: positive on the side the normal points to.
//  n_O: the outward unit normal at S. Where S is on an edge or corner (box, mesh edges and
//  vertices) there is no single normal; n_O is then the direction from S to Q for Q outside
//  and from Q to S for Q inside (both point out of the solid), or the face normal if Q = S.
struct SurfaceQuery {
  Eigen::Vector3d p_OS = Eigen::Vector3d::Zero();
  Eigen::Vector3d n_O = Eigen::Vector3d::Zero();
  double signed_distance_m = kNaN;
  double s = kNaN;
  double t = kNaN;
  std::int32_t triangle = -1;
};

// A half-line p_OR + lambda * d_O, lambda in [0, max_distance_m]; d_O must be a unit vector.
struct Ray {
  Eigen::Vector3d p_OR = Eigen::Vector3d::Zero();
  Eigen::Vector3d d_O = Eigen::Vector3d::UnitZ();
  double max_distance_m = kInfinity;
};

// The first surface point met by a ray (from inside a closed object: where it leaves).
// n_O is the outward normal of the surface there, whichever way the ray crosses it.
struct RayHit {
  double distance_m = kNaN;
  Eigen::Vector3d p_OS = Eigen::Vector3d::Zero();
  Eigen::Vector3d n_O = Eigen::Vector3d::Zero();
  double s = kNaN;
  double t = kNaN;
  std::int32_t triangle = -1;
};

enum class SamplingMethod {
  // Points spread uniformly by surface area, drawn from a generator seeded with `seed`.
  kAreaUniform,
  // A fixed ceil(sqrt(count))^2 grid of cell centres in (s, t); parametric views only.
  kParameterGrid,
};

struct SamplingOptions {
  int count = 1024;  // number of samples wanted, in [1, kMaxSamples]
  SamplingMethod method = SamplingMethod::kAreaUniform;
  std::uint64_t seed = 0;  // the only source of randomness; the same seed gives the same samples

  static constexpr int kMaxSamples = 1 << 22;
};

}  // namespace graspd::geometry
