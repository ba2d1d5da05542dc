// graspd/server/sim/sim_settings.h: the physics engine's settings and the hand's drives, each
// number with the reason for its default.
//
// Solver (SolverSettings). Bullet's btMultiBodyDynamicsWorld with its sequential-impulse
// (projected Gauss-Seidel) multibody solver, stepped with a fixed step (one physics step per
// call, never Bullet's variable-step accumulator, so a trial is a pure function of its
// request). The defaults were chosen by measurement (bench/sim/settings_study.cpp: nine trials
// - the 35 mm cylinder under shake at mu 0.05, 0.1, 0.5, under lift at 3, 8 and 12 kg, a sphere
// under shake, a box under gravity6, a capsule under tug - against 1 kHz with 100 iterations as
// the reference). Measured with graspd's exact box/cylinder and cylinder/cylinder contacts
// (detail/narrow_phases.h) and the torsional friction trial.h documents (contact_materials.h)
// on the shared development machine (CPU time, quiet but noisy):
//     setting        agree   mean / max |slip - reference|   us per step
//     240 Hz x 8     8/9       3.9 / 14 mm                     34
//     240 Hz x 12    8/9       2.3 / 14 mm                     39      <- default
//     240 Hz x 20    9/9       1.5 / 7.2 mm                    51
//     240 Hz x 30    8/9       2.3 / 13 mm                     65
//     1 kHz x 8      9/9       1.7 / 11 mm                     34 (4.2x the steps)
//     1 kHz x 20     9/9       0.2 / 0.9 mm                    51
// The 240 Hz disagreements are the borderline case (mu 0.1 under a 5 g shake: the reference
// slips 14 mm, 240 Hz x 12 holds it within 0.4 mm); on the eight clear cases 240 Hz x 12 stays
// within 3.3 mm of the reference. (Before those contacts, with Bullet's GJK on the curved
// shapes, the mean errors were 5-6 mm at 240 Hz.) Hence:
//  * time_step_s = 1/240 s: the coarsest the brief allows, a quarter of the 1 kHz cost; use
//    1e-3 (with 8 iterations) for borderline grasps.
//  * solver_iterations = 12: fewer (8) save an eighth of the step but let the box slip under
//    gravity6 (11 mm; the reference holds it within 0.8 mm) and raise the sphere's slip error
//    by half (5.4 against 3.5 mm; the reference slips 0.25 mm); 20 agree on all nine cases
//    for 30 % more time per step. The drives' reflected rotor inertia (hand_articulation.h)
//    is what makes so few enough: without it the same squeeze needed more than 30.
//    residual_threshold ends a step's sweeps early once the squared residual is below it
//    (1e-9 (m/s)^2).
//  * erp = 0.2 for contacts and joint limits (Bullet's default: penetration is corrected over
//    ~5 steps; higher values inject energy into the three-finger squeeze), cfm = 0.
//  * coupling_erp = 0.8: the effective error reduction of the distal = proximal / 3 gear
//    (Bullet's gear constraint has none by default, so the coupling would drift; it is raised
//    well above the contacts' because the real coupling is a rigid gear train).
//  * substeps: physics steps per control step (the drive logic, outcome checks and trajectory
//    samples run once per control step). 1 by default.
//  * Split impulse is off: Bullet does not implement it for multibodies, and with it on the
//    joint limits would lose their position correction. Warm starting stays on (Bullet uses it
//    for rigid rows; it disables it for multibody contacts).
//
// Drives (HandDriveSettings). The BH8 has one motor per finger and one for the spread, all
// through worm gears (non-backdrivable). Torques are at the joints, N m:
//  * proximal_torque_nm = 2.0: the finger's rated load, 2 kg per finger (Barrett's safety
//    page), at a ~0.1 m fingertip lever from J2: 2 kg * 9.81 m/s^2 * 0.1 m ~ 2 N m.
//  * torque_switch_nm = 0.75: the TorqueSwitch clutch threshold at J2, which is also the most
//    torque the clutch passes to J2 before it slips. Barrett publishes no number
//    (../shared/reference/barrett_bh8.json: threshold_value null; GraspIt uses 0.5); it must
//    lie below the stall torque for a blocked proximal link to break away. After breakaway
//    the clutch free-wheels (Barrett's description): no motor torque reaches J2 and its worm
//    holds the proximal link in place (up to hold_torque_nm).
//  * distal_torque_nm = 1.0: Barrett's own figure for the distal joint, "2 kg at finger tip is
//    about 20 N @ 5 cm = 1 N-m" (support wiki, fingertip torque sensor range).
//  * spread_torque_nm = 5.0: the spread is held by its worm; enough that contact forces do
//    not move it.
//  * hold_torque_nm = 20: how much torque a worm holds a joint at rest with (a finger that does
//    not close, a proximal link after breakaway): the self-locking worm, bounded so that no
//    force in the simulation is unbounded.
//  * self_locking = true: a closing finger is not back-driven either. The worm self-locks
//    whether the motor turns or not (Barrett: the fingers are non-backdrivable), so a load on
//    the finger does not open it again past the angle the motor has reached; the motor still
//    closes it further when the object gives way. lock_torque_nm = 2: the most torque the
//    locked worm of a closing finger resists, the finger's rated load (as proximal_torque_nm).
//    tests/sim/campaign_test.cpp (230 lift trials, three styles and the power grasp) held
//    132 / 131 / 134 objects with 2 / 5 / 20 N m, and 1-2 trials ended unstable (a link 20 mm
//    inside a light or wedged object; the back-drivable drive had 1); without self-locking it
//    held 69 (parallel 0 of 60, three-point 7 of 66). Without it
//    the finger yields at its clutch torque (0.75 N m): a fingertip grasp, which presses
//    through the distal links and never breaks away, let the object push the fingers open as
//    soon as the lift loaded it (the three-point and parallel styles dropped almost every
//    object). false restores that back-drivable drive, for comparison.
//  * Stall: a finger is stalled when both its joints turn slower than stall_speed_rad_s for
//    stall_time_s; breakaway needs the proximal link in contact with the object, turning
//    slower than stall_speed_rad_s, with the J2 motor at or above torque_switch_nm for
//    breakaway_time_s.
#pragma once

