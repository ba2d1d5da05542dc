# vision: cameras and stereo rig, segmentation, model-based pose estimation and tracking
# (paper sec. 6), synthetic rendering, recorded streams. The only part of graspd that includes
# OpenCV and Ceres: both are linked PRIVATE and no public header includes them (images are
# plain structs, poses Eigen).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(Ceres REQUIRED)

graspd_library(graspd_vision
  SOURCES
    image.cpp
    object_description.cpp
    pose_error.cpp
    pose_estimator.cpp
    segmentation.cpp
    stereo_calibration.cpp
    stereo_stream.cpp
    synthetic_renderer.cpp
    detail/contour.cpp
    detail/contour_fit.cpp
    detail/contour_views.cpp
    detail/outline_coverage.cpp
    detail/yaml_fields.cpp
    detail/rasterizer.cpp
  PUBLIC_DEPS graspd_geometry graspd_hand Eigen3::Eigen absl::status absl::statusor graspd_common
  PRIVATE_DEPS ${OpenCV_LIBS} Ceres::ceres nlohmann_json::nlohmann_json)
target_include_directories(graspd_vision SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
