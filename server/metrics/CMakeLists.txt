# metrics: analytic grasp quality from contacts (wrench spaces, Ferrari-Canny epsilon, force
# closure, GWS volume, grasp-matrix measures, the paper's equilibrium residuals).
# Eigen is public (it is in the headers); qhull_r is private (only convex_hull.cpp sees it).
find_package(PkgConfig REQUIRED)
pkg_check_modules(QHULL_R REQUIRED IMPORTED_TARGET qhull_r)

graspd_library(graspd_metrics
  SOURCES contact.cpp torque_reference.cpp friction_cone.cpp wrench_space.cpp convex_hull.cpp
          epsilon.cpp gws_volume.cpp grasp_matrix.cpp equilibrium_residuals.cpp
          grasp_quality.cpp detail/facet_enumeration.cpp detail/validation.cpp
  PUBLIC_DEPS Eigen3::Eigen graspd_common
  PRIVATE_DEPS PkgConfig::QHULL_R)
