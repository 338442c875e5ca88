# derive_tests: deviation measurement, quadric decimation and the derive/compare commands (pipeline/derive).
file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
vitrine_add_test_binary(derive_tests SOURCES ${SOURCES} LIBS vitrine_pipeline vitrine_importer)
