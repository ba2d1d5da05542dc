graspd_benchmark(cga_bench SOURCES cga_bench.cpp DEPS graspd_cga)
