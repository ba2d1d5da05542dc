// graspd/server/metrics/grasp_matrix.cpp: the grasp matrix and its singular values.
#include "server/metrics/grasp_matrix.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace graspd::metrics {
namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

double ValidatedTorqueLength(std::span<const Contact> contacts, const TorqueReference& torque) {
  ValidateContacts(contacts);
  ValidateTorqueReference(torque);
  return ResolveTorqueLength(contacts, torque);
}

}  // namespace

Eigen::Matrix<double, 6, Eigen::Dynamic> GraspMatrix(std::span<const Contact> contacts,
                                                     const TorqueReference& torque) {
  const double rho = ValidatedTorqueLength(contacts, torque);
  const auto k = static_cast<Eigen::Index>(contacts.size());
  Eigen::Matrix<double, 6, Eigen::Dynamic> g(6, 3 * k);
  for (Eigen::Index i = 0; i < k; ++i) {
    g.block<3, 3>(0, 3 * i).setIdentity();
    g.block<3, 3>(3, 3 * i) = Skew(contacts[i].p_OC - torque.p_OR) / rho;
  }
  return g;
}

GraspMatrixConditioning GraspMatrixSingularValues(std::span<const Contact> contacts,
                                                  const TorqueReference& torque) {
  const double rho = ValidatedTorqueLength(contacts, torque);
  // G G^T = sum_i [I, S_i^T; S_i, S_i S_i^T] with S_i = [r_i]x / rho, accumulated in place.
  Matrix6d ggt = Matrix6d::Zero();
  for (const Contact& c : contacts) {
    const Eigen::Matrix3d s = Skew(c.p_OC - torque.p_OR) / rho;
    ggt.topLeftCorner<3, 3>() += Eigen::Matrix3d::Identity();
    ggt.bottomLeftCorner<3, 3>() += s;
    ggt.topRightCorner<3, 3>() += s.transpose();
    ggt.bottomRightCorner<3, 3>() += s * s.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(ggt, Eigen::EigenvaluesOnly);
  GraspMatrixConditioning result;
  // Rounding can leave a zero eigenvalue slightly negative.
  result.sigma_min = std::sqrt(std::max(0.0, eig.eigenvalues()[0]));
  result.sigma_max = std::sqrt(std::max(0.0, eig.eigenvalues()[5]));
  // Fewer than 2 contacts give rank <= 3 exactly; do not report rounding noise as sigma_min.
  if (contacts.size() < 2) result.sigma_min = 0.0;
  result.isotropy = result.sigma_max > 0.0 ? result.sigma_min / result.sigma_max : 0.0;
  return result;
}

}  // namespace graspd::metrics
