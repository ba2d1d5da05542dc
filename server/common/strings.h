// graspd/server/common/strings.h: Cat(), message building for errors.
//
// Debian's Abseil is built as C++14, so its StrCat does not take std::string_view; this small
// stream-based Cat takes anything printable (numbers with up to 12 significant digits).
#pragma once

#include <iomanip>
#include <sstream>
#include <string>

namespace graspd {

template <typename... Parts>
std::string Cat(const Parts&... parts) {
  std::ostringstream out;
  out << std::setprecision(12);
  (out << ... << parts);
  return out.str();
}

}  // namespace graspd
