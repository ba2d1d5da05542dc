# Benchmarks of server/service: the server's overhead on an evaluation against the same work
# in-process, and trials per second with 1 vs 2 workers (a driver printing ratios).
graspd_benchmark(service_bench SOURCES service_bench.cpp DEPS graspd_service graspd_client)
target_compile_definitions(service_bench PRIVATE GRASPD_BINARY="$<TARGET_FILE:graspd>"
                           PLUGIN_DIR="${CMAKE_BINARY_DIR}/plugins")
add_dependencies(service_bench graspd)
