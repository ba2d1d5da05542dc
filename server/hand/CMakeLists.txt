# hand: the Barrett BH8 hand model (paper sec. 5 and 8) on top of the CGA core.
# The data file is compiled into the library so that a model needs no file at run time.
set(_hand_data "${CMAKE_CURRENT_SOURCE_DIR}/data/barrett_bh8.json")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${_hand_data}")
file(READ "${_hand_data}" GRASPD_HAND_DATA_JSON)
configure_file(detail/builtin_data.cpp.in "${CMAKE_CURRENT_BINARY_DIR}/builtin_data.cpp" @ONLY)

graspd_library(graspd_hand
  SOURCES barrett_hand_model.cpp hand_state.cpp drivetrain.cpp kinematics.cpp target_pose.cpp
          alignment.cpp hand_links.cpp
          "${CMAKE_CURRENT_BINARY_DIR}/builtin_data.cpp"
  PUBLIC_DEPS graspd_cga
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
