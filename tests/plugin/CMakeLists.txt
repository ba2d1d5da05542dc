# Registry tests load real shared libraries: good plugins into plugins_good/, plugins that must
# be refused into plugins_bad/.
set(_good "${CMAKE_CURRENT_BINARY_DIR}/plugins_good")
set(_bad "${CMAKE_CURRENT_BINARY_DIR}/plugins_bad")

graspd_plugin_module(test_good_style SOURCES test_plugins/good_style.cpp OUTPUT_DIRECTORY ${_good})
graspd_plugin_module(test_good_controller SOURCES test_plugins/good_controller.cpp
                     OUTPUT_DIRECTORY ${_good})
# Not in plugins_good (the registry test counts those): tests/integration/servo_test.cpp puts it
# beside the build's plugins in a directory of its own.
graspd_plugin_module(test_failing_controller SOURCES test_plugins/failing_controller.cpp
                     OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/plugins_servo")
graspd_plugin_module(test_throws_in_plan SOURCES test_plugins/throwing_style.cpp
                     OUTPUT_DIRECTORY ${_good})
target_compile_definitions(test_throws_in_plan PRIVATE PLUGIN_NAME="graspd.test.throws_in_plan")
graspd_plugin_module(test_throws_in_create SOURCES test_plugins/throwing_style.cpp
                     OUTPUT_DIRECTORY ${_good})
target_compile_definitions(test_throws_in_create PRIVATE THROW_IN_CREATE
                           PLUGIN_NAME="graspd.test.throws_in_create")

set(_malformed
    "wrong_abi:WRONG_ABI" "wrong_size:WRONG_SIZE" "wrong_fingerprint:WRONG_FINGERPRINT"
    "bad_name:BAD_NAME" "bad_option_default:BAD_OPTION_DEFAULT" "no_factory:NO_FACTORY"
    "duplicate_a:DUPLICATE" "duplicate_b:DUPLICATE")
set(_bad_targets)
foreach(entry ${_malformed})
  string(REPLACE ":" ";" parts "${entry}")
  list(GET parts 0 short)
  list(GET parts 1 flag)
  set(target test_bad_${short})
  graspd_plugin_module(${target} SOURCES test_plugins/malformed.cpp OUTPUT_DIRECTORY ${_bad})
  if(flag STREQUAL "BAD_NAME")
    target_compile_definitions(${target} PRIVATE ${flag} PLUGIN_NAME="Not A Dotted Name")
  elseif(flag STREQUAL "DUPLICATE")
    target_compile_definitions(${target} PRIVATE PLUGIN_NAME="graspd.test.duplicate")
  else()
    target_compile_definitions(${target} PRIVATE ${flag} PLUGIN_NAME="graspd.test.${short}")
  endif()
  list(APPEND _bad_targets ${target})
endforeach()
graspd_plugin_module(test_bad_no_entry_point SOURCES test_plugins/no_entry_point.cpp
                     OUTPUT_DIRECTORY ${_bad})
# A file that merely ends in .so.
file(WRITE "${_bad}/not_elf.so" "this is not a shared library\n")

graspd_test(plugin_registry_test SOURCES registry_test.cpp DEPS graspd_plugin)
target_compile_definitions(plugin_registry_test PRIVATE GOOD_PLUGIN_DIR="${_good}"
                           BAD_PLUGIN_DIR="${_bad}")
add_dependencies(plugin_registry_test test_good_style test_good_controller test_throws_in_plan
                 test_throws_in_create test_bad_no_entry_point ${_bad_targets})
graspd_test(plugin_options_test SOURCES options_test.cpp DEPS graspd_plugin)
