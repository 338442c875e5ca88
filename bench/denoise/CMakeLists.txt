# Denoise benchmark (issue 9): CBM3D against OpenCV's fastNlMeansDenoisingColored in the same process.
find_package(OpenCV REQUIRED COMPONENTS core imgproc photo)
add_executable(denoise_bench denoise_bench.cpp)
target_link_libraries(denoise_bench PRIVATE vitrine_pipeline vitrine_importer ${OpenCV_LIBS})
target_include_directories(denoise_bench PRIVATE ${OpenCV_INCLUDE_DIRS})
vitrine_warnings(denoise_bench)
