# process_tests: `vitrine process` and `vitrine bake` end to end (the package, the Khronos validator, ktx-parse,
# the evidence), and the report pieces (pipeline/report).
find_package(nlohmann_json REQUIRED)
file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
vitrine_add_test_binary(process_tests SOURCES ${SOURCES} LIBS vitrine_pipeline vitrine_importer nlohmann_json::nlohmann_json)
target_compile_definitions(process_tests PRIVATE VITRINE_NODE_MODULES="${PROJECT_SOURCE_DIR}/tests/node_modules")
