// graspd/server/geometry/primitives.h: sphere, box, cylinder and capsule, exactly.
//
// What. Closed-form geometry of the four primitive solids, each centred on O with its axis
// (cylinder, capsule) along z:
//   Sphere   radius r                     V = 4/3 pi r^3,  A = 4 pi r^2
//   Box      full edge lengths (x, y, z)  V = x y z,       A = 2 (xy + yz + zx)
//   Cylinder radius r, length L           V = pi r^2 L,    A = 2 pi r L + 2 pi r^2
//   Capsule  radius r, length L between the hemisphere centres
//                                         V = pi r^2 L + 4/3 pi r^3,  A = 2 pi r L + 4 pi r^2
// Second moments about the centre (unit density) follow from int x^2 dV per axis:
//   sphere V r^2/5 each; box V x^2/12, ...; cylinder V r^2/4 (x, y) and V L^2/12 (z);
//   capsule: cylinder part plus the two hemispheres moved to z = +-L/2 (parallel axes).
// Queries are exact: closest point and signed distance, first ray hit, bounding box and
// sphere, and area-uniform sampling (exact, seeded). Each primitive also has an equivalent
// parametric surface (surface_library.h) for consumers that search over (s, t).
// Units: metres; frame O. Values are plain structs; ValidatePrimitive checks the sizes, and
// the functions below assume it has (PrimitiveObject::Create calls it).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "server/geometry/geometry_types.h"
#include "server/geometry/mass_properties.h"
#include "server/geometry/parametric_surface.h"

namespace graspd::geometry {

struct Sphere {
  double radius_m = 0.04;
};
struct Box {
  Eigen::Vector3d size_m{0.06, 0.08, 0.1};  // full edge lengths along x, y, z
};
struct Cylinder {
  double radius_m = 0.03;
  double length_m = 0.1;
};
struct Capsule {
  double radius_m = 0.02;
  double length_m = 0.08;  // between the hemisphere centres
};
using Primitive = std::variant<Sphere, Box, Cylinder, Capsule>;

// @throws std::invalid_argument naming the field if a size is not finite or outside
//         [kMinLibrarySize_m, kMaxLibrarySize_m] (revolution_surface.h).
void ValidatePrimitive(const Primitive& primitive);
std::string PrimitiveName(const Primitive& primitive);  // "sphere", "box", ...

MomentIntegrals PrimitiveVolumeIntegrals(const Primitive& primitive);
double PrimitiveSurfaceArea(const Primitive& primitive);
Aabb PrimitiveBoundingBox(const Primitive& primitive);
BoundingSphere PrimitiveBoundingSphere(const Primitive& primitive);

SurfaceQuery PrimitiveClosestPoint(const Primitive& primitive, const Eigen::Vector3d& p_OQ);
std::optional<RayHit> PrimitiveCastRay(const Primitive& primitive, const Ray& ray);
// `count` samples uniform by area, from SeededRandom(seed).
std::vector<SurfaceSample> SamplePrimitiveSurface(const Primitive& primitive, int count,
                                                  std::uint64_t seed);
// The same shape as a parametric surface (sphere, box, cylinder or capsule surface).
std::shared_ptr<const ParametricSurface> PrimitiveAsParametric(const Primitive& primitive);

}  // namespace graspd::geometry
