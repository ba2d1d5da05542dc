// graspd/server/metrics/equilibrium_residuals.h: how far a set of contacts is from the
// paper's equilibrium conditions (section 7), as normalised residuals.
//
// Math. With normal forces of magnitude F_i along the inward normals n_i (the paper's
// low-friction approximation F ~ F_n):
//   force sum    S_F = sum_i F_i n_i                              (eq. 43; eq. 49)
//   moment sum   S_M = sum_i (p_OC_i - p_OR) x F_i n_i            (eq. 44; eq. 46)
//   residuals    force  = |S_F| / sum_i F_i                        in [0, 1]
//                moment = |S_M| / (rho sum_i F_i)                  (rho: torque_reference.h)
// Eq. 43/44 take equal forces (F_i = 1, so the force residual is |sum n_i| / k). The paper
// writes the moment with the wedge H ^ N; its magnitude is that of the cross product (H ^ N
// = (H x N) I_e), so the cross product is used. Eq. 44 takes moments about O's origin, eq. 46
// about Cm: pass the point as p_OR. Styles two and three give forces, e.g. F3 = 2 F1 = 2 F2
// (eq. 50). Eq. 49 is printed as N3 F3 = N1 F1 + N2 F2, which with N1 = N2 = -N3 (eq. 51)
// and eq. 50 would read 2 F1 N3 = -2 F1 N3; it is read as the balance S_F = 0 above.
// Eq. 47 (two normals symmetric about the third, N3 N1 N3^-1 = N2): for unit vectors the
// sandwich N3 N1 N3 is 2 (N1.N3) N3 - N1, the reflection of N1 about N3's line; its residual
// is |2 (N1.N3) N3 - N1 - N2| / 2 in [0, 1].
// No contacts, or all forces 0: both residuals 0 (nothing to balance).
//
// Frames and units: vectors in O; S_F in the unit of the forces (N, or 1 for equal forces);
// S_M in that unit times metres; residuals dimensionless.
#pragma once

#include <Eigen/Core>
#include <span>

#include "server/metrics/contact.h"
#include "server/metrics/torque_reference.h"

namespace graspd::metrics {

struct EquilibriumResiduals {
  Eigen::Vector3d force_sum_O = Eigen::Vector3d::Zero();   // S_F
  Eigen::Vector3d moment_sum_O = Eigen::Vector3d::Zero();  // S_M about p_OR
  double force = 0.0;                                      // |S_F| / sum F_i
  double moment = 0.0;                                     // |S_M| / (rho sum F_i)
  double torque_length_m = 1.0;                            // the rho used
};

// Equal forces (eqs. 43, 44).
// @throws std::invalid_argument naming the bad field.
EquilibriumResiduals EqualForceResiduals(std::span<const Contact> contacts,
                                         const TorqueReference& torque = {});

// Given normal-force magnitudes forces_n[i] >= 0 (N), e.g. {1, 1, 2} for eq. 50.
// @throws std::invalid_argument naming the bad field, including "forces_n" when its size
//   differs from the contacts' or forces_n[i] is negative or not finite.
EquilibriumResiduals WeightedForceResiduals(std::span<const Contact> contacts,
                                            std::span<const double> forces_n,
                                            const TorqueReference& torque = {});

// Eq. 47 residual for unit normals n1, n2 (the symmetric pair) and n3 (the axis), in O.
// @throws std::invalid_argument naming "n1", "n2" or "n3" if not finite and unit.
double SymmetricNormalsResidual(const Eigen::Vector3d& n1_O, const Eigen::Vector3d& n2_O,
                                const Eigen::Vector3d& n3_O);

}  // namespace graspd::metrics
