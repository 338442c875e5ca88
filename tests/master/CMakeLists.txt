# master_tests: readers/writers of scan formats and the master stage (pipeline/master).
file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
vitrine_add_test_binary(master_tests SOURCES ${SOURCES} LIBS vitrine_pipeline vitrine_importer)
# The test paths (source, shared data, output, `vitrine`) come from tests/support.
target_compile_definitions(master_tests PRIVATE VITRINE_NODE_MODULES="${PROJECT_SOURCE_DIR}/tests/node_modules")
