# Projective texturing from the photos (pipeline/texture), on rendered photo sets with known cameras
# (tests/reconstruct's vitrine_photoset).
file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
vitrine_add_test_binary(texture_tests SOURCES ${SOURCES} LIBS vitrine_photoset vitrine_pipeline vitrine_importer)
vitrine_heavy_tests(Shading.theCaptureLightingIsDividedOut)
