# What the grasp-style plugins share: hand placement (sec. 8), the collision checks (the point
# probe, and the exact FCL approach check of server/kinematic), metrics and ranking. A static
# library linked into each plugin (position-independent code, see the top-level CMakeLists.txt).
graspd_library(graspd_style_support
  SOURCES hand_placement.cpp hand_collision.cpp grasp_metrics.cpp normal_hash.cpp
          style_support.cpp
  PUBLIC_DEPS graspd_geometry graspd_hand graspd_metrics graspd_plugin_sdk graspd_common
              graspd_kinematic)
