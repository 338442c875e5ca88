# Decimation benchmark (issue 6): vitrine's quadric decimator against meshoptimizer's meshopt_simplify
# (Debian 0.18) on the same ~1.1M-triangle input, to the same triangle count: time and deviation.
find_package(meshoptimizer REQUIRED)
add_executable(decimate_bench decimate_bench.cpp)
target_link_libraries(decimate_bench PRIVATE vitrine_pipeline vitrine_importer meshoptimizer::meshoptimizer)
target_compile_definitions(decimate_bench PRIVATE VITRINE_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
vitrine_warnings(decimate_bench)
