// graspd/server/metrics/friction_cone.h: Coulomb friction at a point contact and its
// linearisation into a polyhedral cone.
//
// Math. A point contact with friction (hard finger) can push with any force f whose
// tangential part is at most mu times its normal part: |f - (f.n) n| <= mu (f.n). The metrics
// replace this circular cone by the pyramid spanned by `edges` forces on its surface,
//   f_j = n + mu (cos(theta_j) t1 + sin(theta_j) t2),  theta_j = 2 pi j / edges,
// an inscribed (conservative) cone. Every f_j has unit normal component: the metrics bound
// the normal force, as Ferrari and Canny do, so epsilon is in units of normal force.
//
// Tangent basis. t1 = unit(n x e_a) where e_a is the coordinate axis with the smallest
// |n_a| (the lowest index on ties), t2 = n x t1; (t1, t2, n) is right-handed and orthonormal.
// It is fixed so that results are reproducible; epsilon depends slightly on the cone's turn
// about n (less with more edges).
//
// Frames and units: n, t1, t2 and f_j in the object frame O; mu dimensionless; forces in units
// of the normal force. Invariants (ValidateFrictionCone): mu finite and >= 0;
// kMinConeEdges <= edges <= kMaxConeEdges. mu = 0 collapses every cone to its normal.
#pragma once

#include <Eigen/Core>

namespace graspd::metrics {

inline constexpr int kDefaultConeEdges = 8;
inline constexpr int kMinConeEdges = 3;
inline constexpr int kMaxConeEdges = 64;

struct FrictionCone {
  double mu = 0.5;                // Coulomb friction coefficient, dimensionless
  int edges = kDefaultConeEdges;  // edges of the linearised cone
};

// @throws std::invalid_argument naming "friction.mu" or "friction.edges".
void ValidateFrictionCone(const FrictionCone& cone);

struct TangentBasis {
  Eigen::Vector3d t1_O;
  Eigen::Vector3d t2_O;
};

// The basis documented above for a unit normal n_O.
TangentBasis MakeTangentBasis(const Eigen::Vector3d& n_O);

// Edge j (0 <= j < cone.edges) of the linearised cone at a unit normal n_O, in O.
Eigen::Vector3d ConeEdgeForce(const Eigen::Vector3d& n_O, const TangentBasis& basis,
                              const FrictionCone& cone, int j);

}  // namespace graspd::metrics
