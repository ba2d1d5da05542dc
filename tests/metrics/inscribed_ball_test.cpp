// graspd/tests/metrics/inscribed_ball_test.cpp: eps1 from the nearest facet only
// (ConvexHull6::ComputeInscribedBall) against plain qhull's whole hull and brute force.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "server/metrics/convex_hull.h"
#include "server/metrics/wrench_space.h"
#include "tests/metrics/reference.h"

namespace graspd::metrics {
namespace {

using testing::BruteForceEpsilon;
using testing::OnSphere;
using testing::Points6;
using testing::QhullDefault;
using testing::ReferenceWrenches;

// Offsets from the same points in double precision on both sides (see epsilon_test.cpp).
constexpr double kExactTolerance = 1e-9;

double ReferenceRadius(const Points6& points) {
  const testing::QhullReference reference = QhullDefault(points);
  EXPECT_TRUE(reference.ok);
  return std::max(0.0, reference.min_offset);
}

// k contacts on a cylinder of radius r about z at random angles and heights, normals inward
// and tilted by up to 0.3 rad, as a power grasp's links and palm press on a bottle.
std::vector<Contact> OnCylinder(int k, double r, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> angle(0.0, 2.0 * std::numbers::pi);
  std::uniform_real_distribution<double> height(-0.04, 0.04), tilt(-0.3, 0.3);
  std::vector<Contact> contacts;
  for (int i = 0; i < k; ++i) {
    const double a = angle(rng);
    const Eigen::Vector3d radial(std::cos(a), std::sin(a), 0.0);
    const Eigen::Vector3d n =
        (-radial + Eigen::Vector3d(tilt(rng), tilt(rng), tilt(rng))).normalized();
    contacts.push_back({r * radial + Eigen::Vector3d(0.0, 0.0, height(rng)), n});
  }
  return contacts;
}

// The sim's grasps: 4 to 7 contacts, 8 cone edges (32 to 56 wrenches). The nearest-facet hull
// gives the whole hull's radius on every one, both for force closure and without it, and does
// so from part of the points (else it would be no cheaper than the whole hull).
TEST(InscribedBall, PowerGraspsMatchTheWholeHull) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> mu(0.1, 1.0);
  ConvexHull6 hull;
  int closure = 0, refined = 0, used = 0, total = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int k = 4 + trial % 4;
    const auto contacts = OnCylinder(k, 0.035, rng);
    WrenchSpace ws;
    ws.Assign(contacts, {mu(rng), 8}, {});
    if (ws.affine_rank() < 6) continue;
    const double expected = ReferenceRadius(ws.wrenches());
    const InscribedBall ball = hull.ComputeInscribedBall(ws.wrenches());
    EXPECT_TRUE(ball.full_dimensional) << "trial " << trial;
    EXPECT_NEAR(ball.radius, expected, kExactTolerance) << "trial " << trial;
    closure += expected > 0.0;
    if (ball.refined) {
      ++refined;
      used += ball.points_used;
      total += ws.num_wrenches();
    }
  }
  EXPECT_GT(closure, 10);  // both outcomes are exercised
  EXPECT_LT(closure, 35);
  EXPECT_GE(refined, 36);          // the fallback is the exception
  EXPECT_LT(used, total * 3 / 4);  // and the partial hull is a part
}

// Small grasps against brute force over every 6-subset, which assumes nothing about hulls.
TEST(InscribedBall, SmallGraspsMatchBruteForce) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> gauss;
  ConvexHull6 hull;
  for (int trial = 0; trial < 12; ++trial) {
    std::vector<Eigen::Vector3d> d;
    for (int i = 0; i < 3 + trial % 2; ++i)
      d.emplace_back(gauss(rng), gauss(rng), gauss(rng));
    const auto contacts = OnSphere(d, 0.05);
    WrenchSpace ws;
    ws.Assign(contacts, {0.6, 4}, {});
    const double expected =
        BruteForceEpsilon(ReferenceWrenches(contacts, 0.6, 4, ws.torque_length_m()));
    EXPECT_NEAR(hull.ComputeInscribedBall(ws.wrenches()).radius, expected, kExactTolerance)
        << "trial " << trial;
  }
}

