# The colour stage's tests (issue 8). camera_image_test.cpp writes a Bayer DNG with libtiff.
file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
find_package(nlohmann_json REQUIRED)
pkg_check_modules(VITRINE_COLOUR_TEST_TIFF REQUIRED IMPORTED_TARGET libtiff-4)
vitrine_add_test_binary(colour_tests SOURCES ${SOURCES}
  LIBS PkgConfig::VITRINE_COLOUR_TEST_TIFF nlohmann_json::nlohmann_json OpenImageIO::OpenImageIO vitrine_pipeline vitrine_importer)
