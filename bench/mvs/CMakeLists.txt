# PatchMatch stereo benchmark (issue 14): Vitrine's CPU multi-view PatchMatch against OpenCV's
# StereoSGBM on a rectified pair of the same rendered scene, in the same process. The scene renderer is
# the tests' (tests/mvs/mvs_scene.cpp), so bench and tests measure the same kind of input.
find_package(OpenCV REQUIRED COMPONENTS core calib3d)
add_executable(mvs_bench mvs_bench.cpp ${PROJECT_SOURCE_DIR}/tests/mvs/mvs_scene.cpp)
target_include_directories(mvs_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/mvs ${OpenCV_INCLUDE_DIRS})
target_link_libraries(mvs_bench PRIVATE vitrine_pipeline vitrine_importer ${OpenCV_LIBS})
vitrine_warnings(mvs_bench)

# Coverage diagnostic (docs/mvs.md, "Coverage"): per-view depth-map coverage before and after each filter
# and fused-point completeness, on a rendered turntable set with true cameras (the tests' photo-set library).
if(TARGET vitrine_photoset)
  add_executable(coverage_bench coverage_bench.cpp)
  target_link_libraries(coverage_bench PRIVATE vitrine_photoset vitrine_pipeline Eigen3::Eigen)
  vitrine_warnings(coverage_bench)
endif()
