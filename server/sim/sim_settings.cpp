// graspd/server/sim/sim_settings.cpp: validation of the solver and drive settings.
#include "server/sim/sim_settings.h"

#include <cmath>

#include "server/common/check.h"
#include "server/common/strings.h"

namespace graspd::sim {
namespace {

void CheckNonNegative(double value, const char* owner, const char* name) {
  GRASPD_CHECK_ARG(std::isfinite(value) && value >= 0.0,
                   Cat(owner, ".", name, " = ", value, ": must be finite and >= 0"));
}
void CheckPositive(double value, const char* owner, const char* name) {
  GRASPD_CHECK_ARG(std::isfinite(value) && value > 0.0,
                   Cat(owner, ".", name, " = ", value, ": must be finite and > 0"));
}

}  // namespace

void ValidateSolverSettings(const SolverSettings& s) {
  GRASPD_CHECK_ARG(std::isfinite(s.time_step_s) && s.time_step_s > 0.0 && s.time_step_s <= 0.1,
                   Cat("SolverSettings.time_step_s = ", s.time_step_s, ": must lie in (0, 0.1] s"));
  GRASPD_CHECK_ARG(s.substeps >= 1 && s.substeps <= 1000,
                   Cat("SolverSettings.substeps = ", s.substeps, ": must lie in [1, 1000]"));
  GRASPD_CHECK_ARG(
      s.solver_iterations >= 1 && s.solver_iterations <= 10000,
      Cat("SolverSettings.solver_iterations = ", s.solver_iterations, ": must lie in [1, 10000]"));
  CheckNonNegative(s.residual_threshold, "SolverSettings", "residual_threshold");
  CheckPositive(s.erp, "SolverSettings", "erp");
  CheckNonNegative(s.cfm, "SolverSettings", "cfm");
  CheckPositive(s.coupling_erp, "SolverSettings", "coupling_erp");
  CheckNonNegative(s.warmstarting_factor, "SolverSettings", "warmstarting_factor");
  GRASPD_CHECK_ARG(s.island_batch_size >= 1 && s.island_batch_size <= 1000000,
                   Cat("SolverSettings.island_batch_size = ", s.island_batch_size,
                       ": must lie in [1, 1000000]"));
}

void ValidateHandDriveSettings(const HandDriveSettings& d) {
  CheckNonNegative(d.proximal_torque_nm, "HandDriveSettings", "proximal_torque_nm");
  CheckNonNegative(d.torque_switch_nm, "HandDriveSettings", "torque_switch_nm");
  CheckNonNegative(d.distal_torque_nm, "HandDriveSettings", "distal_torque_nm");
  CheckNonNegative(d.spread_torque_nm, "HandDriveSettings", "spread_torque_nm");
  CheckNonNegative(d.hold_torque_nm, "HandDriveSettings", "hold_torque_nm");
  CheckNonNegative(d.lock_torque_nm, "HandDriveSettings", "lock_torque_nm");
  CheckPositive(d.stall_speed_rad_s, "HandDriveSettings", "stall_speed_rad_s");
  CheckPositive(d.stall_time_s, "HandDriveSettings", "stall_time_s");
  CheckPositive(d.breakaway_time_s, "HandDriveSettings", "breakaway_time_s");
}

}  // namespace graspd::sim
