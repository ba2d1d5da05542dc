#include "server/geometry/mass_properties.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <string>

#include "server/common/check.h"

namespace graspd::geometry {

Eigen::Vector3d MomentIntegrals::centroid() const {
  return measure != 0.0 ? Eigen::Vector3d(first_O / measure) : Eigen::Vector3d::Zero();
}

MomentIntegrals& MomentIntegrals::operator+=(const MomentIntegrals& other) {
  measure += other.measure;
  first_O += other.first_O;
  second_O += other.second_O;
  return *this;
}

// int (p + d) = m1 + V d;  int (p + d)(p + d)^T = S + m1 d^T + d m1^T + V d d^T.
MomentIntegrals MomentIntegrals::Translated(const Eigen::Vector3d& p_OD) const {
  MomentIntegrals out;
  out.measure = measure;
  out.first_O = first_O + measure * p_OD;
  out.second_O = second_O + first_O * p_OD.transpose() + p_OD * first_O.transpose() +
                 measure * p_OD * p_OD.transpose();
  return out;
}

Eigen::Matrix3d CentralInertiaPerDensity(const MomentIntegrals& integrals) {
  const Eigen::Vector3d c = integrals.centroid();
  const Eigen::Matrix3d s_c = integrals.second_O - integrals.measure * c * c.transpose();
  Eigen::Matrix3d inertia = s_c.trace() * Eigen::Matrix3d::Identity() - s_c;
  return 0.5 * (inertia + inertia.transpose());  // exact symmetry for the eigen-solver
}

MassProperties MassFromDensity(const MomentIntegrals& solid, double density_kg_m3) {
  GRASPD_CHECK_ARG(
      std::isfinite(density_kg_m3) && density_kg_m3 > 0.0,
      "density_kg_m3 = " + std::to_string(density_kg_m3) + " must be a positive finite number");
  GRASPD_CHECK_ARG(solid.measure > 0.0, "the solid has no positive volume (volume_m3 = " +
                                            std::to_string(solid.measure) + ")");
  MassProperties out;
  out.mass_kg = density_kg_m3 * solid.measure;
  out.p_OCm = solid.centroid();
  out.I_Cm_O = density_kg_m3 * CentralInertiaPerDensity(solid);
  return out;
}

MassProperties MassFromTotalMass(const MomentIntegrals& solid, double mass_kg) {
  GRASPD_CHECK_ARG(std::isfinite(mass_kg) && mass_kg > 0.0,
                   "mass_kg = " + std::to_string(mass_kg) + " must be a positive finite number");
  GRASPD_CHECK_ARG(solid.measure > 0.0, "the solid has no positive volume (volume_m3 = " +
                                            std::to_string(solid.measure) + ")");
  return MassFromDensity(solid, mass_kg / solid.measure);
}

PrincipalAxes ComputePrincipalAxes(const Eigen::Matrix3d& tensor, const Eigen::Vector3d& centre) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(0.5 * (tensor + tensor.transpose()));
  PrincipalAxes out;
  out.p_OP = centre;
  out.moments = solver.eigenvalues();  // ascending, by Eigen's contract
  Eigen::Matrix3d axes = solver.eigenvectors();
  for (int k = 0; k < 2; ++k) {
    Eigen::Index largest = 0;
    axes.col(k).cwiseAbs().maxCoeff(&largest);
    if (axes(largest, k) < 0.0) axes.col(k) = -axes.col(k);
  }
  axes.col(2) = axes.col(0).cross(axes.col(1)).normalized();
  out.R_OP = axes;
  return out;
}

MomentIntegrals MeshVolumeIntegrals(const TriangleMesh& mesh) {
  if (mesh.triangles.empty()) return {};
  const Eigen::Vector3d r = BoundingBox(mesh).center();
  MomentIntegrals about_r;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const Eigen::Vector3d u = mesh.corner(i, 0) - r;
    const Eigen::Vector3d v = mesh.corner(i, 1) - r;
    const Eigen::Vector3d w = mesh.corner(i, 2) - r;
    const double det = u.dot(v.cross(w));
    const Eigen::Vector3d sum = u + v + w;
    about_r.measure += det / 6.0;
    about_r.first_O += det / 24.0 * sum;
    about_r.second_O +=
        det / 120.0 *
        (u * u.transpose() + v * v.transpose() + w * w.transpose() + sum * sum.transpose());
  }
  return about_r.Translated(r);
}

// Per triangle of area A: int p dA = A (a+b+c)/3, int p p^T dA = A/12 (sum v v^T + s s^T).
MomentIntegrals MeshSurfaceIntegrals(const TriangleMesh& mesh) {
  if (mesh.triangles.empty()) return {};
  const Eigen::Vector3d r = BoundingBox(mesh).center();
  MomentIntegrals about_r;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const Eigen::Vector3d u = mesh.corner(i, 0) - r;
    const Eigen::Vector3d v = mesh.corner(i, 1) - r;
    const Eigen::Vector3d w = mesh.corner(i, 2) - r;
    const double area = 0.5 * (v - u).cross(w - u).norm();
    const Eigen::Vector3d sum = u + v + w;
    about_r.measure += area;
    about_r.first_O += area / 3.0 * sum;
    about_r.second_O +=
        area / 12.0 *
        (u * u.transpose() + v * v.transpose() + w * w.transpose() + sum * sum.transpose());
  }
  return about_r.Translated(r);
}

}  // namespace graspd::geometry
