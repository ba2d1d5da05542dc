# Tests mirror server/ and plugins/: tests/<part>/<file>_test.cpp.
foreach(part common cga hand geometry metrics sim kinematic vision plugin service plugins client report integration
        repo)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt")
    add_subdirectory(${part})
  endif()
endforeach()
