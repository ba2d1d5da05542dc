# Benchmarks of server/sim: lift trials per second per core and the cost of a physics step, on a
# primitive cylinder and on the YCB mustard bottle, at 240 Hz and 1 kHz, with the success rate
# beside each (sim_bench); and the study behind the solver defaults (sim_settings_study).
graspd_executable(sim_settings_study SOURCES settings_study.cpp DEPS graspd_sim)
graspd_benchmark(sim_bench SOURCES sim_bench.cpp DEPS graspd_sim)
# The mustard bottle comes from ../shared/datasets (tests/support/oracle.h).
target_compile_definitions(sim_bench PRIVATE GRASPD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
