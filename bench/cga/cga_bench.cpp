// Benchmarks of the CGA core. Each operation "X" is timed beside "X:baseline", the same
// operation done naively (a table-driven product over all 32 x 32 blade pairs, through general
// multivectors), in the same run, so scripts/bench_table.py can report machine-independent
// ratios. Inputs cycle through 1024 random values so nothing can be hoisted out of the loop.
#include <benchmark/benchmark.h>

#include <array>
#include <random>

#include "server/cga/circle.h"
#include "server/cga/detail/product_kernel.h"
#include "server/cga/motor.h"
#include "server/cga/multivector.h"

namespace graspd::cga {
namespace {

constexpr int kInputs = 1024;

struct alignas(64) Inputs {
  std::array<Multivector, kInputs> general;
  std::array<Motor, kInputs> motors;
  std::array<Point, kInputs> points;
};

const Inputs& TheInputs() {
  static const Inputs inputs = [] {
    Inputs in;
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int i = 0; i < kInputs; ++i) {
      for (unsigned k = 0; k < Multivector::kSize; ++k)
        in.general[i][k] = u(rng);
      const Eigen::Vector3d axis(u(rng), u(rng), u(rng) + 2.0);
      in.motors[i] = Motor::FromRotationTranslation(
          Eigen::AngleAxisd(3.0 * u(rng), axis.normalized()).toRotationMatrix(),
          Eigen::Vector3d(u(rng), u(rng), u(rng)));
      in.points[i] = Point::FromEuclidean(u(rng), u(rng), u(rng));
    }
    return in;
  }();
  return inputs;
}

Multivector NaiveGeometric(const Multivector& a, const Multivector& b) {
  Multivector out;
  detail::NaiveProduct(detail::ProductKind::kGeometric, a.data(), b.data(), out.data());
  return out;
}

Multivector NaiveOuter(const Multivector& a, const Multivector& b) {
  Multivector out;
  detail::NaiveProduct(detail::ProductKind::kOuter, a.data(), b.data(), out.data());
  return out;
}

void GeometricProduct(benchmark::State& state) {
  const Inputs& in = TheInputs();
  int i = 0;
  for (auto _ : state) {
    Multivector r = in.general[i] * in.general[(i + 1) & (kInputs - 1)];
    benchmark::DoNotOptimize(r);
    i = (i + 1) & (kInputs - 1);
  }
}

void GeometricProductBaseline(benchmark::State& state) {
  const Inputs& in = TheInputs();
  int i = 0;
  for (auto _ : state) {
    Multivector r = NaiveGeometric(in.general[i], in.general[(i + 1) & (kInputs - 1)]);
    benchmark::DoNotOptimize(r);
    i = (i + 1) & (kInputs - 1);
  }
}

void MotorOnPoint(benchmark::State& state) {
  const Inputs& in = TheInputs();
  int i = 0;
  for (auto _ : state) {
    Point r = in.motors[i](in.points[(i + 7) & (kInputs - 1)]);
    benchmark::DoNotOptimize(r);
    i = (i + 1) & (kInputs - 1);
  }
}

void MotorOnPointBaseline(benchmark::State& state) {
  const Inputs& in = TheInputs();
  int i = 0;
  for (auto _ : state) {
    const Multivector m = in.motors[i].ToMultivector();
    Multivector r = NaiveGeometric(
        NaiveGeometric(m, in.points[(i + 7) & (kInputs - 1)].ToMultivector()), m.Reverse());
    benchmark::DoNotOptimize(r);
    i = (i + 1) & (kInputs - 1);
  }
}

// A finger, eq. 37: x' = M1 M2 M3 x ~M3 ~M2 ~M1 with three different motors.
void ThreeMotorChain(benchmark::State& state) {
  const Inputs& in = TheInputs();
  int i = 0;
  for (auto _ : state) {
    // Applied one after the other: fewer operations than composing the three motors first.
    Point r = in.motors[i](in.motors[(i + 1) & (kInputs - 1)](
        in.motors[(i + 2) & (kInputs - 1)](in.points[(i + 7) & (kInputs - 1)])));
    benchmark::DoNotOptimize(r);
    i = (i + 1) & (kInputs - 1);
  }
}

void ThreeMotorChainBaseline(benchmark::State& state) {
  const Inputs& in = TheInputs();
  int i = 0;
  for (auto _ : state) {
    const Multivector m1 = in.motors[i].ToMultivector();
    const Multivector m2 = in.motors[(i + 1) & (kInputs - 1)].ToMultivector();
    const Multivector m3 = in.motors[(i + 2) & (kInputs - 1)].ToMultivector();
    const Multivector m = NaiveGeometric(NaiveGeometric(m1, m2), m3);
    Multivector r = NaiveGeometric(
        NaiveGeometric(m, in.points[(i + 7) & (kInputs - 1)].ToMultivector()), m.Reverse());
    benchmark::DoNotOptimize(r);
    i = (i + 1) & (kInputs - 1);
  }
}

// eq. 10: z* = x1 ^ x2 ^ x3.
void CircleFromThreePoints(benchmark::State& state) {
  const Inputs& in = TheInputs();
  int i = 0;
  for (auto _ : state) {
    Circle z = Circle::Through(in.points[i], in.points[(i + 1) & (kInputs - 1)],
                               in.points[(i + 2) & (kInputs - 1)]);
    benchmark::DoNotOptimize(z);
    i = (i + 1) & (kInputs - 1);
  }
}

void CircleFromThreePointsBaseline(benchmark::State& state) {
  const Inputs& in = TheInputs();
  int i = 0;
  for (auto _ : state) {
    Multivector z = NaiveOuter(NaiveOuter(in.points[i].ToMultivector(),
                                          in.points[(i + 1) & (kInputs - 1)].ToMultivector()),
                               in.points[(i + 2) & (kInputs - 1)].ToMultivector());
    benchmark::DoNotOptimize(z);
    i = (i + 1) & (kInputs - 1);
  }
}

BENCHMARK(GeometricProduct)->Name("cga/geometric_product");
BENCHMARK(GeometricProductBaseline)->Name("cga/geometric_product:baseline");
BENCHMARK(MotorOnPoint)->Name("cga/motor_on_point");
BENCHMARK(MotorOnPointBaseline)->Name("cga/motor_on_point:baseline");
BENCHMARK(ThreeMotorChain)->Name("cga/three_motor_chain");
BENCHMARK(ThreeMotorChainBaseline)->Name("cga/three_motor_chain:baseline");
BENCHMARK(CircleFromThreePoints)->Name("cga/circle_from_three_points");
BENCHMARK(CircleFromThreePointsBaseline)->Name("cga/circle_from_three_points:baseline");

}  // namespace
}  // namespace graspd::cga

BENCHMARK_MAIN();
