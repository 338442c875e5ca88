# quad_tests: quad-dominant remeshing (pipeline/quad), the OBJ writer, and `vitrine derive --method quad`.
file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
vitrine_add_test_binary(quad_tests SOURCES ${SOURCES} LIBS vitrine_pipeline vitrine_importer)
target_include_directories(quad_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../derive) # derive_fixtures.h
