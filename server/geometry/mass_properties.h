// graspd/server/geometry/mass_properties.h: volume and surface integrals, mass, inertia and
// principal axes.
//
// What. The moments of a solid of unit density, from which every mass property follows:
//   volume V = int dV,  first moment m1 = int p dV,  second moment S = int p p^T dV,
// all about O's origin, in O axes. With density rho: mass m = rho V, centre of mass
// p_OCm = m1 / V, inertia about O I_O = rho (tr(S) 1 - S), and about the centre of mass
// I_Cm = I_O - m (|c|^2 1 - c c^T) with c = p_OCm (parallel-axis theorem).
// The same three integrals over a surface (dA instead of dV) describe a thin shell of unit
// areal density; open surfaces, which have no solid, use them for a centroid and axes.
//
// Meshes (divergence theorem). A closed, outward-oriented triangle mesh is the signed sum of
// the tetrahedra (r, a, b, c) over its triangles, for any reference point r; per tetrahedron
// with edge vectors u = a-r, v = b-r, w = c-r and D = u . (v x w):
//   V = D / 6,   int (p - r) dV = D / 24 (u + v + w),
//   int (p - r)(p - r)^T dV = D / 120 (u u^T + v v^T + w w^T + (u+v+w)(u+v+w)^T),
// summed about r and then shifted to O (MomentIntegrals::Translated).
// r is the bounding-box centre, so coordinates far from O do not cost precision.
//
// Units: metres, m^3, kilograms, kg m^2. Frame: object frame O.
#pragma once

#include <Eigen/Core>

#include "server/geometry/mesh.h"

namespace graspd::geometry {

// int 1, int p, int p p^T over a region (dV for solids, dA for surfaces), about O.
struct MomentIntegrals {
  double measure = 0.0;  // volume (m^3) or area (m^2)
  Eigen::Vector3d first_O = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second_O = Eigen::Matrix3d::Zero();

  // first_O / measure; zero when the measure is zero.
  Eigen::Vector3d centroid() const;
  MomentIntegrals& operator+=(const MomentIntegrals& other);
  // The same region moved by p_OD (every point p becomes p + p_OD).
  MomentIntegrals Translated(const Eigen::Vector3d& p_OD) const;
};

struct MassProperties {
  double mass_kg = 0.0;
  Eigen::Vector3d p_OCm = Eigen::Vector3d::Zero();   // centre of mass
  Eigen::Matrix3d I_Cm_O = Eigen::Matrix3d::Zero();  // inertia about Cm, O axes, kg m^2
};

// Principal frame P: origin p_OP at the centre, axes the columns of R_OP (right-handed,
// orthonormal), ordered by ascending moment. Each axis' sign is fixed so its largest
// component is positive, which makes the frame deterministic; the third axis is then set to
// x cross y so that R_OP is a rotation.
struct PrincipalAxes {
  Eigen::Vector3d p_OP = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_OP = Eigen::Matrix3d::Identity();
  Eigen::Vector3d moments = Eigen::Vector3d::Zero();  // ascending
};

// Unit-density inertia about the centroid from moment integrals: tr(S_c) 1 - S_c, where S_c is
// the second moment about the centroid.
Eigen::Matrix3d CentralInertiaPerDensity(const MomentIntegrals& integrals);

// @throws std::invalid_argument if the volume is not positive or density_kg_m3 is not a
//         positive finite number.
MassProperties MassFromDensity(const MomentIntegrals& solid, double density_kg_m3);
// @throws std::invalid_argument if the volume is not positive or mass_kg is not positive
//         and finite.
MassProperties MassFromTotalMass(const MomentIntegrals& solid, double mass_kg);

// Eigen-decomposition of a symmetric 3x3 tensor (inertia or covariance) about `centre`.
PrincipalAxes ComputePrincipalAxes(const Eigen::Matrix3d& tensor, const Eigen::Vector3d& centre);

// Volume integrals of the solid bounded by a closed, outward-oriented mesh. For an open mesh
// the result depends on the reference point and means nothing; callers check closure first.
MomentIntegrals MeshVolumeIntegrals(const TriangleMesh& mesh);
// Area integrals of the mesh surface (any mesh).
MomentIntegrals MeshSurfaceIntegrals(const TriangleMesh& mesh);

}  // namespace graspd::geometry
