// graspd/server/common/cpu_guard.cpp: refuses to start on a CPU the build cannot run on.
//
// graspd builds for x86-64-v3 (AVX2 + FMA, every x86 server CPU since 2013) by default, because
// the CGA kernels are measured against targets on such machines (cmake option GRASPD_MARCH).
// On an older CPU the first AVX instruction would kill the process with SIGILL somewhere
// arbitrary; this check runs first (a priority constructor, compiled for baseline x86-64) and
// says what is wrong instead. It is linked into every graspd executable.
#include <cstdio>
#include <cstdlib>

#if defined(__x86_64__) && defined(GRASPD_REQUIRE_AVX2_FMA)
namespace {

__attribute__((constructor(101))) void RefuseUnsupportedCpu() {
  __builtin_cpu_init();
  if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma")) {
    std::fputs(
        "graspd: this build needs a CPU with AVX2 and FMA (x86-64-v3); rebuild with "
        "-DGRASPD_MARCH=x86-64 for older processors\n",
        stderr);
    std::_Exit(70);  // EX_SOFTWARE-style exit: a configuration problem, not a crash
  }
}

}  // namespace
#endif
