file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
vitrine_add_test_binary(viewer_tests SOURCES ${SOURCES} LIBS vitrine_renderer vitrine_importer)
