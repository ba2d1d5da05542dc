# Tests of server/sim. The campaign and Table 1 tests read the YCB meshes of ../shared/datasets
# and the style plugins of the build; the campaign over every style is labelled `long` (a few
# minutes on two cores) so that a quick run can leave it out: ctest -LE long.
# The narrow-phase tests read Bullet directly (server/sim/detail), as graspd_sim does privately.
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
graspd_test(sim_box_cylinder_collision_test SOURCES box_cylinder_collision_test.cpp
            DEPS graspd_sim PkgConfig::BULLET)
graspd_test(sim_cylinder_cylinder_collision_test SOURCES cylinder_cylinder_collision_test.cpp
            DEPS graspd_sim PkgConfig::BULLET)
graspd_test(sim_contact_materials_test SOURCES contact_materials_test.cpp
            DEPS graspd_sim PkgConfig::BULLET)
graspd_test(sim_spread_mirror_test SOURCES spread_mirror_test.cpp DEPS graspd_sim PkgConfig::BULLET)
graspd_test(sim_articulation_test SOURCES hand_articulation_test.cpp DEPS graspd_sim)
graspd_test(sim_object_test SOURCES sim_object_test.cpp DEPS graspd_sim LABELS dataset)
graspd_test(sim_campaign_test SOURCES campaign_test.cpp DEPS graspd_sim graspd_plugin
            LABELS dataset long)
target_compile_definitions(sim_campaign_test PRIVATE GRASPD_PLUGIN_DIR="${CMAKE_BINARY_DIR}/plugins")
add_dependencies(sim_campaign_test graspd_all_plugins)
graspd_test(sim_table1_trial_test SOURCES table1_trial_test.cpp DEPS graspd_sim graspd_plugin)
target_compile_definitions(sim_table1_trial_test
                           PRIVATE GRASPD_PLUGIN_DIR="${CMAKE_BINARY_DIR}/plugins")
add_dependencies(sim_table1_trial_test graspd_all_plugins)
graspd_test(sim_trial_physics_test SOURCES trial_physics_test.cpp DEPS graspd_sim)
graspd_test(sim_trial_robustness_test SOURCES trial_robustness_test.cpp DEPS graspd_sim)
graspd_test(sim_trial_protocol_test SOURCES trial_protocol_test.cpp DEPS graspd_sim)
