# graspd.style.base_plane: grasp style two (paper sec. 7.2).
graspd_plugin_module(graspd_style_base_plane
  SOURCES base_plane_style.cpp palm_placement.cpp finger_closing.cpp
  DEPS graspd_style_support)
