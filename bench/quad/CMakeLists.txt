# Quad remeshing benchmark (issue 6): vitrine's Instant-Meshes-style remesher on the same ~1.1M-triangle
# input as bench/decimate, to 21k faces: time, deviation, quad fraction, beside Instant Meshes' published
# figures (no Instant Meshes package in Debian, so no peer runs in this process).
add_executable(quad_bench quad_bench.cpp)
target_link_libraries(quad_bench PRIVATE vitrine_pipeline vitrine_importer)
target_compile_definitions(quad_bench PRIVATE VITRINE_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
vitrine_warnings(quad_bench)
