# cga: the conformal geometric algebra G(4,1), general multivectors and typed entities.
graspd_library(graspd_cga
  SOURCES multivector.cpp detail/product_kernel.cpp motor.cpp entities.cpp
  PUBLIC_DEPS Eigen3::Eigen graspd_common)
