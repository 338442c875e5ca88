# bench_remesh: Vitrine's bounded isotropic remesher vs CGAL 5.5 isotropic_remeshing on the same input.
# CGAL lives only in this one translation unit (docs/platform.md: 20-70 s and 1.3 GB to compile).
find_package(CGAL QUIET)
if(CGAL_FOUND)
  add_executable(bench_remesh remesh_bench.cpp)
  target_link_libraries(bench_remesh PRIVATE vitrine_pipeline vitrine_importer CGAL::CGAL TBB::tbb)
  target_compile_definitions(bench_remesh PRIVATE VITRINE_NODE_MODULES="${PROJECT_SOURCE_DIR}/tests/node_modules")
else()
  message(STATUS "bench_remesh: CGAL not found, benchmark skipped")
endif()
