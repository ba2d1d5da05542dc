// Tests of server/sim/trial.h at its edges: blow-ups and bad numbers become outcomes, malformed
// requests become exceptions naming the field, cancellation, bounded trajectories, and
// bit-identical repetition.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

#include "server/geometry/primitive_object.h"
#include "server/sim/power_grasp.h"
#include "server/sim/trial.h"

namespace graspd::sim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const std::shared_ptr<const SimHand>& Hand() {
  static const std::shared_ptr<const SimHand> hand =
      SimHand::Create(hand::BarrettHandModel::Builtin());
  return hand;
}

TrialRequest CylinderRequest(TrialProtocol protocol = LiftProtocol()) {
  const auto model = geometry::PrimitiveObject::Create(geometry::Cylinder{0.035, 0.12});
  SimObjectOptions options;
  options.mass_kg = 0.3;
  TrialRequest r;
  r.hand = Hand();
  r.object = SimObject::Create(model, options);
  r.grasp = CentredPowerGrasp(Hand()->articulation(), *model);
  r.protocol = std::move(protocol);
  r.trajectory.rate_hz = 100.0;
  return r;
}

void ExpectThrowsNaming(const TrialRequest& r, const std::string& field) {
  try {
    (void)RunTrial(r);
    ADD_FAILURE() << "expected std::invalid_argument naming " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

// Exact equality of every number two trials report.
void ExpectIdentical(const TrialResult& a, const TrialResult& b) {
  ASSERT_EQ(a.outcome, b.outcome);
  EXPECT_EQ(a.reason, b.reason);
  EXPECT_EQ(a.failed_phase, b.failed_phase);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.simulated_time_s, b.simulated_time_s);
  const TrialMetrics& m = a.metrics;
  const TrialMetrics& n = b.metrics;
  EXPECT_EQ(m.slip_distance_m, n.slip_distance_m);
  EXPECT_EQ(m.slip_rotation_rad, n.slip_rotation_rad);
  EXPECT_EQ(m.final_slip_m, n.final_slip_m);
  EXPECT_EQ(m.final_rotation_rad, n.final_rotation_rad);
  EXPECT_EQ(m.closing_time_s, n.closing_time_s);
  EXPECT_TRUE(m.time_to_stable_s == n.time_to_stable_s ||
              (std::isnan(m.time_to_stable_s) && std::isnan(n.time_to_stable_s)));
  EXPECT_EQ(m.peak_penetration_m, n.peak_penetration_m);
  EXPECT_EQ(m.final_state.spread, n.final_state.spread);
  EXPECT_EQ(m.final_state.proximal, n.final_state.proximal);
  EXPECT_EQ(m.final_state.distal, n.final_state.distal);
  ASSERT_EQ(a.closing_contacts.size(), b.closing_contacts.size());
  for (std::size_t i = 0; i < a.closing_contacts.size(); ++i) {
    EXPECT_EQ(a.closing_contacts[i].link, b.closing_contacts[i].link);
    EXPECT_EQ(a.closing_contacts[i].p_OC, b.closing_contacts[i].p_OC);
    EXPECT_EQ(a.closing_contacts[i].n_O, b.closing_contacts[i].n_O);
    EXPECT_EQ(a.closing_contacts[i].normal_force_n, b.closing_contacts[i].normal_force_n);
  }
  EXPECT_EQ(a.has_quality, b.has_quality);
  EXPECT_EQ(a.quality.epsilon_l1, b.quality.epsilon_l1);
  ASSERT_EQ(a.trajectory.samples.size(), b.trajectory.samples.size());
  for (std::size_t i = 0; i < a.trajectory.samples.size(); ++i) {
    const TrajectorySample& s = a.trajectory.samples[i];
    const TrajectorySample& t = b.trajectory.samples[i];
    EXPECT_EQ(s.t_s, t.t_s);
    EXPECT_EQ(s.proximal_rad, t.proximal_rad);
    EXPECT_EQ(s.distal_rad, t.distal_rad);
    EXPECT_EQ(s.spread_rad, t.spread_rad);
    EXPECT_EQ(s.p_WH, t.p_WH);
    EXPECT_EQ(s.p_WO, t.p_WO);
    EXPECT_EQ(s.q_WO.coeffs(), t.q_WO.coeffs());
    EXPECT_EQ(s.contact_count, t.contact_count);
  }
  ASSERT_EQ(a.trajectory.events.size(), b.trajectory.events.size());
  for (std::size_t i = 0; i < a.trajectory.events.size(); ++i) {
    EXPECT_EQ(a.trajectory.events[i].t_s, b.trajectory.events[i].t_s);
    EXPECT_EQ(a.trajectory.events[i].kind, b.trajectory.events[i].kind);
    EXPECT_EQ(a.trajectory.events[i].detail, b.trajectory.events[i].detail);
  }
}

// The same request twice gives bit-identical results, trajectory included.
TEST(TrialDeterminismTest, SameRequestSameNumbers) {
  const TrialRequest r = CylinderRequest(ShakeProtocol());
  const TrialResult a = RunTrial(r);
  const TrialResult b = RunTrial(r);
  EXPECT_GT(a.trajectory.samples.size(), 100u);
  ExpectIdentical(a, b);
}

// graspd's solver sweeps (server/sim/detail/joint_space_solver.h) are Bullet's less the
// arithmetic on exact zeros, and its motor and limit rows are Bullet's with each articulated-body
// pass replaced by the column of H^-1 it computes: the same trials through Bullet's own solver
// give the same numbers to the last bit, sampled every step - closing, lift and both shakes, and
// the object pulled six ways (every row kind: motors, gears, limits, normals, cone friction and
// torsion). A relative change of 1e-13 in a motor's or a limit's row fails it.
TEST(TrialDeterminismTest, JointSpaceSweepsMatchBulletsBitForBit) {
  for (const TrialProtocol& protocol : {ShakeProtocol(), Gravity6Protocol()}) {
    TrialRequest r = CylinderRequest(protocol);
    r.trajectory.rate_hz = 1.0 / r.solver.time_step_s;
    r.trajectory.max_samples = 100000;
    r.solver.code = SolverSettings::Code::kGraspdSweeps;
    const TrialResult ours = RunTrial(r);
    r.solver.code = SolverSettings::Code::kBullet;
    const TrialResult bullets = RunTrial(r);
    SCOPED_TRACE(protocol.name);
    EXPECT_GT(ours.trajectory.samples.size(), 400u);
    EXPECT_EQ(ours.outcome, Outcome::kHeld) << ours.reason;
    ExpectIdentical(ours, bullets);
  }
}

// The same with every simulation island solved on its own (island_batch_size 1, several solves
// per step). (A finger could then be in two solves of one step: F3's base, the kinematic palm,
// touching the object while its links do not. graspd's sweeps then write the multibody's copy of
// the velocity changes as Bullet does instead of copying it at the end (Rows::CollectBodies);
// no trial here reaches that case, so this test does not exercise that branch.)
TEST(TrialDeterminismTest, JointSpaceSweepsMatchBulletsIslandByIsland) {
  TrialRequest r = CylinderRequest(ShakeProtocol());
  r.trajectory.rate_hz = 1.0 / r.solver.time_step_s;
  r.trajectory.max_samples = 100000;
  r.solver.island_batch_size = 1;
  r.solver.code = SolverSettings::Code::kGraspdSweeps;
  const TrialResult ours = RunTrial(r);
  r.solver.code = SolverSettings::Code::kBullet;
  const TrialResult bullets = RunTrial(r);
  EXPECT_GT(ours.trajectory.samples.size(), 400u);
  ExpectIdentical(ours, bullets);
}

// graspd's contact rows (joint_space_contacts.cpp) equal Bullet's up to rounding: through four
// protocols the trials end alike, and the object and joints follow Bullet's to well under what
// a trial resolves. The rounding stays at 1e-11 m while nothing moves the palm (gravity6); it
// grows to ~0.03 mm and 0.2 mrad where a held grasp creeps (contact points coming and going at
// their reach and the worm's ratchet decide on thresholds), as it would between two Bullet builds.
TEST(TrialDeterminismTest, JointSpaceRowsFollowBulletsTrials) {
  for (const TrialProtocol& protocol :
       {LiftProtocol(), ShakeProtocol(), Gravity6Protocol(), TugProtocol()}) {
    TrialRequest r = CylinderRequest(protocol);
    r.trajectory.rate_hz = 1.0 / r.solver.time_step_s;
    r.trajectory.max_samples = 100000;
    const TrialResult ours = RunTrial(r);
    r.solver.code = SolverSettings::Code::kBullet;
    const TrialResult bullets = RunTrial(r);
    SCOPED_TRACE(protocol.name);
    EXPECT_EQ(ours.outcome, bullets.outcome) << ours.reason << " / " << bullets.reason;
    EXPECT_EQ(ours.steps, bullets.steps);
    // The slip metrics within the bounds on the path below, which they are measured on.
    EXPECT_NEAR(ours.metrics.slip_distance_m, bullets.metrics.slip_distance_m, 1e-4);
    EXPECT_NEAR(ours.metrics.slip_rotation_rad, bullets.metrics.slip_rotation_rad, 1e-3);
    ASSERT_EQ(ours.trajectory.samples.size(), bullets.trajectory.samples.size());
    double worst_m = 0.0, worst_rad = 0.0, worst_joint_rad = 0.0;
    for (std::size_t i = 0; i < ours.trajectory.samples.size(); ++i) {
      const TrajectorySample& a = ours.trajectory.samples[i];
      const TrajectorySample& b = bullets.trajectory.samples[i];
      worst_m = std::max(worst_m, (a.p_WO - b.p_WO).norm());
      worst_rad = std::max(worst_rad, a.q_WO.angularDistance(b.q_WO));
      for (std::size_t k = 0; k < 3; ++k) {
        worst_joint_rad =
            std::max({worst_joint_rad, std::abs(a.proximal_rad[k] - b.proximal_rad[k]),
                      std::abs(a.distal_rad[k] - b.distal_rad[k])});
      }
    }
    EXPECT_LT(worst_m, 1e-4);
    EXPECT_LT(worst_rad, 1e-3);
    EXPECT_LT(worst_joint_rad, 5e-3);
    if (protocol.name == "gravity6") {
      EXPECT_LT(worst_m, 1e-9);
    }
  }
}

// ... also when trials run concurrently on other threads sharing the templates.
TEST(TrialDeterminismTest, ConcurrentTrialsMatchASequentialOne) {
  const TrialRequest r = CylinderRequest();
  const TrialResult reference = RunTrial(r);
  TrialResult a, b;
  std::thread ta([&] { a = RunTrial(r); });
  std::thread tb([&] { b = RunTrial(r); });
  ta.join();
  tb.join();
  ExpectIdentical(reference, a);
  ExpectIdentical(reference, b);
}

// With pose noise drawn from the seed, the same seed repeats exactly and another seed starts the
// object elsewhere.
TEST(TrialDeterminismTest, SeedDrivesThePoseNoise) {
  TrialRequest r = CylinderRequest();
  r.object_pose_noise.position_m = 0.003;
  r.object_pose_noise.rotation_rad = 0.05;
  r.seed = 7;
  const TrialResult a = RunTrial(r);
  ExpectIdentical(a, RunTrial(r));
  r.seed = 8;
  const TrialResult c = RunTrial(r);
  EXPECT_NE(a.trajectory.samples.front().p_WO, c.trajectory.samples.front().p_WO);
  EXPECT_LT((a.trajectory.samples.front().p_WO - r.X_WO.translation()).norm(),
            0.003 * std::sqrt(3.0));
}

// A NaN in the grasp pose is reported as an unstable simulation before Bullet sees it.
TEST(TrialRobustnessTest, NanInputIsReportedNotSimulated) {
  TrialRequest r = CylinderRequest();
  std::array<double, 8> c = r.grasp.M_OH.coefficients();
  c[5] = kNaN;
  r.grasp.M_OH = cga::Motor::FromCoefficients(c);
  const TrialResult a = RunTrial(r);
  EXPECT_EQ(a.outcome, Outcome::kUnstable);
  EXPECT_NE(a.reason.find("grasp.M_OH"), std::string::npos) << a.reason;
  EXPECT_EQ(a.steps, 0);

  r = CylinderRequest();
  r.X_WO.translation().x() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(RunTrial(r).outcome, Outcome::kUnstable);
}

// Absurd stiffness: an error reduction of 50 per step on a coarse step.
void MakeAbsurdlyStiff(TrialRequest& r) {
  r.solver.erp = 50.0;
  r.solver.coupling_erp = 50.0;
  r.solver.time_step_s = 0.02;
}

// It blows the simulation up; the trial says so and returns.
TEST(TrialRobustnessTest, BlowUpIsAnOutcome) {
  TrialRequest r = CylinderRequest();
  MakeAbsurdlyStiff(r);
  const TrialResult a = RunTrial(r);
  EXPECT_EQ(a.outcome, Outcome::kUnstable) << a.reason;
  EXPECT_NE(a.reason.find("unstable"), std::string::npos) << a.reason;
}

// The hand alone blowing up (no object within reach, the same stiffness on its joint limits
// and gears) is caught by the joint-speed check. Bullet clamps joint speeds to 100 rad/s unless
// told otherwise, which would keep a 200 rad/s limit from ever firing.
TEST(TrialRobustnessTest, JointBlowUpIsCaughtByItsSpeed) {
  TrialRequest r = CylinderRequest();
  r.grasp.M_OH = cga::Motor::Translation(Eigen::Vector3d(0.0, 0.0, -1.0));
  ClosePhase close;
  close.min_duration_s = close.max_duration_s = 2.0;
  r.protocol.phases = {close};
  MakeAbsurdlyStiff(r);
  const TrialResult a = RunTrial(r);
  EXPECT_EQ(a.outcome, Outcome::kUnstable) << a.reason;
  EXPECT_NE(a.reason.find("finger joint turns at"), std::string::npos) << a.reason;
}

// A palm placed inside the object is refused before anything moves, naming the link.
TEST(TrialRobustnessTest, PenetratingStartPose) {
  TrialRequest r = CylinderRequest();
  r.protocol.phases.erase(r.protocol.phases.begin());  // no approach: start at the grasp pose
  r.grasp.M_OH = cga::Motor::Translation(Eigen::Vector3d(0.0, 0.0, -0.07));
  const TrialResult a = RunTrial(r);
  EXPECT_EQ(a.outcome, Outcome::kPenetratingAtStart) << a.reason;
  EXPECT_NE(a.reason.find("inside the object"), std::string::npos) << a.reason;
  EXPECT_EQ(a.steps, 0);
}

// A set cancellation flag stops the trial after its first step.
TEST(TrialRobustnessTest, Cancellation) {
  TrialRequest r = CylinderRequest();
  std::atomic<bool> cancelled{true};
  r.cancelled = &cancelled;
  const TrialResult a = RunTrial(r);
  EXPECT_EQ(a.outcome, Outcome::kCancelled);
  EXPECT_EQ(a.steps, 1);
}

// The trajectory keeps to its bounds and says when it stopped recording.
TEST(TrialRobustnessTest, TrajectoryIsBounded) {
  TrialRequest r = CylinderRequest();
  r.trajectory.rate_hz = 1000.0;  // more than one sample per step: one per step
  r.trajectory.max_samples = 10;
  r.trajectory.max_events = 3;
  const TrialResult a = RunTrial(r);
  EXPECT_EQ(a.trajectory.samples.size(), 10u);
  EXPECT_EQ(a.trajectory.events.size(), 3u);
  EXPECT_TRUE(a.trajectory.truncated);
  EXPECT_EQ(a.outcome, Outcome::kHeld);  // recording limits never change the physics
}

// Malformed requests are exceptions that name the field.
TEST(TrialRobustnessTest, MalformedRequestsThrow) {
  TrialRequest r = CylinderRequest();
  r.hand = nullptr;
  ExpectThrowsNaming(r, "TrialRequest.hand");
  r = CylinderRequest();
  r.object_friction = -0.1;
  ExpectThrowsNaming(r, "object_friction");
  r = CylinderRequest();
  r.solver.time_step_s = 0.5;
  ExpectThrowsNaming(r, "time_step_s");
  r = CylinderRequest();
  r.protocol.phases = {HoldPhase{}};
  ExpectThrowsNaming(r, "no close phase");
  r = CylinderRequest();
  r.grasp.preshape_proximal_rad[1] = 3.0;
  ExpectThrowsNaming(r, "proximal");
  r = CylinderRequest();
  r.torsional_friction_m = -0.001;
  ExpectThrowsNaming(r, "torsional_friction_m");
  r = CylinderRequest();
  r.drive.lock_torque_nm = -1.0;
  ExpectThrowsNaming(r, "lock_torque_nm");
  r = CylinderRequest();
  r.protocol.thresholds.max_joint_speed_rad_s = 2.0 * kJointSpeedClamp_rad_s;
  ExpectThrowsNaming(r, "max_joint_speed_rad_s");
}

}  // namespace
}  // namespace graspd::sim
