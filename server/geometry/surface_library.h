// graspd/server/geometry/surface_library.h: ready-made parametric surfaces H(s, t).
//
// What. The paper's Table 1 and the quadrics and other closed shapes graspd plans on. Each
// factory validates its named sizes (metres: finite, in [kMinLibrarySize_m,
// kMaxLibrarySize_m]) and returns an immutable surface shared between threads. Surfaces of
// revolution (cylinder, cone, capsule, cup, glass, bottle) are in revolution_surface.h,
// included here.
//
// Parameter mapping. Unless stated, s runs bottom to top (z increasing) and t runs once
// counter-clockwise about +z seen from above, starting on +x: that makes eq. 42 outward
// (orientation +1, parametric_surface.h). Closed shapes are centred on O; shapes that stand
// (cone, cup, glass, bottle) have their base on the plane z = 0.
//
// Table 1 (unitless in the paper; read here as metres):
//   particle  H = 3 e1 + 4 e2 + 5 e3                     Cm = (3, 4, 5)
//   cylinder  H = cos(t) e1 + sin(t) e2 + s e3           paper_table1: t is an angle in
//             radians in [0, 1], an arc of 57.3 deg; Cm = (sin 1, 1 - cos 1, 1/2).
//             full_surface: angle 2 pi t, the whole open tube of radius 1 m, height 1 m;
//             Cm = (0, 0, 1/2). Neither has caps: both are open surfaces.
//   plane     H = t e1 + s e2 + (3 s + 4 t + 2) e3         Cm = (1/2, 1/2, 11/2)
// For all three, eq. 42 as printed already points "out" (radially for the cylinder, to +z
// for the plane: N = (-4, -3, 1)), so their orientation is +1 too.
//
// Superquadric (Barr): x = a c(eta)^e1 c(w)^e2, y = b c(eta)^e1 s(w)^e2, z = c s(eta)^e1,
// with signed powers; e1 = e2 = 1 is the ellipsoid, small exponents tend to a box, e = 2 to
// an octahedron. Latitude eta climbs from -pi/2 to pi/2 as s goes 0 -> 1 and longitude w
// turns once as t goes 0 -> 1, but not uniformly: within each half of s and each quarter of
// t the angle follows u^k / (u^k + (1-u)^k) with k = 2 / e (at least 1), which crowds the
// parameter lines towards the creases and makes the surface smooth in (s, t) there (the
// plain angles give slopes like |u|^(e-1), infinite at the creases for e < 1).
#pragma once

#include <Eigen/Core>
#include <memory>

#include "server/geometry/parametric_surface.h"
#include "server/geometry/revolution_surface.h"

namespace graspd::geometry {

enum class TableOneMapping {
  kPaperTable1,  // exactly as printed
  kFullSurface,  // parameters stretched to cover the whole surface (see above)
};

std::shared_ptr<const ParametricSurface> MakeTableOneParticle();
std::shared_ptr<const ParametricSurface> MakeTableOneCylinder(TableOneMapping mapping);
std::shared_ptr<const ParametricSurface> MakeTableOnePlane();

struct SphereSurfaceParams {
  double radius_m = 0.04;
};
// H = r (sin phi cos w, sin phi sin w, cos phi), phi = pi (1 - s), w = 2 pi t.
// @throws std::invalid_argument naming the parameter if a size is out of range.
std::shared_ptr<const ParametricSurface> MakeSphereSurface(const SphereSurfaceParams& params);

struct EllipsoidSurfaceParams {
  Eigen::Vector3d semi_axes_m{0.05, 0.04, 0.03};
};
// The sphere's mapping scaled by the semi-axes. @throws std::invalid_argument.
std::shared_ptr<const ParametricSurface> MakeEllipsoidSurface(const EllipsoidSurfaceParams& params);

struct BoxSurfaceParams {
  Eigen::Vector3d size_m{0.06, 0.08, 0.1};  // full edge lengths along x, y, z
};
// H = (rho(s) C(t), z(s)): C(t) walks the rectangle's perimeter counter-clockwise by arc
// length from the middle of the +x face; s climbs the bottom face (rho 0 -> 1 at z = -z/2),
// the sides, then the top face (rho 1 -> 0), by arc length with each face counted as
// (x + y) / 4 long. Breaks at the edges make quadrature and tessellation exact.
// @throws std::invalid_argument.
std::shared_ptr<const ParametricSurface> MakeBoxSurface(const BoxSurfaceParams& params);

struct TorusSurfaceParams {
  double major_radius_m = 0.05;   // axis to tube centre
  double minor_radius_m = 0.015;  // tube radius, < major_radius_m
};
// rho = R + r cos(v), z = r sin(v), v = 2 pi s - pi/2 (s starts at the bottom of the tube).
// @throws std::invalid_argument.
std::shared_ptr<const ParametricSurface> MakeTorusSurface(const TorusSurfaceParams& params);

struct SuperquadricSurfaceParams {
  Eigen::Vector3d semi_axes_m{0.04, 0.04, 0.04};
  double epsilon1 = 0.5;  // north-south roundness, in [0.1, 4]
  double epsilon2 = 0.5;  // east-west roundness, in [0.1, 4]
};
// @throws std::invalid_argument.
std::shared_ptr<const ParametricSurface> MakeSuperquadricSurface(
    const SuperquadricSurfaceParams& params);

}  // namespace graspd::geometry
