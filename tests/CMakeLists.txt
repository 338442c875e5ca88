# Tests mirror the modules: each tests/<module>/ folder has its own CMakeLists.txt and test binary.
find_package(GTest REQUIRED)
include(GoogleTest)

# What every test needs to know is compiled into the test support library (tests/support), so the test
# binaries run the same under ctest and by hand: the source, shared-data and output folders and the
# `vitrine` executable. tests/support/test_main.cpp also forces the Vulkan validation layer on and gives
# the loader a private XDG_RUNTIME_DIR. (Passing a list through gtest_discover_tests' ENVIRONMENT
# property does not work in CMake 3.25: only its first entry arrives.)

# vitrine_add_test_binary(NAME SOURCES... LIBS ...): one gtest binary, its tests discovered by ctest.
function(vitrine_add_test_binary name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} vitrine_testsupport vitrine_testmain GTest::gtest)
  vitrine_warnings(${name})
  add_dependencies(${name} vitrine) # CLI tests run the built executable
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

# vitrine_heavy_tests(TEST...): end-to-end tests of this folder that take minutes and keep both cores busy
# (COLMAP, the MVS, a whole `vitrine process`). They share one RESOURCE_LOCK, so that `ctest -j` never runs
# two of them at once: on CI two together ran 4x slower each, and one was killed at the 900 s limit, while
# either alone takes about two minutes. A time limit of their own (a per-test TIMEOUT wins over ctest's
# --timeout) gives a loaded machine room. The properties are set from a ctest include file that runs
# after the file gtest_discover_tests writes, since the test names exist only once the binary is listed.
function(vitrine_heavy_tests)
  # A name that matches no test is passed over by ctest without a word: keep them in step with the TEST()s.
  string(MD5 tag "${ARGN}")
  set(file "${CMAKE_CURRENT_BINARY_DIR}/heavy_tests_${tag}.cmake")
  set(body "")
  foreach(t ${ARGN})
    string(APPEND body "set_tests_properties([==[${t}]==] PROPERTIES RESOURCE_LOCK vitrine_heavy TIMEOUT 1800)\n")
  endforeach()
  file(WRITE "${file}" "${body}")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${file}")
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
