// graspd/server/service/metrics_text.h: the lexical pieces of Prometheus' text exposition format
// 0.0.4: name rules, escaping, and how numbers are written.
//
// Escaping: a label value escapes backslash, double quote and line feed (\\ \" \n); a HELP text
// escapes backslash and line feed only. Numbers are what Go's ParseFloat reads back exactly:
// integers as integers, other values in the shortest round-trip form, and +Inf, -Inf, NaN.
#pragma once

#include <string>
#include <string_view>

namespace graspd::service {

// [a-zA-Z_:][a-zA-Z0-9_:]*
bool IsValidMetricName(std::string_view name);
// [a-zA-Z_][a-zA-Z0-9_]*, and not starting with "__" (reserved for Prometheus itself).
bool IsValidLabelName(std::string_view name);

std::string EscapeLabelValue(std::string_view value);
std::string EscapeHelp(std::string_view help);
std::string FormatMetricValue(double value);

}  // namespace graspd::service
