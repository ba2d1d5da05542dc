# Checks on the repository itself: formatting and the README's promises.
add_test(NAME repo.clang_format COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-format.sh)
add_test(NAME repo.readme_commands
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/readme_commands_test.py
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(repo.clang_format repo.readme_commands PROPERTIES LABELS "repo")

# The runtime image's package list covers every library the shipped binaries load.
if(TARGET graspd AND TARGET graspctl AND TARGET graspd_all_plugins)
  add_test(NAME repo.runtime_packages
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/runtime_packages_test.sh ${PROJECT_SOURCE_DIR}
                   $<TARGET_FILE:graspd> $<TARGET_FILE:graspctl>
                   $<TARGET_FILE:graspd_style_three_point> $<TARGET_FILE:graspd_style_base_plane>
                   $<TARGET_FILE:graspd_style_parallel>
                   $<TARGET_FILE:graspd_controller_cga_servo>)
  set_tests_properties(repo.runtime_packages PROPERTIES LABELS "repo")
endif()
