# frame_bench: frame time of the renderer at 1920x1080 (lavapipe in CI) for a 100k-triangle model with
# diffuse, normal, height and gloss maps, by pass (GPU timestamps), against the same scene unlit.
add_executable(frame_bench frame_bench.cpp)
target_link_libraries(frame_bench PRIVATE vitrine_renderer vitrine_importer)
