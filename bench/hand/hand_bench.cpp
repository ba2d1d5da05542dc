// Benchmarks of the BH8 hand model (server/hand). Each operation "X" is timed beside
// "X:baseline" in the same run, so scripts/bench_table.py reports machine-independent ratios:
//   hand/fk_full_hand            every point, axis line and link motor of the three fingers
//                                (CGA motors, eqs. 32-39)
//     :baseline                  the same points and axes from Craig modified D-H 4 x 4 Eigen
//                                matrices (tests/hand/dh_reference.h), std::sin/std::cos
//   hand/fk_and_jacobians        the FK above plus the three fingertip Jacobians (eq. 40),
//                                joint and motor columns
//     :baseline                  D-H FK plus the geometric Jacobian z_i x (p - o_i)
//   hand/dh_fk_batched_trig      not a pair: the D-H baseline again, but with its nine angles
//                                cos and sin from the same batched polynomial the CGA code
//                                uses (server/hand/detail/sincos.h), to show how much of the
//                                difference is trigonometry and how much algebra
//   hand/inverse_three_contacts  the exact inverse of three fingertip contacts (spread by
//                                atan2, proximal by a 1-D root find), hand level
//     :baseline                  one D-H FK of the full hand, so the ratio says how many D-H
//                                FKs one inverse costs (there is no D-H inverse to race)
// Inputs cycle through 1024 random states (or reachable contacts) so nothing can be hoisted.
#include <benchmark/benchmark.h>

#include <array>
#include <random>

#include "server/hand/barrett_hand_model.h"
#include "server/hand/detail/sincos.h"
#include "server/hand/hand_state.h"
#include "server/hand/kinematics.h"
#include "server/hand/target_pose.h"
#include "tests/hand/dh_reference.h"

namespace graspd::hand {
namespace {

constexpr int kInputs = 1024;

struct Inputs {
  BarrettHandModel model = BarrettHandModel::Builtin();
  std::array<HandState, kInputs> states;
  std::array<std::array<Eigen::Vector3d, 3>, kInputs> contacts;
};

const Inputs& TheInputs() {
  static const Inputs inputs = [] {
    Inputs in;
    std::mt19937_64 rng(7);
    const JointLimits& l = in.model.limits();
    std::uniform_real_distribution<double> spread(l.spread_lower, l.spread_upper);
    std::uniform_real_distribution<double> proximal(l.proximal_lower, l.proximal_upper);
    for (int i = 0; i < kInputs; ++i) {
      in.states[i] =
          CoupledHandState(in.model, spread(rng), {proximal(rng), proximal(rng), proximal(rng)});
      HandKinematics fk;
      ComputeHandKinematics(in.model, in.states[i], fk);
      for (Finger f : kFingers)
        in.contacts[i][Index(f)] = fk[f].fingertip.Euclidean();
    }
    return in;
  }();
  return inputs;
}

void DhHand(const KinematicParameters& p, const HandState& s,
            std::array<testing::DhFinger, 3>& out) {
  for (int k = 0; k < 3; ++k) {
    testing::DhFingerKinematics(p, k, s.spread, s.proximal[k], s.distal[k], out[k]);
  }
}

void FkFullHand(benchmark::State& state) {
  const Inputs& in = TheInputs();
  HandKinematics fk;
  int i = 0;
  for (auto _ : state) {
    ComputeHandKinematics(in.model, in.states[i], fk);
    benchmark::DoNotOptimize(fk);
    i = (i + 1) & (kInputs - 1);
  }
}

void FkFullHandBaseline(benchmark::State& state) {
  const Inputs& in = TheInputs();
  std::array<testing::DhFinger, 3> fk;
  int i = 0;
  for (auto _ : state) {
    DhHand(in.model.kinematics(), in.states[i], fk);
    benchmark::DoNotOptimize(fk);
    i = (i + 1) & (kInputs - 1);
  }
}

void DhFkBatchedTrig(benchmark::State& state) {
  const Inputs& in = TheInputs();
  const KinematicParameters& p = in.model.kinematics();
  std::array<testing::DhFinger, 3> fk;
  int i = 0;
  for (auto _ : state) {
    const HandState& s = in.states[i];
    double theta[12] = {}, sines[12], cosines[12];
    for (int k = 0; k < 3; ++k) {
      const std::array<double, 3> t = testing::DhThetas(p, k, s.spread, s.proximal[k], s.distal[k]);
      for (int j = 0; j < 3; ++j)
        theta[3 * k + j] = t[j];
    }
    detail::SinCos(theta, sines, cosines);
    for (int k = 0; k < 3; ++k) {
      testing::DhFingerKinematicsCS(p, k, {cosines[3 * k], cosines[3 * k + 1], cosines[3 * k + 2]},
                                    {sines[3 * k], sines[3 * k + 1], sines[3 * k + 2]}, fk[k]);
    }
    benchmark::DoNotOptimize(fk);
    i = (i + 1) & (kInputs - 1);
  }
}

void FkAndJacobians(benchmark::State& state) {
  const Inputs& in = TheInputs();
  HandKinematics fk;
  HandJacobians jacobians;
  int i = 0;
  for (auto _ : state) {
    ComputeHandKinematics(in.model, in.states[i], fk);
    ComputeHandJacobians(in.model, in.states[i], fk, jacobians);
    benchmark::DoNotOptimize(jacobians);
    i = (i + 1) & (kInputs - 1);
  }
}

void FkAndJacobiansBaseline(benchmark::State& state) {
  const Inputs& in = TheInputs();
  std::array<testing::DhFinger, 3> fk;
  std::array<Eigen::Matrix3d, 3> jacobians;
  int i = 0;
  for (auto _ : state) {
    DhHand(in.model.kinematics(), in.states[i], fk);
    for (int k = 0; k < 3; ++k)
      jacobians[k] = testing::DhFingertipJacobian(k, fk[k]);
    benchmark::DoNotOptimize(jacobians);
    i = (i + 1) & (kInputs - 1);
  }
}

void InverseThreeContacts(benchmark::State& state) {
  const Inputs& in = TheInputs();
  const TargetOptions options;
  HandTarget target;
  int i = 0;
  for (auto _ : state) {
    SolveHandTarget(in.model, in.contacts[i], options, target);
    benchmark::DoNotOptimize(target);
    i = (i + 1) & (kInputs - 1);
  }
}

BENCHMARK(FkFullHand)->Name("hand/fk_full_hand");
BENCHMARK(FkFullHandBaseline)->Name("hand/fk_full_hand:baseline");
BENCHMARK(DhFkBatchedTrig)->Name("hand/dh_fk_batched_trig");
BENCHMARK(FkAndJacobians)->Name("hand/fk_and_jacobians");
BENCHMARK(FkAndJacobiansBaseline)->Name("hand/fk_and_jacobians:baseline");
BENCHMARK(InverseThreeContacts)->Name("hand/inverse_three_contacts");
BENCHMARK(FkFullHandBaseline)->Name("hand/inverse_three_contacts:baseline");

}  // namespace
}  // namespace graspd::hand

BENCHMARK_MAIN();
