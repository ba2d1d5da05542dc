// graspd/server/service/number_checks.h: the range check behind the numbers a request gives
// (protocol parameters, servo camera settings, primitive sizes).
#pragma once

#include <string_view>

#include "absl/status/status.h"

namespace graspd::service {

// OK if `value` is finite and lies in [lo, hi] ((lo, hi] when lo_open), or is 0 and
// zero_is_default (the caller then uses its default). Otherwise InvalidArgument
// "FIELD = VALUE: must lie in [LO, HI] UNIT", ending " (0: default)" when zero_is_default.
absl::Status CheckInRange(double value, double lo, double hi, bool lo_open, bool zero_is_default,
                          std::string_view field, std::string_view unit);

}  // namespace graspd::service
