// graspd/server/metrics/friction_cone.cpp: the linearised friction cone.
#include "server/metrics/friction_cone.h"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "server/metrics/detail/validation.h"

namespace graspd::metrics {

void ValidateFrictionCone(const FrictionCone& cone) {
  detail::CheckValue(std::isfinite(cone.mu) && cone.mu >= 0.0, cone.mu, "friction.mu",
                     "the friction coefficient must be finite and >= 0");
  detail::CheckValue(cone.edges >= kMinConeEdges && cone.edges <= kMaxConeEdges, cone.edges,
                     "friction.edges", "the linearised cone needs 3 to 64 edges");
}

TangentBasis MakeTangentBasis(const Eigen::Vector3d& n_O) {
  int axis = 0;
  for (int a = 1; a < 3; ++a) {
    if (std::abs(n_O[a]) < std::abs(n_O[axis])) axis = a;
  }
  // The axis least aligned with n keeps n x e_a well away from zero (|n x e_a| >= sqrt(2/3)).
  const Eigen::Vector3d t1 = n_O.cross(Eigen::Vector3d::Unit(axis)).normalized();
  return {t1, n_O.cross(t1)};
}

Eigen::Vector3d ConeEdgeForce(const Eigen::Vector3d& n_O, const TangentBasis& basis,
                              const FrictionCone& cone, int j) {
  const double theta = 2.0 * std::numbers::pi * j / cone.edges;
  return n_O + cone.mu * (std::cos(theta) * basis.t1_O + std::sin(theta) * basis.t2_O);
}

}  // namespace graspd::metrics
