file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
vitrine_add_test_binary(app_tests SOURCES ${SOURCES} LIBS vitrine_importer)
target_compile_definitions(app_tests PRIVATE VITRINE_PROJECT_VERSION="${PROJECT_VERSION}") # help_version_cli_test.cpp
