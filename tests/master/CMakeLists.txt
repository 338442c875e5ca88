# master_tests: readers/writers of scan formats and the master stage (pipeline/master).
file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
vitrine_add_test_binary(master_tests SOURCES ${SOURCES} master_env.cpp LIBS vitrine_pipeline vitrine_importer)
# tests/CMakeLists.txt hands its ENVIRONMENT list to gtest_discover_tests unescaped, so ctest sets only
# the first variable (reported to the lead). master_env.cpp supplies the rest when they are missing.
target_compile_definitions(master_tests PRIVATE
  VITRINE_NODE_MODULES="${PROJECT_SOURCE_DIR}/tests/node_modules"
  VITRINE_MASTER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  VITRINE_MASTER_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
  VITRINE_MASTER_TEST_OUTPUT="${CMAKE_BINARY_DIR}/test-output"
  VITRINE_MASTER_BIN="$<TARGET_FILE:vitrine>")
add_dependencies(master_tests vitrine)
