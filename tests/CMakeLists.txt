# Tests mirror the modules: each tests/<module>/ folder has its own CMakeLists.txt and test binary.
find_package(GTest REQUIRED)
include(GoogleTest)

# Environment every test runs in: lavapipe unless VITRINE_DEVICE says otherwise, the Khronos validation
# layer forced on (any message fails the test), a private XDG_RUNTIME_DIR (the loader wants one).
set(VITRINE_TEST_RUNTIME_DIR ${CMAKE_BINARY_DIR}/xdg-runtime)
file(MAKE_DIRECTORY ${VITRINE_TEST_RUNTIME_DIR})
file(CHMOD ${VITRINE_TEST_RUNTIME_DIR} DIRECTORY_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE)
set(VITRINE_TEST_ENV
  "VITRINE_VALIDATION=1"
  "XDG_RUNTIME_DIR=${VITRINE_TEST_RUNTIME_DIR}"
  "VITRINE_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "VITRINE_SHARED_DATA=${PROJECT_SOURCE_DIR}/../shared/data"
  "VITRINE_TEST_OUTPUT=${CMAKE_BINARY_DIR}/test-output"
  "VITRINE_BIN=$<TARGET_FILE:vitrine>")

# vitrine_add_test_binary(NAME SOURCES... LIBS ...): one gtest binary, its tests discovered by ctest.
function(vitrine_add_test_binary name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} vitrine_testsupport GTest::gtest GTest::gtest_main)
  vitrine_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${VITRINE_TEST_ENV}")
endfunction()

add_subdirectory(support)
file(GLOB VITRINE_TEST_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
foreach(cml ${VITRINE_TEST_DIRS})
  get_filename_component(dir ${cml} DIRECTORY)
  get_filename_component(dirname ${dir} NAME)
  if(NOT dirname STREQUAL "support")
    add_subdirectory(${dir})
  endif()
endforeach()
