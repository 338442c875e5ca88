# Benchmarks: each runs Vitrine and a peer (meshoptimizer, CGAL, OpenCV, ...) on the same input in the
# same process and prints both figures and their ratio. Never part of the test suite.
file(GLOB VITRINE_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
foreach(cml ${VITRINE_BENCHES})
  get_filename_component(dir ${cml} DIRECTORY)
  add_subdirectory(${dir})
endforeach()
