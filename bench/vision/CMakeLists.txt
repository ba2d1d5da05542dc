# Benchmarks of server/vision: a tracked stereo frame per object vs whole-frame segmentation in
# the same run, and the coarse start. The mustard bottle comes from ../shared/datasets.
graspd_benchmark(vision_bench SOURCES vision_bench.cpp DEPS graspd_vision)
target_compile_definitions(vision_bench PRIVATE GRASPD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
