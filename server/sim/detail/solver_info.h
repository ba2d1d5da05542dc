// graspd/server/sim/detail/solver_info.h: SolverSettings (sim_settings.h) as Bullet's solver
// info, the same for every world graspd builds (the trials' and the servo's).
//
// Internal to server/sim (includes Bullet). What Bullet does with each field, as read in its
// 3.24 sources:
//  * every hand row is a multibody row: contacts use m_erp2 (normal) and m_frictionERP, motors,
//    limits and gears m_erp - all set to settings.erp;
//  * SOLVER_USE_ARTICULATED_WARMSTARTING starts a multibody contact's normal row from
//    warmstarting_factor times last step's impulse, scaled by the ratio of the two steps'
//    right-hand sides when they are within a factor of two of each other, else from zero; its
//    lateral and torsional rows always start from zero (m_articulatedWarmstartingFactor;
//    SOLVER_USE_WARMSTARTING alone only reaches rigid-rigid contacts, of which a trial has
//    none); motor, limit and gear rows start from the factor times their last impulses;
//  * the torsional (spinning) friction rows are only iterated with SOLVER_USE_2_FRICTION_
//    DIRECTIONS and implicit cone friction (no SOLVER_DISABLE_IMPLICIT_CONE_FRICTION): without
//    them Bullet would build those rows and never solve them (tests/sim/
//    contact_materials_test.cpp spins a ball on a link past its torsional limit and not below);
//  * split impulse is off (Bullet has none for multibody contacts).
#pragma once

#include "server/sim/detail/bullet.h"
#include "server/sim/sim_settings.h"

namespace graspd::sim::detail {

inline void ApplySolverSettings(const SolverSettings& settings, btContactSolverInfo& info) {
  info.m_timeStep = settings.time_step_s;
  info.m_numIterations = settings.solver_iterations;
  info.m_erp = settings.erp;
  info.m_erp2 = settings.erp;
  info.m_frictionERP = settings.erp;
  info.m_globalCfm = settings.cfm;
  info.m_splitImpulse = false;
  info.m_warmstartingFactor = settings.warmstarting_factor;
  info.m_articulatedWarmstartingFactor = settings.warmstarting_factor;
  info.m_leastSquaresResidualThreshold = settings.residual_threshold;
  info.m_minimumSolverBatchSize = settings.island_batch_size;
  info.m_restitution = 0.0;
  info.m_solverMode = SOLVER_USE_WARMSTARTING | SOLVER_USE_ARTICULATED_WARMSTARTING |
                      SOLVER_USE_2_FRICTION_DIRECTIONS;
}

}  // namespace graspd::sim::detail
