# The single `vitrine` executable. Subcommands live in cmd_*.cpp and register themselves.
file(GLOB VITRINE_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(vitrine main.cpp args.cpp lod_args.cpp master_args.cpp reconstruct_args.cpp pictures.cpp ${VITRINE_COMMANDS})
target_include_directories(vitrine PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vitrine PRIVATE vitrine_renderer vitrine_pipeline vitrine_importer)
vitrine_warnings(vitrine)
