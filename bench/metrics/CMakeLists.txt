# Benchmarks of server/metrics, each beside a naive baseline in the same run: plain qhull with
# its default options (fresh state per call), on the union (eps1, volume) or on the explicit
# Minkowski sum (epsinf). The baselines call qhull directly, so qhull_r is linked here too.
find_package(PkgConfig REQUIRED)
pkg_check_modules(QHULL_R REQUIRED IMPORTED_TARGET qhull_r)

graspd_benchmark(metrics_bench
  SOURCES metrics_bench.cpp
  DEPS graspd_metrics PkgConfig::QHULL_R)
