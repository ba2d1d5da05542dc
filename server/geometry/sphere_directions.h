// graspd/server/geometry/sphere_directions.h: evenly spread unit directions, a Fibonacci
// spiral on the sphere: nearly uniform, no poles, the same every time. Used wherever graspd
// samples directions (hull support points, extreme vertices, orientation hypotheses, stored
// contour views).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace graspd::geometry {

// Direction i of count (0 <= i < count): z falls from near +1 to near -1 in equal steps while
// the azimuth turns by the golden angle, pi (3 - sqrt 5).
inline Eigen::Vector3d FibonacciDirection(int i, int count) {
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  const double z = 1.0 - (2.0 * i + 1.0) / count;
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  const double phi = golden * i;
  return {r * std::cos(phi), r * std::sin(phi), z};
}

}  // namespace graspd::geometry
