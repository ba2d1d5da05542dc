# cga: the conformal geometric algebra G(4,1), general multivectors and typed entities.
graspd_library(graspd_cga
  SOURCES multivector.cpp detail/product_kernel.cpp motor.cpp entities.cpp
  PUBLIC_DEPS Eigen3::Eigen graspd_common)
# The product kernel carries its own AVX2+FMA copy and a portable copy chosen at run time, so
# it is compiled for baseline x86-64 whatever GRASPD_MARCH says: the portable copy must stay
# portable (the flag here comes after the target's -march and wins).
set_source_files_properties(detail/product_kernel.cpp PROPERTIES COMPILE_OPTIONS -march=x86-64)
