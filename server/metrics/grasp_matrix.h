// graspd/server/metrics/grasp_matrix.h: the grasp matrix G of hard-finger contacts and its
// singular-value measures.
//
// Math. G (6 x 3k) maps the contact forces f = [f_1; ...; f_k] (each in O) to the net wrench
// on the object, G f = sum_i [f_i; (p_OC_i - p_OR) x f_i / rho]:
//   G = [G_1 ... G_k],  G_i = [I_3; [p_OC_i - p_OR]x / rho].
// Expressing f_i in a contact frame R_i instead gives G_i R_i, which leaves G G^T and so every
// singular value unchanged; O is used. Measures (Roa and Suarez's review, 2015):
//   sigma_min  the smallest singular value: how close G is to losing a wrench direction
//              (0 with fewer than 2 contacts, and for any 2: torque about their line);
//   isotropy   sigma_min / sigma_max in [0, 1]: 1 when all directions are equally easy.
// The singular values come from the eigenvalues of the 6x6 G G^T (fixed size, no allocation).
//
// Units: G and sigma dimensionless (torque rows divided by rho, torque_reference.h).
#pragma once

#include <Eigen/Core>
#include <span>

#include "server/metrics/contact.h"
#include "server/metrics/torque_reference.h"

namespace graspd::metrics {

// @throws std::invalid_argument naming the bad field.
Eigen::Matrix<double, 6, Eigen::Dynamic> GraspMatrix(std::span<const Contact> contacts,
                                                     const TorqueReference& torque = {});

struct GraspMatrixConditioning {
  double sigma_min = 0.0;
  double sigma_max = 0.0;
  double isotropy = 0.0;  // sigma_min / sigma_max; 0 when sigma_max is 0
};

// @throws std::invalid_argument naming the bad field.
GraspMatrixConditioning GraspMatrixSingularValues(std::span<const Contact> contacts,
                                                  const TorqueReference& torque = {});

}  // namespace graspd::metrics
