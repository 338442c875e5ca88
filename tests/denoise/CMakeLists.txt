file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_DUPLICATES SOURCES)
vitrine_add_test_binary(denoise_tests SOURCES ${SOURCES} LIBS vitrine_pipeline vitrine_importer)
target_include_directories(denoise_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# tests/CMakeLists.txt passes VITRINE_TEST_ENV through gtest_discover_tests, which keeps only its first
# entry (the list is flattened into PROPERTIES). Until that is fixed there, these tests fall back on
# the paths compiled in here when the environment variables are missing.
target_compile_definitions(denoise_tests PRIVATE
  VITRINE_DENOISE_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
  VITRINE_DENOISE_BIN="$<TARGET_FILE:vitrine>"
  VITRINE_DENOISE_OUTPUT="${CMAKE_BINARY_DIR}/test-output")
find_package(nlohmann_json REQUIRED)
target_link_libraries(denoise_tests PRIVATE nlohmann_json::nlohmann_json)
