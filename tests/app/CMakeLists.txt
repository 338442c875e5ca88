file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
vitrine_add_test_binary(app_tests SOURCES ${SOURCES} LIBS vitrine_importer)
# help_version_cli_test.cpp and install_test.cpp (which runs cmake --install on this build folder)
target_compile_definitions(app_tests PRIVATE VITRINE_PROJECT_VERSION="${PROJECT_VERSION}" VITRINE_CMAKE_COMMAND="${CMAKE_COMMAND}"
                                             VITRINE_BUILD_DIR="${CMAKE_BINARY_DIR}")
