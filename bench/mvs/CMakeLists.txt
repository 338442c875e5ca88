# PatchMatch stereo benchmark (issue 14): Vitrine's CPU multi-view PatchMatch against OpenCV's
# StereoSGBM on a rectified pair of the same rendered scene, in the same process. The scene renderer is
# the tests' (tests/mvs/mvs_scene.cpp), so bench and tests measure the same kind of input.
find_package(OpenCV REQUIRED COMPONENTS core calib3d)
add_executable(mvs_bench mvs_bench.cpp ${PROJECT_SOURCE_DIR}/tests/mvs/mvs_scene.cpp)
target_include_directories(mvs_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/mvs ${OpenCV_INCLUDE_DIRS})
target_link_libraries(mvs_bench PRIVATE vitrine_pipeline vitrine_importer ${OpenCV_LIBS})
vitrine_warnings(mvs_bench)
