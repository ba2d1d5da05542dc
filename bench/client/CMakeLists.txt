# Benchmarks of the client: one campaign on 1 vs 2 graspd servers through graspctl (a driver
# printing the speed-up).
graspd_benchmark(campaign_bench SOURCES campaign_bench.cpp DEPS graspd_client)
target_compile_definitions(campaign_bench PRIVATE GRASPD_BINARY="$<TARGET_FILE:graspd>"
                           GRASPCTL="$<TARGET_FILE:graspctl>"
                           PLUGIN_DIR="${CMAKE_BINARY_DIR}/plugins")
add_dependencies(campaign_bench graspd graspctl)