namespace graspd::sim {

// Bullet silently clamps every joint speed to 100 rad/s by default (btMultiBody's
// m_maxCoordinateVelocity), so a blowing-up joint would saturate there instead of tripping a
// trial's max_joint_speed_rad_s check (200 by default). Every hand multibody raises the clamp
// to this: no BH8 joint turns faster than a few rad/s, and 1e4 rad/s (42 rad in a 1/240 s step)
// only keeps the clamp from hiding a blow-up. A speed check above it could never fire.
inline constexpr double kJointSpeedClamp_rad_s = 1e4;

struct SolverSettings {
  double time_step_s = 1.0 / 240.0;
  int substeps = 1;
  int solver_iterations = 12;
  double residual_threshold = 1e-9;
  double erp = 0.2;
  double cfm = 0.0;
  double coupling_erp = 0.8;
  double warmstarting_factor = 0.85;
};

struct HandDriveSettings {
  double proximal_torque_nm = 2.0;
  double torque_switch_nm = 0.75;
  double distal_torque_nm = 1.0;
  double spread_torque_nm = 5.0;
  double hold_torque_nm = 20.0;
  bool self_locking = true;
  double lock_torque_nm = 2.0;
  double stall_speed_rad_s = 0.05;
  double stall_time_s = 0.05;
  double breakaway_time_s = 0.02;
};

// @throws std::invalid_argument naming the field when a value is out of its range:
//   time_step_s in (0, 0.1], substeps in [1, 1000], solver_iterations in [1, 10000], other
//   numbers finite and >= 0 (erp, coupling_erp > 0). Values that are merely absurd (a huge
//   erp, a 0.1 s step) are accepted: the trial then reports an unstable simulation.
void ValidateSolverSettings(const SolverSettings& settings);
// @throws std::invalid_argument naming the field unless every value is finite and >= 0 and
//   the speeds and times are > 0.
void ValidateHandDriveSettings(const HandDriveSettings& settings);

}  // namespace graspd::sim
