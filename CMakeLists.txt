# graspd: a grasp-evaluation server for the Barrett BH8 hand.
# Each part under server/ is its own library target; link PRIVATE where possible so that
# the CMake dependency graph is the architecture of ../DESIGN (cga <- hand <- ...).
cmake_minimum_required(VERSION 3.25)
project(graspd VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)  # plugins link our static libraries

option(GRASPD_BUILD_TESTS "Build the GoogleTest suites" ON)
option(GRASPD_BUILD_BENCH "Build the Google Benchmark suites" ON)
option(GRASPD_WERROR "Treat warnings in graspd's own code as errors" ON)
set(GRASPD_SANITIZERS "" CACHE STRING "Semicolon list of -fsanitize= values, e.g. address;undefined")
# Target ISA. x86-64-v3 (AVX2 + FMA) is where the CGA kernels meet their speed targets; every
# executable checks the CPU at start (server/common/cpu_guard.cpp). Empty = compiler default.
set(GRASPD_MARCH "x86-64-v3" CACHE STRING "-march= for graspd's own code (empty: compiler default)")

find_program(GRASPD_CCACHE ccache)
if(GRASPD_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${GRASPD_CCACHE}")
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GraspdTargets)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(absl REQUIRED)
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)

if(GRASPD_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(GRASPD_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

add_subdirectory(proto)
add_subdirectory(server)
add_subdirectory(plugins)
add_subdirectory(client)
add_subdirectory(examples)
if(GRASPD_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(GRASPD_BUILD_BENCH)
  add_subdirectory(bench)
endif()
