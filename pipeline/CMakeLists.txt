# pipeline: headless stages (one .cpp per stage, each with its own Settings struct). No Vulkan.
# Sources are globbed so that a new stage is a new file; CGAL stays in at most two .cpp files
# (docs/platform.md: a CGAL translation unit costs 20-70 s and 1.3 GB to compile).
file(GLOB_RECURSE VITRINE_PIPELINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vitrine_pipeline STATIC ${VITRINE_PIPELINE_SOURCES})
target_include_directories(vitrine_pipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vitrine_pipeline PUBLIC vitrine_importer PRIVATE Eigen3::Eigen TBB::tbb OpenImageIO::OpenImageIO Threads::Threads)

# Optional per-stage dependencies; each stage folder may add its own pieces in pipeline/<stage>/deps.cmake.
file(GLOB VITRINE_PIPELINE_DEPS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/deps.cmake)
foreach(deps ${VITRINE_PIPELINE_DEPS})
  include(${deps})
endforeach()
vitrine_warnings(vitrine_pipeline)
