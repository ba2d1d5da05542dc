// graspd/server/service/number_checks.cpp
#include "server/service/number_checks.h"

#include <cmath>

#include "server/common/strings.h"

namespace graspd::service {

absl::Status CheckInRange(double value, double lo, double hi, bool lo_open, bool zero_is_default,
                          std::string_view field, std::string_view unit) {
  const bool in_range = std::isfinite(value) && (lo_open ? value > lo : value >= lo) && value <= hi;
  if (in_range || (zero_is_default && value == 0.0)) return absl::OkStatus();
  return absl::InvalidArgumentError(Cat(field, " = ", value, ": must lie in ", lo_open ? "(" : "[",
                                        lo, ", ", hi, "] ", unit,
                                        zero_is_default ? " (0: default)" : ""));
}

}  // namespace graspd::service
