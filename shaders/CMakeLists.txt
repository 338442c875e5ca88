include(Shaders)
file(GLOB VITRINE_SHADER_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.vert.glsl ${CMAKE_CURRENT_SOURCE_DIR}/*.frag.glsl ${CMAKE_CURRENT_SOURCE_DIR}/*.comp.glsl)
vitrine_embed_shaders(vitrine_shaders SOURCES ${VITRINE_SHADER_SOURCES})
