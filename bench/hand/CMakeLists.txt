# The D-H baseline lives with the tests (tests/hand/dh_reference.h), header-only.
graspd_benchmark(hand_bench SOURCES hand_bench.cpp DEPS graspd_hand)
