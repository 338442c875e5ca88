# renderer: Vulkan 1.3 (dynamic rendering, synchronization2). Depends on importer and shaders,
# never on pipeline. viewer/ holds the window side of `vitrine view` (GLFW window, swapchain,
# XInput2 touch, Dear ImGui panel); it is in the same library so that the app links one target.
file(GLOB VITRINE_RENDERER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/viewer/*.cpp)
add_library(vitrine_renderer STATIC ${VITRINE_RENDERER_SOURCES})
target_include_directories(vitrine_renderer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)

# Dear ImGui (Debian libimgui-dev 1.86): no CMake config; libimgui.a already holds the GLFW and
# Vulkan backends (docs/platform.md). XInput2 (libxi-dev) for multi-touch.
find_package(X11 REQUIRED)
find_library(VITRINE_IMGUI_LIB NAMES libimgui.a imgui REQUIRED)
find_library(VITRINE_STB_LIB NAMES stb REQUIRED) # libimgui.a uses stb (imgui.pc: Requires: stb)
find_path(VITRINE_IMGUI_INCLUDE imgui.h PATH_SUFFIXES imgui REQUIRED)
if(NOT X11_Xi_FOUND)
  message(FATAL_ERROR "XInput2 (libXi) not found: install libxi-dev")
endif()
target_include_directories(vitrine_renderer SYSTEM PRIVATE ${VITRINE_IMGUI_INCLUDE})

target_link_libraries(vitrine_renderer
  PUBLIC vitrine_importer Vulkan::Vulkan glm::glm
  PRIVATE vitrine_shaders glfw Threads::Threads ${VITRINE_IMGUI_LIB} ${VITRINE_STB_LIB} X11::X11 X11::Xi)
target_include_directories(vitrine_renderer PRIVATE ${PROJECT_SOURCE_DIR}/shaders)
vitrine_warnings(vitrine_renderer)
