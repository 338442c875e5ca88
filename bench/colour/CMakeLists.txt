# Colour stage benchmark (issue 8): leave-one-out ΔE00 of every method on synthetic cameras, and the
# correction's speed at 24 MP against OpenCV's cv::transform (the same 3x3 in the same process).
find_package(OpenCV REQUIRED COMPONENTS core)
add_executable(colour_bench colour_bench.cpp ${PROJECT_SOURCE_DIR}/tests/colour/synthetic_chart.cpp)
target_include_directories(colour_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/colour ${OpenCV_INCLUDE_DIRS})
target_link_libraries(colour_bench PRIVATE vitrine_pipeline vitrine_importer ${OpenCV_LIBS} TBB::tbb)
vitrine_warnings(colour_bench)
