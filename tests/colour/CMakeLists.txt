file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
vitrine_add_test_binary(colour_tests SOURCES ${SOURCES} LIBS vitrine_pipeline vitrine_importer)
add_dependencies(colour_tests vitrine) # the CLI tests run the built executable
