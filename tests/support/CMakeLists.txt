pkg_check_modules(VITRINE_TEST_TIFF REQUIRED IMPORTED_TARGET libtiff-4) # dng.cpp writes synthetic RAW files
add_library(vitrine_testsupport STATIC testsupport.cpp golden.cpp dng.cpp)
target_include_directories(vitrine_testsupport PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vitrine_testsupport PUBLIC vitrine_importer GTest::gtest PRIVATE PkgConfig::VITRINE_TEST_TIFF)
target_compile_definitions(vitrine_testsupport PRIVATE
  VITRINE_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  VITRINE_TEST_COLOUR_DATA="${PROJECT_SOURCE_DIR}/data/colour"
  VITRINE_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/test-output"
  VITRINE_TEST_BIN="$<TARGET_FILE:vitrine>")
vitrine_warnings(vitrine_testsupport)

# main() for test binaries: sets the test environment, then runs GoogleTest.
add_library(vitrine_testmain OBJECT test_main.cpp)
target_link_libraries(vitrine_testmain PUBLIC GTest::gtest)
target_compile_definitions(vitrine_testmain PRIVATE VITRINE_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/test-output")
