file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
vitrine_add_test_binary(renderer_tests SOURCES ${SOURCES} scenes.cpp LIBS vitrine_renderer vitrine_importer)
target_include_directories(renderer_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# Every embedded shader passes spirv-val for the Vulkan 1.3 environment.
find_program(SPIRV_VAL spirv-val REQUIRED)
get_target_property(VITRINE_SPV vitrine_shaders VITRINE_SPV_FILES)
foreach(spv ${VITRINE_SPV})
  get_filename_component(name ${spv} NAME)
  add_test(NAME SpirvVal.${name} COMMAND ${SPIRV_VAL} --target-env vulkan1.3 ${spv})
endforeach()
