// Tests of server/hand/kinematics.h: the CGA kinematics against an independent D-H model, the
// paper's conventions as fixed, the shortcuts against full sandwiches, and the Jacobians.
#include "server/hand/kinematics.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <random>
#include <vector>

#include "server/cga/multivector.h"
#include "server/hand/barrett_hand_model.h"
#include "server/hand/drivetrain.h"
#include "server/hand/hand_state.h"
#include "tests/hand/dh_reference.h"

// Counts every allocation of this test binary, so a test can show that the kinematics make
// none.
namespace {
std::atomic<long> g_allocations{0};
}  // namespace
void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}

namespace graspd::hand {
namespace {

// Two independent double-precision computations of the same 0.2 m chain: rounding only.
constexpr double kPointToleranceM = 1e-14;
constexpr double kDirectionTolerance = 1e-14;
// General-multivector sandwiches against the typed shortcuts: rounding over ~100 products.
constexpr double kAlgebraTolerance = 1e-13;
// The brief's bound for Jacobians against central differences (relative).
constexpr double kJacobianRelative = 1e-6;
constexpr double kStep = 1e-6;  // rad, central-difference step
constexpr int kRandomStates = 300;

const BarrettHandModel& Model(const char* preset = "bh8_282") {
  static const BarrettHandModel bh8 = BarrettHandModel::Builtin("bh8_282");
  static const BarrettHandModel paper = BarrettHandModel::Builtin("paper");
  return std::string(preset) == "paper" ? paper : bh8;
}

// Random states within the limits, one in four broken away (distal free in its range), and a
// few beyond the limits (the kinematics accept any finite state).
std::vector<HandState> RandomStates(const BarrettHandModel& model, unsigned seed) {
  std::mt19937_64 rng(seed);
  const JointLimits& l = model.limits();
  std::uniform_real_distribution<double> spread(l.spread_lower, l.spread_upper);
  std::uniform_real_distribution<double> proximal(l.proximal_lower, l.proximal_upper);
  std::uniform_real_distribution<double> distal(l.distal_lower, l.distal_upper);
  std::uniform_real_distribution<double> wild(-4.0, 4.0);
  std::vector<HandState> states;
  for (int i = 0; i < kRandomStates; ++i) {
    HandState s =
        CoupledHandState(model, spread(rng), {proximal(rng), proximal(rng), proximal(rng)});
    if (i % 4 == 1) {
      for (int k = 0; k < 3; ++k) {
        s.breakaway[k] = true;
        s.distal[k] = distal(rng);
      }
    }
    if (i % 10 == 7) {
      s.spread = wild(rng);
      s.proximal[0] = wild(rng);
      s.distal[2] = wild(rng);
    }
    states.push_back(s);
  }
  return states;
}

double Error(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return (a - b).norm();
}

// Points, axes, fingertip frames and link motors agree with the Craig modified D-H model.
TEST(KinematicsTest, AgreesWithTheDhReference) {
  for (const char* preset : {"bh8_282", "paper"}) {
    const BarrettHandModel& model = Model(preset);
    double worst = 0.0;
    for (const HandState& s : RandomStates(model, 11)) {
      HandKinematics fk;
      ComputeHandKinematics(model, s, fk);
      for (Finger f : kFingers) {
        const int k = Index(f);
        testing::DhFinger dh;
        testing::DhFingerKinematics(model.kinematics(), k, s.spread, s.proximal[k], s.distal[k],
                                    dh);
        const FingerKinematics& g = fk[f];
        worst = std::fmax(worst, Error(g.proximal_joint.Euclidean(), dh.proximal_joint));
        worst = std::fmax(worst, Error(g.distal_joint.Euclidean(), dh.distal_joint));
        worst = std::fmax(worst, Error(g.distal_link_end.Euclidean(), dh.distal_link_end));
        worst = std::fmax(worst, Error(g.fingertip.Euclidean(), dh.fingertip));
        EXPECT_LE(Error(g.proximal_axis.Direction(), dh.proximal_axis), kDirectionTolerance);
        EXPECT_LE(Error(g.distal_axis.Direction(), dh.distal_axis), kDirectionTolerance);
        // The axis lines pass through the joint centres.
        EXPECT_LE(Error(g.proximal_axis.Moment(), dh.proximal_joint.cross(dh.proximal_axis)),
                  kPointToleranceM);
        EXPECT_LE(Error(g.distal_axis.Moment(), dh.distal_joint.cross(dh.distal_axis)),
                  kPointToleranceM);
        // The fingertip frame is D-H frame T.
        const Eigen::Isometry3d x_wt = FingertipFrame(model, f, g).ToIsometry();
        EXPECT_LE((x_wt.matrix() - dh.frame_tip).cwiseAbs().maxCoeff(), kPointToleranceM);
        // The link motors move the home D-H frames to the current ones.
        testing::DhFinger home;
        testing::DhFingerKinematics(model.kinematics(), k, 0.0, 0.0, 0.0, home);
        const Eigen::Matrix4d m2 = g.link_motor[1].ToIsometry().matrix() * home.frame2;
        const Eigen::Matrix4d m3 = g.link_motor[2].ToIsometry().matrix() * home.frame3;
        EXPECT_LE((m2 - dh.frame2).cwiseAbs().maxCoeff(), kPointToleranceM);
        EXPECT_LE((m3 - dh.frame3).cwiseAbs().maxCoeff(), kPointToleranceM);
      }
    }
    EXPECT_LE(worst, kPointToleranceM) << preset;
    std::cout << "[dh] " << preset << ": worst point error " << worst << " m over " << kRandomStates
              << " states\n";
  }
}

// The composition by weighted sums and the relative point updates equal the plain motor
// algebra: Motor::Rotation products, Motor(point), Motor(line), and the general Multivector
// sandwich M X ~M.
TEST(KinematicsTest, ShortcutsEqualTheFullSandwich) {
  const BarrettHandModel& model = Model();
  for (const HandState& s : RandomStates(model, 12)) {
    HandKinematics fk;
    ComputeHandKinematics(model, s, fk);
    for (Finger f : kFingers) {
      const int k = Index(f);
      const FingerGeometry& g = model.finger(f);
      const cga::Motor m1 =
          g.has_spread ? cga::Motor::Rotation(g.spread_axis, s.spread) : cga::Motor();
      const cga::Motor m2 = cga::Motor::Rotation(g.proximal_axis, s.proximal[k]);
      const cga::Motor m3 = cga::Motor::Rotation(g.distal_axis, s.distal[k]);
      const cga::Motor m12 = m1 * m2, m123 = m1 * m2 * m3;
      const FingerKinematics& got = fk[f];
      EXPECT_TRUE(
          got.link_motor[0].ToMultivector().IsNearlyEqualTo(m1.ToMultivector(), kAlgebraTolerance));
      EXPECT_TRUE(got.link_motor[1].ToMultivector().IsNearlyEqualTo(m12.ToMultivector(),
                                                                    kAlgebraTolerance));
      EXPECT_TRUE(got.link_motor[2].ToMultivector().IsNearlyEqualTo(m123.ToMultivector(),
                                                                    kAlgebraTolerance));
      // Eqs. 35-37 as general sandwiches.
      const cga::Multivector big = m123.ToMultivector();
      const cga::Multivector x3 = big * g.distal_link_end.ToMultivector() * ~big;
      const cga::Multivector xt = big * g.fingertip.ToMultivector() * ~big;
      const cga::Multivector x2 =
          m12.ToMultivector() * g.distal_joint.ToMultivector() * ~m12.ToMultivector();
      const cga::Multivector x1 =
          m1.ToMultivector() * g.proximal_joint.ToMultivector() * ~m1.ToMultivector();
      EXPECT_TRUE(x3.IsNearlyEqualTo(got.distal_link_end.ToMultivector(), kAlgebraTolerance));
      EXPECT_TRUE(xt.IsNearlyEqualTo(got.fingertip.ToMultivector(), kAlgebraTolerance));
      EXPECT_TRUE(x2.IsNearlyEqualTo(got.distal_joint.ToMultivector(), kAlgebraTolerance));
      EXPECT_TRUE(x1.IsNearlyEqualTo(got.proximal_joint.ToMultivector(), kAlgebraTolerance));
      // Eqs. 38-39 (with eq. 38 relabelled L'3): lines moved by the typed motors.
      EXPECT_TRUE(m1(g.proximal_axis)
                      .ToMultivector()
                      .IsNearlyEqualTo(got.proximal_axis.ToMultivector(), kAlgebraTolerance));
      EXPECT_TRUE(m12(g.distal_axis)
                      .ToMultivector()
                      .IsNearlyEqualTo(got.distal_axis.ToMultivector(), kAlgebraTolerance));
    }
  }
}

// The single-finger entry point gives the hand's answer (to rounding: a batch of angles that
// leaves the polynomial's range falls back to std::sin/std::cos as a whole).
TEST(KinematicsTest, FingerKinematicsEqualsHandKinematics) {
  const BarrettHandModel& model = Model();
  for (const HandState& s : RandomStates(model, 13)) {
    HandKinematics hand;
    ComputeHandKinematics(model, s, hand);
    for (Finger f : kFingers) {
      FingerKinematics one;
      ComputeFingerKinematics(model, s, f, one);
      EXPECT_LE(Error(one.fingertip.Euclidean(), hand[f].fingertip.Euclidean()), kPointToleranceM);
      EXPECT_LE(Error(one.distal_axis.Moment(), hand[f].distal_axis.Moment()), kPointToleranceM);
    }
  }
}

// F2 is F1's mirror image in the plane x = 0 when both have the same joint angles.
TEST(KinematicsTest, F1AndF2AreMirrorImages) {
  const BarrettHandModel& model = Model();
  const Eigen::Vector3d mirror(-1.0, 1.0, 1.0);
  for (HandState s : RandomStates(model, 14)) {
    s.proximal[1] = s.proximal[0];
    s.distal[1] = s.distal[0];
    HandKinematics fk;
    ComputeHandKinematics(model, s, fk);
    EXPECT_LE(Error(fk[Finger::kF2].fingertip.Euclidean(),
                    fk[Finger::kF1].fingertip.Euclidean().cwiseProduct(mirror)),
              kPointToleranceM);
    EXPECT_LE(Error(fk[Finger::kF2].distal_joint.Euclidean(),
                    fk[Finger::kF1].distal_joint.Euclidean().cwiseProduct(mirror)),
              kPointToleranceM);
  }
}

// Eq. 32 as printed, M1 = cos(t/2) + sin(t/2) L1, turns the opposite way to eqs. 33-34's
// cos - sin L: it is the rotation by -t. graspd's one form with L1 oriented per finger gives
// the manual's spread (D-H), the printed sign gives the mirrored spread.
TEST(KinematicsTest, Eq32SignFixGivesTheManualsSpread) {
  const BarrettHandModel& model = Model();
  const double spread = 0.9;
  for (Finger f : {Finger::kF1, Finger::kF2}) {
    const FingerGeometry& g = model.finger(f);
    const cga::Multivector l1 = g.spread_axis.ToMultivector();
    const cga::Multivector printed =
        std::cos(spread / 2) * cga::Multivector::Scalar(1.0) + std::sin(spread / 2) * l1;
    EXPECT_TRUE(printed.IsNearlyEqualTo(
        cga::Motor::Rotation(g.spread_axis, -spread).ToMultivector(), kAlgebraTolerance));
    const Eigen::Vector3d with_printed =
        cga::Point::FromMultivector(printed * g.proximal_joint.ToMultivector() * ~printed)
            .Euclidean();
    HandState s;
    s.spread = spread;
    FingerKinematics fk;
    ComputeFingerKinematics(model, s, f, fk);
    testing::DhFinger dh;
    testing::DhFingerKinematics(model.kinematics(), Index(f), spread, 0.0, 0.0, dh);
    EXPECT_LE(Error(fk.proximal_joint.Euclidean(), dh.proximal_joint), kPointToleranceM);
    EXPECT_GT(Error(with_printed, dh.proximal_joint), 0.01);  // the mirrored side
    testing::DhFingerKinematics(model.kinematics(), Index(f), -spread, 0.0, 0.0, dh);
    EXPECT_LE(Error(with_printed, dh.proximal_joint), kPointToleranceM);
  }
}

// Eq. 38 as printed calls M1 M2 L3 ~M2 ~M1 "L'1": it is the distal axis L'3 (the oracle's
// distal_axis, through the distal joint), and the spread column of eq. 40 needs L'1 = L1.
TEST(KinematicsTest, Eq38DefinesTheDistalAxisAndL1IsTheSpreadAxis) {
  const BarrettHandModel& model = Model();
  const HandState s = CoupledHandState(model, 1.1, {0.8, 0.5, 1.3});
  const Finger f = Finger::kF1;
  const FingerGeometry& g = model.finger(f);
  const cga::Motor m12 = cga::Motor::Rotation(g.spread_axis, s.spread) *
                         cga::Motor::Rotation(g.proximal_axis, s.proximal[0]);
  const cga::Multivector m = m12.ToMultivector();
  const cga::Multivector eq38 = m * g.distal_axis.ToMultivector() * ~m;
  FingerKinematics fk;
  ComputeFingerKinematics(model, s, f, fk);
  EXPECT_TRUE(eq38.IsNearlyEqualTo(fk.distal_axis.ToMultivector(), kAlgebraTolerance));
  const cga::Line printed_l1 = cga::Line::FromMultivector(eq38);
  EXPECT_TRUE(fk.spread_axis.ToMultivector().IsNearlyEqualTo(g.spread_axis.ToMultivector(), 0.0));

  // The spread column by finite differences is X . L1, not X . (eq. 38's line).
  HandState plus = s, minus = s;
  plus.spread += kStep;
  minus.spread -= kStep;
  FingerKinematics fp, fm;
  ComputeFingerKinematics(model, plus, f, fp);
  ComputeFingerKinematics(model, minus, f, fm);
  const Eigen::Vector3d fd = (fp.fingertip.Euclidean() - fm.fingertip.Euclidean()) / (2 * kStep);
  const Eigen::Vector3d with_l1 = PointVelocityAboutLine(g.spread_axis, fk.fingertip);
  const Eigen::Vector3d with_printed = PointVelocityAboutLine(printed_l1, fk.fingertip);
  EXPECT_LE(Error(with_l1, fd), kJacobianRelative * fd.norm());
  EXPECT_GT(Error(with_printed, fd), 0.1 * fd.norm());
}

// Eq. 40's X . L is the left contraction of the point onto the line; its Euclidean part is
// the velocity d x x + m of PointVelocityAboutLine.
TEST(KinematicsTest, Eq40ContractionIsThePointVelocity) {
  const BarrettHandModel& model = Model();
  const HandState s = CoupledHandState(model, 0.4, {1.2, 0.3, 0.9});
  HandKinematics fk;
  ComputeHandKinematics(model, s, fk);
  for (Finger f : kFingers) {
    const cga::Point& x = fk[f].fingertip;
    for (const cga::Line* l : {&fk[f].proximal_axis, &fk[f].distal_axis}) {
      const cga::Multivector v = cga::LeftContraction(x.ToMultivector(), l->ToMultivector());
      const Eigen::Vector3d euclidean(v[1], v[2], v[4]);  // e1, e2, e3
      EXPECT_LE(Error(euclidean, PointVelocityAboutLine(*l, x)), kAlgebraTolerance);
    }
  }
}

// Fingertip positions of a state, for finite differences.
Eigen::Vector3d Tip(const BarrettHandModel& model, const HandState& s, Finger f) {
  FingerKinematics fk;
  ComputeFingerKinematics(model, s, f, fk);
  return fk.fingertip.Euclidean();
}

void ExpectColumn(const Eigen::Vector3d& jacobian, const Eigen::Vector3d& fd, const char* what,
                  double* worst) {
  const double scale = std::fmax(fd.norm(), 1e-3 * kStep);
  const double relative = Error(jacobian, fd) / scale;
  *worst = std::fmax(*worst, relative);
  EXPECT_LE(relative, kJacobianRelative)
      << what << ": J = " << jacobian.transpose() << ", fd = " << fd.transpose();
}

// Joint and motor columns agree with central differences of the FK (relative 1e-6), coupled
// and broken away.
TEST(KinematicsTest, JacobiansMatchCentralDifferences) {
  const BarrettHandModel& model = Model();
  const Drivetrain& d = model.drivetrain();
  double worst = 0.0;
  for (const HandState& s : RandomStates(model, 15)) {
    HandKinematics fk;
    ComputeHandKinematics(model, s, fk);
    HandJacobians j;
    ComputeHandJacobians(model, s, fk, j);
    for (Finger f : kFingers) {
      const int k = Index(f);
      const bool spread = model.finger(f).has_spread;
      // Motor steps are scaled by the gear ratio so that every joint moves by ~kStep: a motor
      // step of kStep would move the fingertip by 1e-11 m, into the rounding noise.
      auto fd = [&](auto&& perturb, double step = kStep) {
        HandState plus = s, minus = s;
        perturb(plus, step);
        perturb(minus, -step);
        return Eigen::Vector3d((Tip(model, plus, f) - Tip(model, minus, f)) / (2 * step));
      };
      const FingertipJacobian& jf = j.fingers[k];
      ASSERT_EQ(jf.joints.cols(), spread ? 3 : 2);
      ASSERT_EQ(jf.motors.cols(), spread ? 2 : 1);
      const int o = spread ? 1 : 0;
      if (spread) {
        ExpectColumn(jf.joints.col(0), fd([](HandState& x, double h) { x.spread += h; }), "spread",
                     &worst);
        ExpectColumn(jf.motors.col(0),
                     fd([&](HandState& x, double h) { x.spread += h / d.spread_ratio; },
                        kStep * d.spread_ratio),
                     "spread motor", &worst);
      }
      ExpectColumn(jf.joints.col(o), fd([k](HandState& x, double h) { x.proximal[k] += h; }),
                   "proximal", &worst);
      ExpectColumn(jf.joints.col(o + 1), fd([k](HandState& x, double h) { x.distal[k] += h; }),
                   "distal", &worst);
      // The finger motor through the drivetrain (eq. 40 with q1): coupled or broken away.
      const Eigen::Vector3d motor_fd = fd(
          [&](HandState& x, double h) {
            if (x.breakaway[k]) {
              x.distal[k] += h * d.BreakawayDistalRate();
            } else {
              x.proximal[k] += h / d.proximal_ratio;
              x.distal[k] += h * d.CoupledDistalRate();
            }
          },
          kStep * d.proximal_ratio);
      ExpectColumn(jf.motors.col(o), motor_fd, "finger motor", &worst);
      // The hand's 9 x 4 motor Jacobian stacks the same columns.
      EXPECT_EQ(Eigen::Vector3d(j.motors.block<3, 1>(3 * k, 1 + k)),
                Eigen::Vector3d(jf.motors.col(o)));
      for (int other = 0; other < 3; ++other) {
        if (other != k) {
          EXPECT_TRUE((j.motors.block<3, 1>(3 * k, 1 + other).isZero()));
        }
      }
      if (!spread) {
        EXPECT_TRUE((j.motors.block<3, 1>(3 * k, 0).isZero()));
      }
    }
  }
  std::cout << "[jacobian] worst relative difference to central differences: " << worst << "\n";
}

// The joint Jacobians equal the D-H geometric Jacobian z_i x (p - o_i).
TEST(KinematicsTest, JacobiansMatchTheDhGeometricJacobian) {
  const BarrettHandModel& model = Model();
  for (const HandState& s : RandomStates(model, 16)) {
    HandKinematics fk;
    ComputeHandKinematics(model, s, fk);
    for (Finger f : kFingers) {
      const int k = Index(f);
      testing::DhFinger dh;
      testing::DhFingerKinematics(model.kinematics(), k, s.spread, s.proximal[k], s.distal[k], dh);
      const Eigen::Matrix3d expected = testing::DhFingertipJacobian(k, dh);
      FingertipJacobian j;
      ComputeFingertipJacobian(model, s, f, fk[f], j);
      const int o = model.finger(f).has_spread ? 1 : 0;
      if (o == 1) {
        EXPECT_LE(Error(j.joints.col(0), expected.col(0)), kPointToleranceM);
      }
      EXPECT_LE(Error(j.joints.col(o), expected.col(1)), kPointToleranceM);
      EXPECT_LE(Error(j.joints.col(o + 1), expected.col(2)), kPointToleranceM);
    }
  }
}

// Kinematics and Jacobians allocate nothing.
TEST(KinematicsTest, KinematicsDoNotAllocate) {
  const BarrettHandModel& model = Model();
  const HandState s = CoupledHandState(model, 0.5, {0.2, 0.9, 1.7});
  HandKinematics fk;
  HandJacobians j;
  FingerKinematics one;
  FingertipJacobian jf;
  const long before = g_allocations.load();
  for (int i = 0; i < 100; ++i) {
    ComputeHandKinematics(model, s, fk);
    ComputeHandJacobians(model, s, fk, j);
    ComputeFingerKinematics(model, s, Finger::kF3, one);
    ComputeFingertipJacobian(model, s, Finger::kF3, one, jf);
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
}

}  // namespace
}  // namespace graspd::hand
