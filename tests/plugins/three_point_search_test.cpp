// Tests of three_point's search (plugins/three_point/three_point_search.h) on hand-made
// samples, where the answer is known: the symmetric rule (eq. 43) first, the relaxed rule
// (eq. 47) only without a symmetric triple, and eq. 46's filter.
#include "plugins/three_point/three_point_search.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace graspd::styles {
namespace {

constexpr double kExact = 1e-12;

geometry::SurfaceSample Radial(double angle_rad, double radius_m) {
  geometry::SurfaceSample s;
  s.n_O = {std::cos(angle_rad), std::sin(angle_rad), 0.0};
  s.p_OS = radius_m * s.n_O;
  return s;
}

// Three radial samples 120 degrees apart are found as one symmetric triple with equal forces.
TEST(ThreePointSearch, FindsTheSymmetricTriple) {
  const double third = 2.0 * std::numbers::pi / 3.0;
  const std::vector<geometry::SurfaceSample> samples = {
      Radial(0.1, 0.04), Radial(0.1 + third, 0.04), Radial(0.1 + 2 * third, 0.04)};
  const ThreePointSearchResult r = FindEquilibriumTriples(samples, Eigen::Vector3d::Zero(), {});
  ASSERT_EQ(r.critical.size(), 3u);
  ASSERT_EQ(r.triples.size(), 1u);
  EXPECT_EQ(r.kind, TripleKind::kSymmetric);
  EXPECT_LT(r.triples[0].residual, 1e-9);
  for (double w : r.triples[0].force_weight)
    EXPECT_EQ(w, 1.0);
}

// Normals at +-40 degrees against one at 180: no symmetric triple; eq. 47 gives F1 = F2 = 1 and
// F3 = -2 n1 . n3 = 2 cos 40 deg, which balances the forces exactly.
TEST(ThreePointSearch, FallsBackToTheRelaxedRule) {
  const double a = 40.0 * std::numbers::pi / 180.0;
  const std::vector<geometry::SurfaceSample> samples = {Radial(a, 0.05), Radial(-a, 0.05),
                                                        Radial(std::numbers::pi, 0.03)};
  const ThreePointSearchResult r = FindEquilibriumTriples(samples, Eigen::Vector3d::Zero(), {});
  ASSERT_EQ(r.triples.size(), 1u);
  EXPECT_EQ(r.kind, TripleKind::kRelaxed);
  const Triple& t = r.triples[0];
  EXPECT_EQ(t.sample[2], 2);  // the axis n3 is the opposing sample
  EXPECT_NEAR(t.force_weight[2], 2.0 * std::cos(a), kExact);
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k)
    force += t.force_weight[k] * r.critical[t.sample[k]].n_O;
  EXPECT_LT(force.norm(), 1e-12);

  ThreePointSearchOptions strict;
  strict.allow_relaxed = false;
  EXPECT_TRUE(FindEquilibriumTriples(samples, Eigen::Vector3d::Zero(), strict).triples.empty());
}

// Eq. 46: a sample whose normal misses the centre is not critical; the particle's zero normals
// are ignored.
TEST(ThreePointSearch, KeepsOnlyCriticalPoints) {
  geometry::SurfaceSample tilted = Radial(0.0, 0.04);
  tilted.n_O = Eigen::Vector3d(1.0, 1.0, 0.0).normalized();  // 45 deg off the radius
  geometry::SurfaceSample particle;
  particle.p_OS = {0.01, 0.0, 0.0};
  particle.n_O = Eigen::Vector3d::Zero();
  const ThreePointSearchResult r =
      FindEquilibriumTriples({tilted, particle, Radial(1.0, 0.04)}, Eigen::Vector3d::Zero(), {});
  EXPECT_EQ(r.critical.size(), 1u);
  EXPECT_TRUE(r.triples.empty());
}

// Contacts closer than min_separation_m are not a triple (two fingertips cannot share a point).
TEST(ThreePointSearch, RejectsContactsTooCloseTogether) {
  const double third = 2.0 * std::numbers::pi / 3.0;
  const std::vector<geometry::SurfaceSample> samples = {Radial(0.0, 0.005), Radial(third, 0.005),
                                                        Radial(2 * third, 0.005)};
  EXPECT_TRUE(FindEquilibriumTriples(samples, Eigen::Vector3d::Zero(), {}).triples.empty());
}

}  // namespace
}  // namespace graspd::styles
