// Tests of NormalHash (plugins/common/normal_hash.h) against a brute-force scan.
#include "plugins/common/normal_hash.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

namespace graspd::styles {
namespace {

std::vector<Eigen::Vector3d> RandomNormals(int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  std::vector<Eigen::Vector3d> n;
  for (int i = 0; i < count; ++i)
    n.push_back(Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized());
  return n;
}

// For several cell sizes and radii, ForEachNear visits exactly the normals a full scan finds.
TEST(NormalHash, MatchesABruteForceScan) {
  const std::vector<Eigen::Vector3d> normals = RandomNormals(2000, 3);
  const std::vector<Eigen::Vector3d> targets = RandomNormals(50, 4);
  for (double cell : {0.01, 0.1, 0.5}) {
    const NormalHash hash(normals, cell);
    for (double radius : {0.05, 0.2}) {
      for (const Eigen::Vector3d& t : targets) {
        std::vector<int> found, expected;
        hash.ForEachNear(t, radius, [&](int i) { found.push_back(i); });
        for (int i = 0; i < static_cast<int>(normals.size()); ++i) {
          if ((normals[i] - t).norm() <= radius) expected.push_back(i);
        }
        std::sort(found.begin(), found.end());
        EXPECT_EQ(found, expected) << "cell " << cell << " radius " << radius;
      }
    }
  }
}

// An empty set is fine to build and to query.
TEST(NormalHash, EmptySet) {
  const NormalHash hash({}, 0.1);
  int visits = 0;
  hash.ForEachNear(Eigen::Vector3d::UnitX(), 0.5, [&](int) { ++visits; });
  EXPECT_EQ(visits, 0);
}

}  // namespace
}  // namespace graspd::styles
