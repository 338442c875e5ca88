# bake_tests: the map baker (pipeline/bake): heights, normals, diffuse, gloss, occlusion, mips, padding, errors.
file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
vitrine_add_test_binary(bake_tests SOURCES ${SOURCES} LIBS vitrine_pipeline vitrine_importer)
