# Tests of the grasp-style plugins in plugins/: they load the real .so files from the build's
# plugin directory through the registry, as graspd does.
graspd_test(plugins_styles_test
  SOURCES closed_form_test.cpp all_objects_test.cpp contract_test.cpp
  DEPS graspd_plugin graspd_geometry graspd_hand)
target_compile_definitions(plugins_styles_test PRIVATE
                           GRASPD_PLUGIN_DIR="${CMAKE_BINARY_DIR}/plugins")
add_dependencies(plugins_styles_test graspd_all_plugins)

# The shared library and the styles' searches, linked directly.
graspd_test(plugins_support_test
  SOURCES hand_placement_test.cpp normal_hash_test.cpp hand_collision_test.cpp
          three_point_search_test.cpp finger_closing_test.cpp
          ${PROJECT_SOURCE_DIR}/plugins/three_point/three_point_search.cpp
          ${PROJECT_SOURCE_DIR}/plugins/base_plane/finger_closing.cpp
  DEPS graspd_style_support)

# The servo controller (graspd.controller.cga_servo): its law linked directly, the plugin loaded
# through the registry, and the closed loop in the Bullet world (server/sim/servo_world.h).
graspd_test(plugins_servo_test
  SOURCES servo_law_test.cpp servo_plugin_test.cpp
          ${PROJECT_SOURCE_DIR}/plugins/servo/servo_law.cpp
  DEPS graspd_plugin graspd_hand)
target_compile_definitions(plugins_servo_test PRIVATE
                           GRASPD_PLUGIN_DIR="${CMAKE_BINARY_DIR}/plugins")
add_dependencies(plugins_servo_test graspd_all_plugins)
graspd_test(plugins_servo_loop_test
  SOURCES servo_closed_loop_test.cpp
  DEPS graspd_service graspd_plugin graspd_sim graspd_geometry graspd_hand)
target_compile_definitions(plugins_servo_loop_test PRIVATE
                           GRASPD_PLUGIN_DIR="${CMAKE_BINARY_DIR}/plugins")
add_dependencies(plugins_servo_loop_test graspd_all_plugins)
