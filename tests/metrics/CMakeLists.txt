# Tests of server/metrics. The references (reference.h) call qhull directly, the textbook way,
# so they link qhull_r themselves.
find_package(PkgConfig REQUIRED)
pkg_check_modules(QHULL_R REQUIRED IMPORTED_TARGET qhull_r)

graspd_test(metrics_test
  SOURCES contact_test.cpp friction_cone_test.cpp epsilon_test.cpp force_closure_test.cpp
          gws_volume_test.cpp grasp_matrix_test.cpp equilibrium_residuals_test.cpp
          grasp_quality_test.cpp allocation_test.cpp inscribed_ball_test.cpp reference_qhull.cpp
  DEPS graspd_metrics PkgConfig::QHULL_R)
