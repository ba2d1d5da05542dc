graspd_executable(graspd_cga_tour SOURCES cga_tour.cpp DEPS graspd_cga)
