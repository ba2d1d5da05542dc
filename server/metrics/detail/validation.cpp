// graspd/server/metrics/detail/validation.cpp: shared input checks.
#include "server/metrics/detail/validation.h"

#include <cmath>
#include <cstdio>

#include "server/common/check.h"

namespace graspd::metrics::detail {

std::string FormatValue(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

void CheckFinite(const Eigen::Vector3d& v, std::string_view field, const char* what) {
  static constexpr const char* kAxis[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    GRASPD_CHECK_ARG(std::isfinite(v[a]), std::string(field) + "." + kAxis[a] + " is " +
                                              FormatValue(v[a]) + ": " + what + " must be finite");
  }
}

void CheckValue(bool ok, double value, std::string_view field, const char* rule) {
  GRASPD_CHECK_ARG(ok, std::string(field) + " is " + FormatValue(value) + ": " + rule);
}

}  // namespace graspd::metrics::detail
