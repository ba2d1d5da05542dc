# The geometry benchmarks read the YCB meshes through tests/support/oracle.h, which needs the
# source directory; the assimp baseline needs assimp itself.
find_package(assimp CONFIG REQUIRED)
graspd_benchmark(geometry_bench SOURCES geometry_bench.cpp DEPS graspd_geometry assimp::assimp)
target_compile_definitions(geometry_bench PRIVATE GRASPD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(geometry_bench PRIVATE nlohmann_json::nlohmann_json)
