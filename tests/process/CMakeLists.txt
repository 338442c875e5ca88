# process_tests: `vitrine process` and `vitrine bake` end to end (the package, the Khronos validator, ktx-parse,
# the evidence), the report pieces (pipeline/report) and the bundled photo sample (assets/turntable/). From photos
# (process_photos_test.cpp): the photo sets of tests/reconstruct (vitrine_photoset) and the ColorChecker shots of
# tests/colour (synthetic_chart.cpp, through chart_shot.cpp).
find_package(nlohmann_json REQUIRED)
file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
vitrine_add_test_binary(process_tests SOURCES ${SOURCES} chart_shot.cpp browser_check.cpp ${PROJECT_SOURCE_DIR}/tests/colour/synthetic_chart.cpp
  LIBS vitrine_photoset vitrine_pipeline vitrine_importer nlohmann_json::nlohmann_json OpenImageIO::OpenImageIO)
target_include_directories(process_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/colour)
vitrine_heavy_tests(Process.photosToPackageInMillimetres Process.coloredBumpySphereEndToEnd Process.bunnyPackageSizeAndWebBudget)
target_compile_definitions(process_tests PRIVATE VITRINE_NODE_MODULES="${PROJECT_SOURCE_DIR}/tests/node_modules")

# The bundled sample's generator (scripts/make-sample-photos.sh writes assets/turntable/ with it): the same photo
# set and chart shot as the photos test, never part of the `vitrine` binary.
add_executable(make_sample_photos make_sample_photos.cpp chart_shot.cpp ${PROJECT_SOURCE_DIR}/tests/colour/synthetic_chart.cpp)
target_include_directories(make_sample_photos PRIVATE ${PROJECT_SOURCE_DIR}/tests/colour)
target_link_libraries(make_sample_photos PRIVATE vitrine_photoset vitrine_pipeline vitrine_importer OpenImageIO::OpenImageIO)
vitrine_warnings(make_sample_photos)
