# The parts of graspd, bottom of the stack first. A part is added once its folder has a
# CMakeLists.txt, so the tree builds at every stage of its growth.
foreach(part common cga hand geometry metrics sim kinematic vision plugin service)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt")
    add_subdirectory(${part})
  endif()
endforeach()
if(TARGET graspd_service)
  graspd_executable(graspd SOURCES main.cpp DEPS graspd_service)
  # `cmake --install ... --component runtime` (docker/Dockerfile): graspd beside graspctl; the
  # plugins go to lib/graspd/plugins (server/plugin/CMakeLists.txt), where graspd looks first.
  install(TARGETS graspd RUNTIME DESTINATION bin COMPONENT runtime)
  # Plugins are loaded at run time; building graspd builds them too.
  if(TARGET graspd_all_plugins)
    add_dependencies(graspd graspd_all_plugins)
  endif()
endif()
