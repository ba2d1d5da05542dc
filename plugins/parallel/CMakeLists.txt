# graspd.style.parallel: grasp style three (paper sec. 7.3).
graspd_plugin_module(graspd_style_parallel
  SOURCES parallel_style.cpp parallel_search.cpp
  DEPS graspd_style_support)
