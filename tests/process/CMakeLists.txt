# process_tests: `vitrine process` and `vitrine bake` end to end (the package, the Khronos validator, ktx-parse,
# the evidence), and the report pieces (pipeline/report). From photos (process_photos_test.cpp): the photo sets
# of tests/reconstruct (vitrine_photoset) and the ColorChecker shots of tests/colour (synthetic_chart.cpp).
find_package(nlohmann_json REQUIRED)
file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
vitrine_add_test_binary(process_tests SOURCES ${SOURCES} ${PROJECT_SOURCE_DIR}/tests/colour/synthetic_chart.cpp
  LIBS vitrine_photoset vitrine_pipeline vitrine_importer nlohmann_json::nlohmann_json OpenImageIO::OpenImageIO)
target_include_directories(process_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/colour)
target_compile_definitions(process_tests PRIVATE VITRINE_NODE_MODULES="${PROJECT_SOURCE_DIR}/tests/node_modules")
