# Helpers that give every graspd target the same flags, so a part's CMakeLists.txt only says
# what it is made of and what it depends on.

# Warnings for graspd's own code only (third-party headers come in as SYSTEM includes).
add_library(graspd_warnings INTERFACE)
target_compile_options(graspd_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual
                       -Wnull-dereference -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
# GCC 12 reports false positives at -O3 inside Eigen's fixed-size vectors (maybe-uninitialized)
# and inside libstdc++'s std::string (restrict, GCC bug 105329); neither is in our code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(graspd_warnings INTERFACE -Wno-maybe-uninitialized -Wno-restrict)
endif()
if(GRASPD_WERROR)
  target_compile_options(graspd_warnings INTERFACE -Werror)
endif()

add_library(graspd_sanitizers INTERFACE)
if(GRASPD_SANITIZERS)
  list(JOIN GRASPD_SANITIZERS "," _graspd_san)
  target_compile_options(graspd_sanitizers INTERFACE -fsanitize=${_graspd_san}
                         -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(graspd_sanitizers INTERFACE -fsanitize=${_graspd_san})
endif()

if(GRASPD_MARCH)
  target_compile_options(graspd_warnings INTERFACE -march=${GRASPD_MARCH})
endif()

# The CPU check linked into every executable: compiled for baseline x86-64 so that it can run,
# and say what is missing, on any x86-64 processor.
add_library(graspd_cpu_guard OBJECT ${PROJECT_SOURCE_DIR}/server/common/cpu_guard.cpp)
target_compile_options(graspd_cpu_guard PRIVATE -march=x86-64)
if(GRASPD_MARCH MATCHES "^x86-64-v[34]$|^native$")
  target_compile_definitions(graspd_cpu_guard PRIVATE GRASPD_REQUIRE_AVX2_FMA)
endif()

# graspd_library(NAME SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# A static library whose headers are included as "server/<part>/<file>.h" from the repo root.
function(graspd_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS}
                        graspd_warnings graspd_sanitizers)
endfunction()

# graspd_executable(NAME SOURCES ... [DEPS ...])
function(graspd_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES} $<TARGET_OBJECTS:graspd_cpu_guard>)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} graspd_warnings graspd_sanitizers)
endfunction()

# graspd_test(NAME SOURCES ... [DEPS ...] [LABELS ...])
# A GoogleTest executable registered test-by-test with CTest. Every test gets the label of its
# part (the folder under tests/) plus any extra LABELS (e.g. oracle).
function(graspd_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES} $<TARGET_OBJECTS:graspd_cpu_guard>)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main
                        nlohmann_json::nlohmann_json graspd_warnings graspd_sanitizers)
  target_compile_definitions(${name} PRIVATE GRASPD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  get_filename_component(_part "${CMAKE_CURRENT_SOURCE_DIR}" NAME)
  gtest_discover_tests(${name}
    PROPERTIES ENVIRONMENT "GRASPD_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    DISCOVERY_TIMEOUT 60)
  # gtest_discover_tests flattens a list-valued property, so the labels are set by a script that
  # CTest runs after the discovered tests are defined (${name}_TESTS lists them).
  set(_label_script "${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake")
  file(WRITE "${_label_script}"
       "if(${name}_TESTS)\n  set_tests_properties(\${${name}_TESTS} PROPERTIES LABELS \"${_part};${ARG_LABELS}\")\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${_label_script}")
endfunction()

# graspd_benchmark(NAME SOURCES ... [DEPS ...])
# A Google Benchmark executable; CTest runs it once in a very short smoke mode (label
# bench_smoke) so benchmarks cannot rot, but never judges its timings.
function(graspd_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES} $<TARGET_OBJECTS:graspd_cpu_guard>)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark graspd_warnings
                        graspd_sanitizers)
  if(GRASPD_BUILD_TESTS)
    add_test(NAME ${name}.smoke COMMAND ${name} --benchmark_min_time=0.001)
    set_tests_properties(${name}.smoke PROPERTIES LABELS "bench_smoke")
  endif()
endfunction()
