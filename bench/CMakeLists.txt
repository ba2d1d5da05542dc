# Google Benchmark suites. Every suite times a baseline in the same run, so figures are
# reported as ratios that survive a noisy machine.
foreach(part cga hand geometry metrics plugins sim kinematic vision service client)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt")
    add_subdirectory(${part})
  endif()
endforeach()
