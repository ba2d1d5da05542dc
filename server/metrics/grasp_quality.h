// graspd/server/metrics/grasp_quality.h: every analytic metric of a grasp in one call, the
// entry point plugins and the service use.
//
// What. From contacts (contact.h), friction (friction_cone.h) and the torque reference
// (torque_reference.h) it returns force closure, Ferrari-Canny eps1 and epsinf (epsilon.h),
// the GWS volume (gws_volume.h), the grasp-matrix measures (grasp_matrix.h) and the paper's
// equal-force equilibrium residuals (equilibrium_residuals.h). W1's hull is shared: with the
// volume requested (and HullMethod::kAuto) one qhull run gives both the volume and eps1;
// without it eps1 uses the cheaper method of epsilon.h.
//
// Threading and allocation (Pinocchio's Model/Data split): GraspQualityWorkspace holds the
// reusable buffers and the qhull state; use one per thread. After the first grasp of a given
// size, the enumeration paths do not allocate (qhull allocates for each hull and frees it at
// the next).
// Units as in the headers above; everything in the object frame O.
#pragma once

#include <span>

#include "server/metrics/convex_hull.h"
#include "server/metrics/epsilon.h"
#include "server/metrics/equilibrium_residuals.h"
#include "server/metrics/grasp_matrix.h"
#include "server/metrics/wrench_space.h"

namespace graspd::metrics {

struct GraspQualityOptions {
  FrictionCone friction;
  TorqueReference torque;
  EpsilonOptions epsilon;
  bool compute_epsilon_linf = true;
  bool compute_volume = true;
};

struct GraspQuality {
  bool force_closure = false;
  double epsilon_l1 = 0.0;    // normal-force units
  double epsilon_linf = 0.0;  // normal-force units; 0 when not computed
  double gws_volume = 0.0;    // (normal-force units)^6; 0 when not computed
  GraspMatrixConditioning grasp_matrix;
  EquilibriumResiduals residuals;
  double torque_length_m = 1.0;  // the rho used
};

struct GraspQualityWorkspace {
  WrenchSpace wrenches;
  ConvexHull6 hull;
};

// @throws std::invalid_argument naming the bad field (see the headers above).
// @throws std::runtime_error if qhull fails.
GraspQuality EvaluateGraspQuality(std::span<const Contact> contacts,
                                  const GraspQualityOptions& options,
                                  GraspQualityWorkspace& workspace);

}  // namespace graspd::metrics
