// graspd/server/geometry/detail/text.h: number formatting for error messages (internal).
#pragma once

#include <Eigen/Core>
#include <cstdio>
#include <string>

namespace graspd::geometry::detail {

// Shortest readable form: 6 significant digits, "nan" and "inf" spelled out.
inline std::string FormatNumber(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

inline std::string FormatPoint(const Eigen::Vector3d& p) {
  return "(" + FormatNumber(p.x()) + ", " + FormatNumber(p.y()) + ", " + FormatNumber(p.z()) + ")";
}

}  // namespace graspd::geometry::detail
