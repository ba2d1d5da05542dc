// Tests of server/hand/target_pose.h: the exact inverse (FK(inverse(p)) = p, unreachable
// targets and their miss) and the paper's eqs. 52-57.
#include "server/hand/target_pose.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "server/hand/barrett_hand_model.h"
#include "server/hand/kinematics.h"

namespace graspd::hand {
namespace {

// The brief's bound for FK(inverse(p)) = p.
constexpr double kRoundTripToleranceM = 1e-9;
// The miss reported against the distance recomputed from the FK of the answer: rounding.
constexpr double kMissConsistencyM = 1e-12;
constexpr int kRandomContacts = 500;

const BarrettHandModel& Model(const char* preset = "bh8_282") {
  static const BarrettHandModel bh8 = BarrettHandModel::Builtin("bh8_282");
  static const BarrettHandModel paper = BarrettHandModel::Builtin("paper");
  return std::string(preset) == "paper" ? paper : bh8;
}

Eigen::Vector3d FkTip(const BarrettHandModel& model, const HandState& s, Finger f) {
  FingerKinematics fk;
  ComputeFingerKinematics(model, s, f, fk);
  return fk.fingertip.Euclidean();
}

HandState StateOf(const BarrettHandModel& model, const FingerTarget& t, Finger f) {
  HandState s;
  s.spread = t.spread;
  s.proximal[Index(f)] = t.proximal;
  s.distal[Index(f)] = t.distal;
  (void)model;
  return s;
}

HandState RandomCoupledState(const BarrettHandModel& model, std::mt19937_64& rng) {
  const JointLimits& l = model.limits();
  std::uniform_real_distribution<double> spread(l.spread_lower, l.spread_upper);
  std::uniform_real_distribution<double> proximal(l.proximal_lower, l.proximal_upper);
  return CoupledHandState(model, spread(rng), {proximal(rng), proximal(rng), proximal(rng)});
}

// Every fingertip position of a coupled state is found again to 1e-9 m, per finger.
TEST(TargetPoseTest, FkOfInverseIsTheContactPerFinger) {
  for (const char* preset : {"bh8_282", "paper"}) {
    const BarrettHandModel& model = Model(preset);
    std::mt19937_64 rng(21);
    double worst = 0.0;
    for (int i = 0; i < kRandomContacts; ++i) {
      const HandState truth = RandomCoupledState(model, rng);
      for (Finger f : kFingers) {
        const Eigen::Vector3d p = FkTip(model, truth, f);
        FingerTarget t;
        SolveFingerTarget(model, f, p, TargetOptions{}, t);
        const Eigen::Vector3d back = FkTip(model, StateOf(model, t, f), f);
        worst = std::fmax(worst, (back - p).norm());
        EXPECT_TRUE(t.reachable) << preset << " " << FingerName(f) << " miss " << t.miss_m;
        EXPECT_LE((back - p).norm(), kRoundTripToleranceM) << preset << " " << FingerName(f);
        EXPECT_NEAR(t.distal, t.proximal / 3.0, 1e-15);
        EXPECT_NEAR(t.motor_angle, 125.0 * t.proximal, 1e-12);
      }
    }
    std::cout << "[inverse] " << preset << ": worst |FK(inverse(p)) - p| = " << worst << " m over "
              << 3 * kRandomContacts << " contacts\n";
  }
}

// Three contacts of one coupled state give back a state whose FK hits all three.
TEST(TargetPoseTest, HandTargetFindsTheCommonSpread) {
  const BarrettHandModel& model = Model();
  std::mt19937_64 rng(22);
  for (int i = 0; i < 200; ++i) {
    const HandState truth = RandomCoupledState(model, rng);
    std::array<Eigen::Vector3d, 3> contacts;
    for (Finger f : kFingers)
      contacts[Index(f)] = FkTip(model, truth, f);
    HandTarget target;
    SolveHandTarget(model, contacts, TargetOptions{}, target);
    EXPECT_TRUE(target.reachable);
    EXPECT_NO_THROW(CheckHandState(model, target.state));
    HandKinematics fk;
    ComputeHandKinematics(model, target.state, fk);
    for (Finger f : kFingers) {
      EXPECT_LE((fk[f].fingertip.Euclidean() - contacts[Index(f)]).norm(), kRoundTripToleranceM);
    }
  }
}

// The nearest point of the reachable set by brute force over a fine grid (spread x proximal).
double BruteForceMiss(const BarrettHandModel& model, Finger f, const Eigen::Vector3d& p) {
  const JointLimits& l = model.limits();
  double best = INFINITY;
  const int ns = model.finger(f).has_spread ? 720 : 1;
  for (int i = 0; i < ns; ++i) {
    const double spread =
        l.spread_lower + (l.spread_upper - l.spread_lower) * i / (ns - 1.0 + (ns == 1));
    for (int j = 0; j <= 1400; ++j) {
      const double t = l.proximal_lower + (l.proximal_upper - l.proximal_lower) * j / 1400.0;
      HandState s = CoupledHandState(model, spread, {t, t, t});
      best = std::fmin(best, (FkTip(model, s, f) - p).norm());
    }
  }
  return best;
}

// Targets off the reachable set are flagged; the miss is the distance to the answer's
// fingertip, and no grid point of the reachable set is nearer.
TEST(TargetPoseTest, UnreachableTargetsReportTheirMinimalMiss) {
  const BarrettHandModel& model = Model();
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(-0.25, 0.25);
  for (int i = 0; i < 12; ++i) {
    const Eigen::Vector3d p(u(rng), u(rng), 0.084 + u(rng));
    for (Finger f : kFingers) {
      FingerTarget t;
      SolveFingerTarget(model, f, p, TargetOptions{}, t);
      const Eigen::Vector3d back = FkTip(model, StateOf(model, t, f), f);
      EXPECT_NEAR(t.miss_m, (back - p).norm(), kMissConsistencyM);
      EXPECT_LE((t.fingertip_W - back).norm(), kMissConsistencyM);
      EXPECT_FALSE(t.reachable) << "random point " << p.transpose() << " reached by "
                                << FingerName(f);
      // Grid spacing 0.25 deg x 0.1 deg bounds how much nearer a grid point can look: ~0.3 mm.
      const double brute = BruteForceMiss(model, f, p);
      EXPECT_LE(t.miss_m, brute + 1e-12) << FingerName(f) << " " << p.transpose();
      EXPECT_GE(t.miss_m, brute - 5e-4) << FingerName(f) << " " << p.transpose();
    }
  }
}

// A target beside F3's plane is missed by exactly its distance from that plane when its
// projection is reachable.
TEST(TargetPoseTest, F3MissesByTheDistanceFromItsPlane) {
  const BarrettHandModel& model = Model();
  const HandState truth = CoupledHandState(model, 0.0, {0.0, 0.0, 1.0});
  const Eigen::Vector3d on_curve = FkTip(model, truth, Finger::kF3);
  FingerTarget t;
  SolveFingerTarget(model, Finger::kF3, on_curve + Eigen::Vector3d(0.004, 0.0, 0.0),
                    TargetOptions{}, t);
  EXPECT_FALSE(t.reachable);
  EXPECT_NEAR(t.miss_m, 0.004, 1e-12);
  EXPECT_NEAR(t.proximal, 1.0, 1e-9);
}

// Contacts that need different spreads for F1 and F2 get one spread between the two, and the
// misses say by how much each finger fails.
TEST(TargetPoseTest, DisagreeingSpreadsShareOneMotor) {
  const BarrettHandModel& model = Model();
  const HandState a = CoupledHandState(model, 0.5, {1.0, 1.0, 1.0});
  const HandState b = CoupledHandState(model, 0.9, {1.0, 1.0, 1.0});
  const std::array<Eigen::Vector3d, 3> contacts = {
      FkTip(model, a, Finger::kF1), FkTip(model, b, Finger::kF2), FkTip(model, a, Finger::kF3)};
  HandTarget target;
  SolveHandTarget(model, contacts, TargetOptions{}, target);
  EXPECT_FALSE(target.reachable);
  EXPECT_GT(target.state.spread, 0.5);
  EXPECT_LT(target.state.spread, 0.9);
  EXPECT_NEAR(target.state.spread, 0.7, 1e-6);  // the mirror-symmetric compromise
  EXPECT_TRUE(target.fingers[2].reachable);
  EXPECT_GT(target.fingers[0].miss_m, 0.0);
  EXPECT_NEAR(target.max_miss_m, std::max(target.fingers[0].miss_m, target.fingers[1].miss_m), 0.0);
  // No common spread does better (sampled).
  const double best = target.fingers[0].miss_m * target.fingers[0].miss_m +
                      target.fingers[1].miss_m * target.fingers[1].miss_m;
  for (double spread = 0.5; spread <= 0.9; spread += 0.01) {
    FingerTarget t1, t2;
    SolveFingerTargetAtSpread(model, Finger::kF1, contacts[0], spread, TargetOptions{}, t1);
    SolveFingerTargetAtSpread(model, Finger::kF2, contacts[1], spread, TargetOptions{}, t2);
    EXPECT_GE(t1.miss_m * t1.miss_m + t2.miss_m * t2.miss_m, best - 1e-15);
  }
}

// A target the finger can only reach by curling back over its spread axis is found.
TEST(TargetPoseTest, CurledBackTargetsUseTheOppositePlane) {
  const BarrettHandModel& model = Model();
  const double full = model.limits().proximal_upper;
  for (double spread : {0.3, 2.8}) {
    const HandState s = CoupledHandState(model, spread, {full, full, full});
    const Eigen::Vector3d p = FkTip(model, s, Finger::kF1);
    FingerTarget t;
    SolveFingerTarget(model, Finger::kF1, p, TargetOptions{}, t);
    EXPECT_TRUE(t.reachable) << t.miss_m;
    EXPECT_LE((FkTip(model, StateOf(model, t, Finger::kF1), Finger::kF1) - p).norm(),
              kRoundTripToleranceM);
  }
}

// Bad input is rejected.
TEST(TargetPoseTest, NonFiniteTargetThrows) {
  FingerTarget t;
  EXPECT_THROW(
      SolveFingerTarget(Model(), Finger::kF1, Eigen::Vector3d(NAN, 0, 0), TargetOptions{}, t),
      std::invalid_argument);
  TargetOptions bad;
  bad.grid_intervals = 1;
  EXPECT_THROW(SolveFingerTarget(Model(), Finger::kF1, Eigen::Vector3d(0, 0, 0.1), bad, t),
               std::invalid_argument);
}

// A symmetric grasp in one plane parallel to the palm, with Cm where the three finger lines
// meet: the paper's alternative gives the joint angles that made it. (All fingers share one
// planar curve, so equal proximal angles put the three fingertips at one height.)
TEST(PaperTargetTest, SymmetricPlanarGraspGivesItsJointAngles) {
  for (const char* preset : {"paper", "bh8_282"}) {
    const BarrettHandModel& model = Model(preset);
    for (double spread : {0.6, 1.2, 2.1}) {
      const double proximal = 0.9;
      const HandState s = CoupledHandState(model, spread, {proximal, proximal, proximal});
      std::array<Eigen::Vector3d, 3> p;
      for (Finger f : kFingers)
        p[Index(f)] = FkTip(model, s, f);
      const double aw = model.kinematics().aw;
      const Eigen::Vector3d centre(0.0, aw * std::cos(spread) / std::sin(spread), p[0].z());
      PaperTarget t;
      SolvePaperTarget(model, p, centre, TargetOptions{}, t);
      EXPECT_FALSE(t.singular_spread);
      EXPECT_NEAR(t.spread, spread, 1e-12) << preset;
      EXPECT_NEAR(t.state.spread, spread, 1e-12);
      for (int k = 0; k < 3; ++k) {
        EXPECT_TRUE(t.reachable[k]) << preset << " finger " << k << " miss " << t.miss_m[k];
        EXPECT_NEAR(t.proximal[k], proximal, 1e-9) << preset << " finger " << k;
        EXPECT_NEAR(t.distal[k], proximal / 3.0, 1e-9);
      }
      // The fix of eqs. 53-55: the reach is measured from the spread axis, as eq. 57's
      // x'3 . e2 is; with the printed "- A1" every reach would be short by A1.
      const Eigen::Vector3d v = p[0] - model.finger(Finger::kF1).spread_point;
      EXPECT_NEAR(t.reach_m[0], std::hypot(v.x(), v.y()), 1e-12);
      const double printed = (p[0] - centre).norm() - aw / std::sin(spread) - model.kinematics().a1;
      EXPECT_NEAR(t.reach_m[0] - printed, model.kinematics().a1, 1e-12);
    }
  }
}

// At spread 0 eq. 53 divides by sin(0). Eq. 52 gives 0 when Cm lies on the line from p3 through
// p1; the fallback centres the palm under Cm and measures each reach along the fingers: no NaN.
TEST(PaperTargetTest, ZeroSpreadUsesTheOpposedGraspFallback) {
  const BarrettHandModel& model = Model("paper");
  const HandState s = CoupledHandState(model, 0.0, {0.8, 0.8, 0.8});
  const Eigen::Vector3d p1 = FkTip(model, s, Finger::kF1);  // (-Aw, -r, h)
  const Eigen::Vector3d p2 = FkTip(model, s, Finger::kF2);  // (+Aw, -r, h)
  const Eigen::Vector3d centre(p1.x(), 0.0, p1.z());
  const std::array<Eigen::Vector3d, 3> p = {p1, p2, Eigen::Vector3d(p1.x(), -p1.y(), p1.z())};
  PaperTarget t;
  SolvePaperTarget(model, p, centre, TargetOptions{}, t);
  EXPECT_TRUE(t.singular_spread);
  EXPECT_EQ(t.spread, 0.0);
  for (int k = 0; k < 3; ++k) {
    EXPECT_TRUE(std::isfinite(t.reach_m[k]));
    EXPECT_NEAR(t.reach_m[k], -p1.y(), 1e-12) << k;
    EXPECT_TRUE(t.reachable[k]) << k;
    EXPECT_NEAR(t.proximal[k], 0.8, 1e-9) << k;
  }
}

// A reach beyond the finger is reported with the radial shortfall.
TEST(PaperTargetTest, TooFarContactsAreUnreachable) {
  const BarrettHandModel& model = Model("paper");
  const double spread = 1.0;
  const double aw = model.kinematics().aw;
  const Eigen::Vector3d centre(0.0, aw / std::tan(spread), 0.15);
  const Eigen::Vector3d d1(-std::sin(spread), -std::cos(spread), 0.0);
  const Eigen::Vector3d d2(std::sin(spread), -std::cos(spread), 0.0);
  const std::array<Eigen::Vector3d, 3> p = {centre + 1.0 * d1, centre + 1.0 * d2,
                                            centre + Eigen::Vector3d(0, 1.0, 0)};
  PaperTarget t;
  SolvePaperTarget(model, p, centre, TargetOptions{}, t);
  const KinematicParameters& k = model.kinematics();
  // The longest reach is the open hand's, t = 0.
  const double open = k.a1 + k.a2 * std::cos(k.phi2) + k.a3 * std::cos(k.phi2 + k.phi3);
  for (int i = 0; i < 3; ++i) {
    EXPECT_FALSE(t.reachable[i]);
    EXPECT_NEAR(t.proximal[i], 0.0, 1e-12);
    EXPECT_NEAR(t.miss_m[i], t.reach_m[i] - open, 1e-12);
  }
}

}  // namespace
}  // namespace graspd::hand
