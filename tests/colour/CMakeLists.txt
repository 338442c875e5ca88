# The colour stage's tests (issue 8). Built like vitrine_add_test_binary, but registered with
# gtest_add_tests: through gtest_discover_tests(... PROPERTIES ENVIRONMENT <list>) only the list's first
# entry reaches the tests (CMake 3.25 splits it into separate property arguments, escaped or not), so
# VITRINE_SHARED_DATA and VITRINE_BIN would be unset.
file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(colour_tests ${SOURCES})
find_package(nlohmann_json REQUIRED)
pkg_check_modules(VITRINE_COLOUR_TEST_TIFF REQUIRED IMPORTED_TARGET libtiff-4) # writes the synthetic DNG
target_link_libraries(colour_tests PRIVATE PkgConfig::VITRINE_COLOUR_TEST_TIFF nlohmann_json::nlohmann_json OpenImageIO::OpenImageIO vitrine_pipeline vitrine_importer vitrine_testsupport GTest::gtest GTest::gtest_main)
vitrine_warnings(colour_tests)
add_dependencies(colour_tests vitrine) # the CLI tests run the built executable
gtest_add_tests(TARGET colour_tests SOURCES ${SOURCES} TEST_LIST VITRINE_COLOUR_TESTS)
set_tests_properties(${VITRINE_COLOUR_TESTS} PROPERTIES ENVIRONMENT "${VITRINE_TEST_ENV}")
