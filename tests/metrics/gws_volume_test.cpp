// graspd/tests/metrics/gws_volume_test.cpp: grasp wrench space volume and the hull it comes
// from, against closed forms and a Monte Carlo estimate.
#include "server/metrics/gws_volume.h"

#include <gtest/gtest.h>

#include <random>

#include "tests/metrics/reference.h"

namespace graspd::metrics {
namespace {

using testing::EquatorTriple;
using testing::Points6;
using testing::QhullDefault;
using testing::ReferenceWrenches;

WrenchSpace Space(const std::vector<Contact>& contacts, double mu, int edges,
                  TorqueReference torque = {}) {
  WrenchSpace ws;
  ws.Assign(contacts, {mu, edges}, torque);
  return ws;
}

// Polytopes with known volume: the cube [-1, 1]^6 (64), the cross-polytope conv(+-e_i)
// (2^6 / 6!), and a simplex (1/6! times its determinant).
TEST(ConvexHull6, KnownPolytopeVolumes) {
  ConvexHull6 hull;
  Points6 cube(6, 64);
  for (int v = 0; v < 64; ++v) {
    for (int a = 0; a < 6; ++a)
      cube(a, v) = (v >> a) & 1 ? 1.0 : -1.0;
  }
  const HullSummary c = hull.Compute(cube, true);
  EXPECT_NEAR(c.volume, 64.0, 1e-10);
  EXPECT_NEAR(c.min_offset, 1.0, 1e-12);  // the inscribed ball of the cube
  Points6 cross(6, 12);
  cross << Eigen::Matrix<double, 6, 6>::Identity(), -Eigen::Matrix<double, 6, 6>::Identity();
  EXPECT_NEAR(hull.Compute(cross, true).volume, 64.0 / 720.0, 1e-12);
  Points6 simplex = Points6::Zero(6, 7);
  simplex.rightCols<6>() << 2, 1, 0, 0, 0, 0,  //
      0, 3, 0, 0, 1, 0,                        //
      0, 0, 1, 0, 0, 0,                        //
      0, 0, 0, 1, 0, 0,                        //
      1, 0, 0, 0, 2, 0,                        //
      0, 0, 0, 0, 0, 1;
  const double det = simplex.rightCols<6>().determinant();
  EXPECT_NEAR(hull.Compute(simplex, true).volume, std::abs(det) / 720.0, 1e-12);
}

// Flat input (points on a hyperplane) is reported, not thrown.
TEST(ConvexHull6, FlatInputIsNotFullDimensional) {
  ConvexHull6 hull;
  Points6 flat = Points6::Random(6, 20);
  flat.row(3).setZero();
  const HullSummary s = hull.Compute(flat, true);
  EXPECT_FALSE(s.full_dimensional);
  EXPECT_EQ(s.volume, 0.0);
}

// One ConvexHull6 reused across different inputs gives the results of fresh ones.
TEST(ConvexHull6, ReuseGivesTheSameResults) {
  ConvexHull6 reused;
  for (int trial = 0; trial < 5; ++trial) {
    const Points6 p = Points6::Random(6, 15 + trial);
    ConvexHull6 fresh;
    const HullSummary a = reused.Compute(p, true), b = fresh.Compute(p, true);
    EXPECT_EQ(a.volume, b.volume);
    EXPECT_EQ(a.min_offset, b.min_offset);
  }
}

// The equator triple's GWS volume: the library's hull (Q0 + verification) against qhull's
// default merging, and against a Monte Carlo estimate from the brute-force H-representation.
TEST(GwsVolume, EquatorTripleMatchesIndependentEstimates) {
  const auto contacts = EquatorTriple();
  const WrenchSpace ws = Space(contacts, 0.5, 4);
  const double volume = GraspWrenchSpaceVolume(ws);
  const Points6 w = ReferenceWrenches(contacts, 0.5, 4, 1.0);
  EXPECT_NEAR(volume, QhullDefault(w).volume, 1e-12);

  // Facets by brute force (all 6-subsets of the 12 wrenches whose hyperplane supports them).
  std::vector<std::pair<Eigen::Matrix<double, 6, 1>, double>> facets;
  const int n = static_cast<int>(w.cols());
  for (int mask = 0; mask < (1 << n); ++mask) {
    if (__builtin_popcount(static_cast<unsigned>(mask)) != 6) continue;
    int idx[6], c = 0;
    for (int b = 0; b < n; ++b) {
      if (mask & (1 << b)) idx[c++] = b;
    }
    Eigen::Matrix<double, 5, 6> d;
    for (int r = 0; r < 5; ++r)
      d.row(r) = (w.col(idx[r + 1]) - w.col(idx[0])).transpose();
    const Eigen::FullPivLU<Eigen::Matrix<double, 5, 6>> lu(d);
    if (lu.rank() != 5) continue;
    Eigen::Matrix<double, 6, 1> u = lu.kernel().col(0).normalized();
    double b = u.dot(w.col(idx[0]));
    const Eigen::VectorXd s = w.transpose() * u;
    if (s.minCoeff() >= b - 1e-9) {
      u = -u;
      b = -b;
    } else if (s.maxCoeff() > b + 1e-9) {
      continue;
    }
    facets.emplace_back(u, b);
  }
  ASSERT_FALSE(facets.empty());
  // Uniform samples in the bounding box; the hit fraction p has standard error
  // sqrt(p (1 - p) / N). Fixed seed, so the check is deterministic; 4 sigma as tolerance.
  const Eigen::Matrix<double, 6, 1> lo = w.rowwise().minCoeff(), hi = w.rowwise().maxCoeff();
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int samples = 400000;
  int inside = 0;
  for (int s = 0; s < samples; ++s) {
    Eigen::Matrix<double, 6, 1> x;
    for (int a = 0; a < 6; ++a)
      x[a] = lo[a] + (hi[a] - lo[a]) * unit(rng);
    bool in = true;
    for (const auto& [u, b] : facets) {
      if (u.dot(x) > b) {
        in = false;
        break;
      }
    }
    inside += in;
  }
  const double box = (hi - lo).prod();
  const double p = static_cast<double>(inside) / samples;
  const double sigma = box * std::sqrt(p * (1.0 - p) / samples);
  EXPECT_NEAR(volume, box * p, 4.0 * sigma);
}

// Torque rows scale by 1/rho, so the 6-volume scales by rho^-3.
TEST(GwsVolume, ScalesWithTheCubeOfTheInverseTorqueLength) {
  const auto contacts = EquatorTriple();
  const double v1 = GraspWrenchSpaceVolume(Space(contacts, 0.5, 8, {Eigen::Vector3d::Zero(), 1.0}));
  const double v2 = GraspWrenchSpaceVolume(Space(contacts, 0.5, 8, {Eigen::Vector3d::Zero(), 2.0}));
  EXPECT_GT(v1, 0.0);
  EXPECT_NEAR(v2, v1 / 8.0, 1e-12 * v1);
}

}  // namespace
}  // namespace graspd::metrics
