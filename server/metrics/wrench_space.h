// graspd/server/metrics/wrench_space.h: the primitive wrenches of a grasp, the points whose
// hulls define force closure, epsilon and the grasp wrench space volume.
//
// Math. Contact i at p_i = p_OC_i with inward normal n_i and cone edges f_ij
// (friction_cone.h) contributes the primitive wrenches
//   w_ij = [f_ij; (p_i - p_OR) x f_ij / rho],   j = 0 .. m_i - 1,
// with rho from torque_reference.h. m_i is the number of cone edges, or 1 when mu = 0 (the
// edges coincide and are stored once). Because w is linear in f, contact i's wrenches lie on
// a regular m_i-gon centred at c_i = D_i n_i with axes a1_i = D_i t1_i and a2_i = D_i t2_i,
// where D_i = [I; [p_i - p_OR]x / rho]; the facet enumeration of epsilon.h uses that structure.
//
// Ranks. affine_rank() is the dimension of the affine hull of all w_ij, linear_rank() of
// their linear span, both decided with kRankTolerance on the singular values relative to the
// largest. Force closure needs affine rank 6; below it every hull is flat: epsilon 0, volume 0.
//
// Frames and units: all vectors in the object frame O; wrenches in units of normal force
// (torques divided by rho). WrenchSpace is a reusable buffer in the style of a Pinocchio Data:
// Assign() keeps its storage, so re-filling it for grasps of the same size does not allocate.
// Not synchronised: one WrenchSpace per thread.
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "server/metrics/contact.h"
#include "server/metrics/friction_cone.h"
#include "server/metrics/torque_reference.h"

namespace graspd::metrics {

using Vector6d = Eigen::Matrix<double, 6, 1>;

// Singular values below this fraction of the largest count as zero in the rank tests
// (computed from 6x6 scatter matrices, whose eigenvalues carry the square of it: 1e-14, a
// hundred times the eigen solver's rounding).
inline constexpr double kRankTolerance = 1e-7;

class WrenchSpace {
 public:
  WrenchSpace() = default;

  // Fills the wrench space of a grasp.
  // @throws std::invalid_argument naming the bad field (contacts[i].*, friction.*, torque.*).
  void Assign(std::span<const Contact> contacts, const FrictionCone& cone,
              const TorqueReference& torque);

  int num_contacts() const { return static_cast<int>(first_.size()) - 1; }
  int num_wrenches() const { return first_.empty() ? 0 : first_.back(); }
  // m_i and the index of w_i0 in wrenches().
  int points_of(int i) const { return first_[i + 1] - first_[i]; }
  int first_of(int i) const { return first_[i]; }
  // All primitive wrenches as the columns of a 6 x num_wrenches() matrix.
  Eigen::Map<const Eigen::Matrix<double, 6, Eigen::Dynamic>> wrenches() const {
    return {wrenches_.data(), 6, num_wrenches()};
  }
  Eigen::Map<const Vector6d> wrench(int k) const {
    return Eigen::Map<const Vector6d>(&wrenches_[6 * k]);
  }
  const Vector6d& centre(int i) const { return centre_[i]; }
  const Vector6d& axis1(int i) const { return axis1_[i]; }
  const Vector6d& axis2(int i) const { return axis2_[i]; }
  double mu() const { return mu_; }
  double torque_length_m() const { return rho_; }
  int affine_rank() const { return affine_rank_; }
  int linear_rank() const { return linear_rank_; }

 private:
  std::vector<double> wrenches_;  // 6 per wrench, column-major
  std::vector<int> first_{0};     // first_[i] = index of w_i0; first_.back() = count
  std::vector<Vector6d> centre_, axis1_, axis2_;
  double mu_ = 0.0;
  double rho_ = 1.0;
  int affine_rank_ = 0;
  int linear_rank_ = 0;
};

}  // namespace graspd::metrics
