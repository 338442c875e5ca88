# renderer: Vulkan 1.3 (dynamic rendering, synchronization2). Depends on importer and shaders,
# never on pipeline.
file(GLOB VITRINE_RENDERER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vitrine_renderer STATIC ${VITRINE_RENDERER_SOURCES})
target_include_directories(vitrine_renderer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vitrine_renderer
  PUBLIC vitrine_importer Vulkan::Vulkan glm::glm
  PRIVATE vitrine_shaders glfw Threads::Threads)
target_include_directories(vitrine_renderer PRIVATE ${PROJECT_SOURCE_DIR}/shaders)
vitrine_warnings(vitrine_renderer)
