# Benchmarks of server/kinematic: the whole-hand collision check against a primitive and a
# 65k-triangle YCB mesh, and the kinematic closure, each beside a baseline in the same run
# (other FCL bounding volumes, a tessellated primitive).
graspd_benchmark(kinematic_bench SOURCES kinematic_bench.cpp DEPS graspd_kinematic)
# The mustard bottle comes from ../shared/datasets (tests/support/oracle.h).
target_compile_definitions(kinematic_bench PRIVATE GRASPD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(kinematic_bench PRIVATE nlohmann_json::nlohmann_json)
