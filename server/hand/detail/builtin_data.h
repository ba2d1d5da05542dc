// graspd/server/hand/detail/builtin_data.h: the text of server/hand/data/barrett_bh8.json,
// compiled into the library (CMake writes builtin_data.cpp from builtin_data.cpp.in), so a
// model can be built without finding the file at run time.
#pragma once

#include <string_view>

namespace graspd::hand::detail {

std::string_view BuiltinHandDataJson();

}  // namespace graspd::hand::detail
