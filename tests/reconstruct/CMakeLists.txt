# tests/reconstruct: the photogrammetry front end (pipeline/reconstruct: the COLMAP driver, workspace files,
# structure from motion, fusion). The photo-set generator is a library of its own, vitrine_photoset, so
# that the MVS and texturing tests can render the same kind of sets with known cameras and true depth.
# OpenCV's aruco draws the markers the sets can carry on their turntable (and the detector test reads them).
find_package(embree 3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs aruco)
add_library(vitrine_photoset STATIC photo_set.cpp truth_maps.cpp surface_samples.cpp)
target_include_directories(vitrine_photoset PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${OpenCV_INCLUDE_DIRS})
target_link_libraries(vitrine_photoset PUBLIC vitrine_pipeline vitrine_renderer vitrine_importer ${OpenCV_LIBS} PRIVATE embree TBB::tbb OpenImageIO::OpenImageIO)
vitrine_warnings(vitrine_photoset)

file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
vitrine_add_test_binary(reconstruct_tests SOURCES ${SOURCES} LIBS vitrine_photoset vitrine_pipeline Eigen3::Eigen OpenImageIO::OpenImageIO)
vitrine_heavy_tests(ReconstructSfm.TurntableSetRegistersAndRecoversTheTrueCameras ReconstructDense.patchMatchMapsFuseIntoTheTrueSurface)
