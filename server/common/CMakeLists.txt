# common: checks and conventions shared by every part; no third-party dependencies.
add_library(graspd_common INTERFACE)
target_include_directories(graspd_common INTERFACE ${PROJECT_SOURCE_DIR})