// Degenerate input: repeated points change nothing, a symmetric grasp (many facets at the same
// distance) still gives the right radius, and flat input is not full-dimensional.
TEST(InscribedBall, DegenerateInputGivesTheWholeHullsAnswer) {
  ConvexHull6 hull;
  WrenchSpace ws;
  ws.Assign(testing::Tetrahedron(), {0.5, 8}, {});
  const Points6 once = ws.wrenches();
  Points6 twice(6, 2 * once.cols());
  twice << once, once;
  const double expected = ReferenceRadius(once);
  EXPECT_GT(expected, 0.0);
  EXPECT_NEAR(hull.ComputeInscribedBall(once).radius, expected, kExactTolerance);
  EXPECT_NEAR(hull.ComputeInscribedBall(twice).radius, expected, kExactTolerance);

  ws.Assign(testing::EquatorTriple(0.04), {0.5, 8}, {});
  EXPECT_NEAR(hull.ComputeInscribedBall(ws.wrenches()).radius, ReferenceRadius(ws.wrenches()),
              kExactTolerance);

  Points6 flat = once;
  flat.row(5).setZero();  // every point in the hyperplane x_5 = 0
  const InscribedBall f = hull.ComputeInscribedBall(flat);
  EXPECT_FALSE(f.full_dimensional);
  EXPECT_EQ(f.radius, 0.0);
  EXPECT_FALSE(hull.ComputeInscribedBall(once.leftCols(6)).full_dimensional);
}

// A hull object reused across sizes, and between whole-hull calls, answers as a fresh one.
TEST(InscribedBall, ReusedHullAnswersAsAFreshOne) {
  std::mt19937_64 rng(3);
  ConvexHull6 reused;
  for (int trial = 0; trial < 8; ++trial) {
    WrenchSpace ws;
    ws.Assign(OnCylinder(7 - trial % 4, 0.04, rng), {0.5, 8}, {});
    ConvexHull6 fresh;
    const InscribedBall a = reused.ComputeInscribedBall(ws.wrenches());
    const InscribedBall b = fresh.ComputeInscribedBall(ws.wrenches());
    EXPECT_EQ(a.radius, b.radius) << "trial " << trial;
    EXPECT_EQ(a.points_used, b.points_used) << "trial " << trial;
    (void)reused.Compute(ws.wrenches(), /*want_volume=*/true);
  }
}

long ResidentKb() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

// A hull object reused for many grasps (a plugin's per-thread workspace) keeps its memory flat:
// each qhull run returns the last one's memory. It once kept every run's facets, about 90 kB
// per 48-point grasp (90 MB over this loop). AddressSanitizer holds freed memory in quarantine,
// so the bound is not checked under it.
TEST(InscribedBall, ReusedHullDoesNotGrowWithEveryGrasp) {
  std::mt19937_64 rng(17);
  WrenchSpace ws;
  ws.Assign(OnCylinder(6, 0.035, rng), {0.5, 8}, {});
  ConvexHull6 hull;
  for (int i = 0; i < 20; ++i) {  // warm up the allocator
    (void)hull.ComputeInscribedBall(ws.wrenches());
    (void)hull.Compute(ws.wrenches(), /*want_volume=*/true);
  }
  const long before_kb = ResidentKb();
  for (int i = 0; i < 1000; ++i) {
    (void)hull.ComputeInscribedBall(ws.wrenches());
    (void)hull.Compute(ws.wrenches(), /*want_volume=*/true);
  }
  const long after_kb = ResidentKb();
  std::printf("resident memory over 2000 hulls: %ld -> %ld kB\n", before_kb, after_kb);
#if !defined(__SANITIZE_ADDRESS__)
  ASSERT_GT(before_kb, 0);
  EXPECT_LT(after_kb - before_kb, 16 * 1024);
#endif
}

TEST(InscribedBall, RefusesNonFinitePoints) {
  Points6 points = Points6::Random(6, 10);
  points(2, 3) = std::numeric_limits<double>::quiet_NaN();
  ConvexHull6 hull;
  EXPECT_THROW(hull.ComputeInscribedBall(points), std::invalid_argument);
}

}  // namespace
}  // namespace graspd::metrics
