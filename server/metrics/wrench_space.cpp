// graspd/server/metrics/wrench_space.cpp: primitive wrenches and their ranks.
#include "server/metrics/wrench_space.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

namespace graspd::metrics {
namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

// Numerical rank of a 6x6 scatter matrix: eigenvalues are squared singular values.
int ScatterRank(const Matrix6d& scatter) {
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(scatter, Eigen::EigenvaluesOnly);
  const auto& lambda = eig.eigenvalues();  // ascending
  const double largest = lambda[5];
  if (!(largest > 0.0)) return 0;
  int rank = 0;
  for (int r = 0; r < 6; ++r) {
    if (lambda[r] > kRankTolerance * kRankTolerance * largest) ++rank;
  }
  return rank;
}

Vector6d Wrench(const Eigen::Vector3d& f, const Eigen::Vector3d& r, double inv_rho) {
  Vector6d w;
  w << f, r.cross(f) * inv_rho;
  return w;
}

}  // namespace

void WrenchSpace::Assign(std::span<const Contact> contacts, const FrictionCone& cone,
                         const TorqueReference& torque) {
  ValidateContacts(contacts);
  ValidateFrictionCone(cone);
  ValidateTorqueReference(torque);
  mu_ = cone.mu;
  rho_ = ResolveTorqueLength(contacts, torque);
  const double inv_rho = 1.0 / rho_;
  const int k = static_cast<int>(contacts.size());
  const int m = cone.mu > 0.0 ? cone.edges : 1;  // mu = 0: all edges are the normal

  first_.resize(k + 1);
  centre_.resize(k);
  axis1_.resize(k);
  axis2_.resize(k);
  wrenches_.resize(static_cast<std::size_t>(6 * k * m));
  for (int i = 0; i < k; ++i) {
    const Eigen::Vector3d r = contacts[i].p_OC - torque.p_OR;
    const Eigen::Vector3d& n = contacts[i].n_O;
    const TangentBasis basis = MakeTangentBasis(n);
    first_[i] = i * m;
    centre_[i] = Wrench(n, r, inv_rho);
    axis1_[i] = Wrench(basis.t1_O, r, inv_rho);
    axis2_[i] = Wrench(basis.t2_O, r, inv_rho);
    for (int j = 0; j < m; ++j) {
      const Eigen::Vector3d f = m == 1 ? n : ConeEdgeForce(n, basis, cone, j);
      Eigen::Map<Vector6d> column(&wrenches_[static_cast<std::size_t>(6 * (i * m + j))]);
      column = Wrench(f, r, inv_rho);
    }
  }
  first_[k] = k * m;

  const int n = num_wrenches();
  if (n == 0) {
    affine_rank_ = linear_rank_ = 0;
    return;
  }
  const auto w = wrenches();
  const Vector6d mean = w.rowwise().mean();
  Matrix6d linear = Matrix6d::Zero(), affine = Matrix6d::Zero();
  for (int c = 0; c < n; ++c) {
    const Vector6d d = w.col(c) - mean;
    linear.noalias() += w.col(c) * w.col(c).transpose();
    affine.noalias() += d * d.transpose();
  }
  linear_rank_ = ScatterRank(linear);
  // The affine hull of n points has dimension rank(centred scatter); a single point has 0.
  affine_rank_ = ScatterRank(affine);
}

}  // namespace graspd::metrics
