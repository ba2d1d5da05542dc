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
// (detail/narrow_phases.h), the torsional friction trial.h documents (contact_materials.h) and
// contact warm starting at 0.5 (below) and graspd's solver rows and sweeps
// (detail/joint_space_solver.h), on the shared development machine (CPU time, quiet but noisy):
//     setting        agree   mean / max |slip - reference|   us per step
//     240 Hz x 8     9/9       2.4 / 8.0 mm                    29
//     240 Hz x 12    9/9       0.9 / 4.3 mm                    31      <- default
//     240 Hz x 20    9/9       1.5 / 6.7 mm                    39
//     240 Hz x 30    9/9       1.6 / 5.5 mm                    51
//     1 kHz x 8      9/9       1.3 / 9.2 mm                    30 (4.2x the steps)
//     1 kHz x 20     9/9       0.2 / 1.0 mm                    41
// The largest errors are the borderline case (mu 0.1 under a 5 g shake: the reference slips
// 13 mm, 240 Hz x 12 17 mm). The slips of such sliding cases are sensitive to rounding: with
// Bullet's own rows, equal to graspd's up to rounding, the same table read 0.7 / 2.3 mm for
// 240 Hz x 12 (the comparisons below were measured that way). Without warm starting 240 Hz x
// 12 agreed on 8 of 9 (2.3 / 14 mm: it held that case within 0.4 mm), and before graspd's
// contacts, with Bullet's GJK on the curved shapes, the mean errors were 5-6 mm at 240 Hz.
// Hence:
//  * time_step_s = 1/240 s: the coarsest the brief allows, a quarter of the 1 kHz cost; use
//    1e-3 for borderline grasps.
//  * solver_iterations = 12: fewer (8) save about 5 % of the step but double the errors, and two
//    tests fail with them (tests/sim/trial_physics_test.cpp: the TorqueSwitch breakaway;
//    tests/plugins/servo_closed_loop_test.cpp); more buy no accuracy at 240 Hz. The
//    drives' reflected rotor inertia (hand_articulation.h) is what makes so few enough:
//    without it the same squeeze needed more than 30. residual_threshold ends a step's sweeps
//    early once the largest squared velocity change of a row is below it (1e-9 (m/s)^2); in
//    a squeeze that never happens (1e-8 and 1e-7 changed no trial's time).
//  * warmstarting_factor = 0.5: each multibody contact's normal row starts from this share of
//    its impulse in the last step (detail/solver_info.h: SOLVER_USE_ARTICULATED_WARMSTARTING;
//    Bullet has it off by default, "it has issues gaining energy"). It brought 240 Hz x 12
//    from 8/9 and 2.3 / 14 mm to 9/9 and 0.7 / 2.3 mm, and the campaign
//    (tests/sim/campaign_test.cpp) from 133 to 138 of 230 held, for no time. Bullet's 0.85
//    gains energy indeed: the cylinder held in a power grasp kept buzzing at 2-9 mm/s
//    relative to the palm and never counted as stable (1.45 / 5.2 mm in the table); 0.3
//    converges less (1.3 / 5.1 mm). 0 turns it off (the servo world's default,
//    servo_world.h). Motor, limit and gear rows start from the same share of their last
//    impulses (Bullet's btMultiBodyConstraintSolver::convertContacts).
//  * erp = 0.2 for contacts and joint limits (Bullet's default: penetration is corrected over
//    ~5 steps; higher values inject energy into the three-finger squeeze), cfm = 0.
//  * coupling_erp = 0.8: the effective error reduction of the distal = proximal / 3 gear
//    (Bullet's gear constraint has none by default, so the coupling would drift; it is raised
//    well above the contacts' because the real coupling is a rigid gear train).
//  * substeps: physics steps per control step (the drive logic, outcome checks and trajectory
//    samples run once per control step). 1 by default.
//  * Split impulse is off: Bullet does not implement it for multibody contacts.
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
//    138 / 139 / 138 objects with 2 / 5 / 20 N m (with Bullet's solver rows; graspd's hold 139
//    with 2 N m), and at most one trial ended unstable (a link
//    20 mm inside a light or wedged object); without self-locking it held 75 (parallel 0 of
//    60, three-point 8 of 66). Without it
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
  double warmstarting_factor = 0.5;  // of the last step's contact impulses
  // Bullet's m_minimumSolverBatchSize: simulation islands are solved together until their
  // constraints and manifolds exceed it, so a trial's world (about 30) is one solve per step; 1
  // solves each island on its own (a finger can then be in two solves of one step).
  int island_batch_size = 128;
  // Which code solves the constraints (detail/joint_space_solver.h): graspd's contact rows and
  // sweeps, equal to Bullet's up to rounding and faster; graspd's sweeps on Bullet's contact
  // rows (and graspd's joint rows, which equal Bullet's), bit-identical to Bullet; or Bullet's
  // own solver. The tests compare them.
  enum class Code { kGraspd, kGraspdSweeps, kBullet };
  Code code = Code::kGraspd;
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
