// graspd/server/geometry/detail/size_checks.h: the size rule of the surface library
// (internal).
#pragma once

#include <cmath>
#include <string>

#include "server/common/check.h"
#include "server/geometry/detail/text.h"
#include "server/geometry/revolution_surface.h"

namespace graspd::geometry::detail {

// @throws std::invalid_argument "<what>: <field> = <value> must be ..." unless value is a
//         finite size in [kMinLibrarySize_m, kMaxLibrarySize_m].
inline void CheckSize(const std::string& what, const std::string& field, double value) {
  GRASPD_CHECK_ARG(std::isfinite(value) && value >= kMinLibrarySize_m && value <= kMaxLibrarySize_m,
                   what + ": " + field + " = " + FormatNumber(value) + " must be in [" +
                       FormatNumber(kMinLibrarySize_m) + ", " + FormatNumber(kMaxLibrarySize_m) +
                       "] m");
}

}  // namespace graspd::geometry::detail
