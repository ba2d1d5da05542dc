// graspd/server/common/check.h: the three levels of checks used across graspd.
//
//  * GRASPD_CHECK_ARG(cond, msg)  user input: throws std::invalid_argument naming the rule.
//  * GRASPD_INVARIANT(cond, msg)  broken internal invariant: prints and aborts, always on.
//  * GRASPD_DEBUG_ASSERT(cond)    costly self-checks, compiled in debug builds only.
//
// Messages are built with std::format-free string concatenation so this header stays
// dependency-free; callers pass whatever std::string expression describes the value.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace graspd {

[[noreturn]] inline void ThrowInvalidArgument(const std::string& message) {
  throw std::invalid_argument(message);
}

[[noreturn]] inline void AbortOnBrokenInvariant(const char* condition, const std::string& message,
                                                const char* file, int line) {
  std::fprintf(stderr, "graspd: broken invariant (%s) at %s:%d: %s\n", condition, file, line,
               message.c_str());
  std::abort();
}

}  // namespace graspd

#define GRASPD_CHECK_ARG(condition, message)                   \
  do {                                                         \
    if (!(condition)) ::graspd::ThrowInvalidArgument(message); \
  } while (false)

#define GRASPD_INVARIANT(condition, message)                                                       \
  do {                                                                                             \
    if (!(condition)) ::graspd::AbortOnBrokenInvariant(#condition, (message), __FILE__, __LINE__); \
  } while (false)

#ifndef NDEBUG
#define GRASPD_DEBUG_ASSERT(condition) GRASPD_INVARIANT(condition, "debug assertion")
#else
#define GRASPD_DEBUG_ASSERT(condition) \
  do {                                 \
  } while (false)
#endif
