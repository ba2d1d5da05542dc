// graspd/server/metrics/detail/validation.h: the input checks shared by the metrics, so every
// message names the field, the value and the rule in the same words.
#pragma once

#include <Eigen/Core>
#include <string>
#include <string_view>

namespace graspd::metrics::detail {

// The value as the message shows it ("nan", "inf", "0.5").
std::string FormatValue(double value);

// The message is built only on failure, so checks of valid input do not allocate.
// @throws std::invalid_argument "<field>.<x|y|z> is <value>: <what> must be finite".
void CheckFinite(const Eigen::Vector3d& v, std::string_view field, const char* what);

// @throws std::invalid_argument "<field> is <value>: <rule>" unless ok.
void CheckValue(bool ok, double value, std::string_view field, const char* rule);

}  // namespace graspd::metrics::detail
