# plugin: the SDK headers plugins build against (sdk/), typed options, and the dlopen registry.
graspd_library(graspd_plugin
  SOURCES registry.cpp options.cpp
  PUBLIC_DEPS graspd_cga graspd_common absl::status absl::statusor
  PRIVATE_DEPS ${CMAKE_DL_LIBS})

# graspd_plugin_module(NAME SOURCES ... [DEPS ...] [OUTPUT_DIRECTORY dir])
# A plugin .so. By default it lands in ${CMAKE_BINARY_DIR}/plugins, the directory a locally
# built graspd loads from, joins graspd_all_plugins (which building graspd builds too) and is
# installed with the runtime component; test plugins name their own directory and stay out.
add_custom_target(graspd_all_plugins)
function(graspd_plugin_module name)
  cmake_parse_arguments(ARG "" "OUTPUT_DIRECTORY" "SOURCES;DEPS" ${ARGN})
  add_library(${name} MODULE ${ARG_SOURCES})
  if(NOT ARG_OUTPUT_DIRECTORY)
    set(ARG_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/plugins")
    add_dependencies(graspd_all_plugins ${name})
    # Shipped plugins install where an installed graspd finds them by default
    # (<prefix>/bin/graspd -> <prefix>/lib/graspd/plugins, see DefaultPluginDir).
    install(TARGETS ${name} LIBRARY DESTINATION lib/graspd/plugins COMPONENT runtime)
  endif()
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} graspd_plugin_sdk graspd_warnings
                        graspd_sanitizers)
  set_target_properties(${name} PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY
                        "${ARG_OUTPUT_DIRECTORY}" CXX_VISIBILITY_PRESET hidden
                        VISIBILITY_INLINES_HIDDEN ON)
  # A plugin must resolve every symbol at link time; RTLD_NOW would refuse it later anyway.
  target_link_options(${name} PRIVATE -Wl,--no-undefined)
endfunction()

# What a plugin links: the SDK headers and the option types (the registry stays in graspd).
add_library(graspd_plugin_sdk INTERFACE)
target_include_directories(graspd_plugin_sdk INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(graspd_plugin_sdk INTERFACE graspd_cga absl::status absl::statusor)
