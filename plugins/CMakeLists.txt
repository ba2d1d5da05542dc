# Plugins: one folder per shared library (grasp styles, controllers). common/ is the static
# library the grasp styles share.
add_subdirectory(common)
add_subdirectory(three_point)
add_subdirectory(base_plane)
add_subdirectory(parallel)

add_custom_target(graspd_all_plugins
  DEPENDS graspd_style_three_point graspd_style_base_plane graspd_style_parallel)
