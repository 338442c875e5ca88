file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
vitrine_add_test_binary(mvs_tests SOURCES ${SOURCES} LIBS vitrine_pipeline vitrine_importer)
target_include_directories(mvs_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
