# Benchmarks of the grasp-style plugins: planning time per style on a cylinder, a sphere and
# the YCB mustard bottle (65k triangles), loaded through the registry as graspd loads them,
# beside a floor measured in the same run (sampling the surface and one distance query per
# sample: what any search over the surface costs at least).
graspd_benchmark(plugins_bench
  SOURCES styles_bench.cpp
  DEPS graspd_plugin graspd_geometry graspd_hand)
target_compile_definitions(plugins_bench PRIVATE GRASPD_PLUGIN_DIR="${CMAKE_BINARY_DIR}/plugins"
                           GRASPD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(TARGET graspd_all_plugins)
  add_dependencies(plugins_bench graspd_all_plugins)
endif()
