# graspd.style.three_point: grasp style one (paper sec. 7.1).
graspd_plugin_module(graspd_style_three_point
  SOURCES three_point_style.cpp three_point_search.cpp
  DEPS graspd_style_support)
