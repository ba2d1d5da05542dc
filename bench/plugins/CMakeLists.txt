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

# The visual servo per frame (issue 7): a control step through the registry beside the hand's
# kinematics and Jacobians, a stereo estimate plus control beside rendering the pair, and one
# simulated closed-loop frame.
graspd_benchmark(servo_bench
  SOURCES servo_bench.cpp
  DEPS graspd_service graspd_vision graspd_plugin graspd_sim graspd_geometry graspd_hand)
target_compile_definitions(servo_bench PRIVATE GRASPD_PLUGIN_DIR="${CMAKE_BINARY_DIR}/plugins")
if(TARGET graspd_all_plugins)
  add_dependencies(servo_bench graspd_all_plugins)
endif()
