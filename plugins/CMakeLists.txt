# Plugins: one folder per shared library (grasp styles, controllers). common/ is the static
# library the grasp styles share. A plugin folder is added once it has a CMakeLists.txt, and
# every plugin module it defines joins graspd_all_plugins (see graspd_plugin_module()).
add_subdirectory(common)
foreach(plugin three_point base_plane parallel servo)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${plugin}/CMakeLists.txt")
    add_subdirectory(${plugin})
  endif()
endforeach()
