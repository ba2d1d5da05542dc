# kinematic: the hand as FCL shapes, collision and clearance queries, and kinematic closure of
# the fingers (GraspIt's AutoGrasp) - between a planned grasp and a physics trial. No Bullet.
# FCL comes from pkg-config (Debian's libfcl-dev 0.7 has no CMake package); its .pc file puts
# -std=c++11 in its cflags, so only the include directories and libraries are taken.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FCL REQUIRED fcl)

graspd_library(graspd_kinematic
  SOURCES
    closure.cpp
    collision_object.cpp
    hand_clearance.cpp
    hand_links.cpp
    kinematic_hand.cpp
    detail/fcl_bridge.cpp
  PUBLIC_DEPS graspd_hand graspd_geometry graspd_metrics graspd_common Eigen3::Eigen
  PRIVATE_DEPS ${FCL_LINK_LIBRARIES})
target_include_directories(graspd_kinematic SYSTEM PRIVATE ${FCL_INCLUDE_DIRS})
# libfcl is built for baseline x86-64, where Eigen aligns 32-byte types to 16 bytes: the one file
# that includes FCL uses the same layout (detail/fcl_bridge.h explains the boundary).
set_source_files_properties(detail/fcl_bridge.cpp PROPERTIES COMPILE_DEFINITIONS
                            EIGEN_MAX_ALIGN_BYTES=16)
