// graspd/server/metrics/equilibrium_residuals.cpp: the paper's equilibrium residuals.
#include "server/metrics/equilibrium_residuals.h"

#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "server/metrics/detail/validation.h"

namespace graspd::metrics {
namespace {

// The sums with forces_n[i], or with every force 1 when forces_n is empty.
EquilibriumResiduals Residuals(std::span<const Contact> contacts, std::span<const double> forces_n,
                               const TorqueReference& torque) {
  EquilibriumResiduals r;
  r.torque_length_m = ResolveTorqueLength(contacts, torque);
  double total = 0.0;
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const double f = forces_n.empty() ? 1.0 : forces_n[i];
    r.force_sum_O += f * contacts[i].n_O;
    r.moment_sum_O += (contacts[i].p_OC - torque.p_OR).cross(f * contacts[i].n_O);
    total += f;
  }
  if (total > 0.0) {
    r.force = r.force_sum_O.norm() / total;
    r.moment = r.moment_sum_O.norm() / (r.torque_length_m * total);
  }
  return r;
}

}  // namespace

EquilibriumResiduals EqualForceResiduals(std::span<const Contact> contacts,
                                         const TorqueReference& torque) {
  ValidateContacts(contacts);
  ValidateTorqueReference(torque);
  return Residuals(contacts, {}, torque);
}

EquilibriumResiduals WeightedForceResiduals(std::span<const Contact> contacts,
                                            std::span<const double> forces_n,
                                            const TorqueReference& torque) {
  ValidateContacts(contacts);
  ValidateTorqueReference(torque);
  detail::CheckValue(forces_n.size() == contacts.size(), static_cast<double>(forces_n.size()),
                     "forces_n.size()", "there must be one force per contact");
  for (std::size_t i = 0; i < forces_n.size(); ++i) {
    if (std::isfinite(forces_n[i]) && forces_n[i] >= 0.0) continue;
    detail::CheckValue(false, forces_n[i], "forces_n[" + std::to_string(i) + "]",
                       "normal-force magnitudes must be finite and >= 0");
  }
  return Residuals(contacts, forces_n, torque);
}

double SymmetricNormalsResidual(const Eigen::Vector3d& n1_O, const Eigen::Vector3d& n2_O,
                                const Eigen::Vector3d& n3_O) {
  const Eigen::Vector3d* normals[3] = {&n1_O, &n2_O, &n3_O};
  for (int a = 0; a < 3; ++a) {
    const std::string name = "n" + std::to_string(a + 1);
    detail::CheckFinite(*normals[a], name, "normals");
    const double norm = normals[a]->norm();
    detail::CheckValue(std::abs(norm - 1.0) <= kUnitNormalTolerance, norm, name + " norm",
                       "normals must be unit vectors (within 1e-6)");
  }
  // N3 N1 N3^-1 for unit vectors: the reflection of N1 about the line of N3.
  const Eigen::Vector3d reflected = 2.0 * n1_O.dot(n3_O) * n3_O - n1_O;
  return 0.5 * (reflected - n2_O).norm();
}

}  // namespace graspd::metrics
