# Tests of server/vision. The pose-estimator and stream tests read the YCB mustard bottle of
# ../shared/datasets (tests/support/oracle.h).
graspd_test(vision_image_test SOURCES image_test.cpp DEPS graspd_vision)
graspd_test(vision_stereo_calibration_test SOURCES stereo_calibration_test.cpp DEPS graspd_vision)
graspd_test(vision_segmentation_test SOURCES segmentation_test.cpp DEPS graspd_vision)
graspd_test(vision_synthetic_renderer_test SOURCES synthetic_renderer_test.cpp DEPS graspd_vision)
graspd_test(vision_stereo_stream_test SOURCES stereo_stream_test.cpp DEPS graspd_vision
            LABELS dataset)
graspd_test(vision_pose_estimator_test SOURCES pose_estimator_test.cpp DEPS graspd_vision
            LABELS dataset)
graspd_test(vision_outline_coverage_test SOURCES outline_coverage_test.cpp DEPS graspd_vision
            LABELS dataset)
graspd_test(vision_contour_test SOURCES contour_test.cpp DEPS graspd_vision LABELS dataset)
graspd_test(vision_contour_views_test SOURCES contour_views_test.cpp DEPS graspd_vision
            LABELS dataset)
