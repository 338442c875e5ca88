# importer: the asset model, its readers and writers, and the colour science every module shares.
# No Vulkan, no window.
file(GLOB VITRINE_IMPORTER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vitrine_importer STATIC ${VITRINE_IMPORTER_SOURCES})
# Zstandard, for KTX 2.0 supercompression (ktx2_zstd.cpp): Debian's libzstd-dev, found through its libzstd.pc.
find_package(PkgConfig REQUIRED)
pkg_check_modules(VITRINE_ZSTD REQUIRED IMPORTED_TARGET libzstd)
target_include_directories(vitrine_importer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vitrine_importer
  PUBLIC glm::glm
  PRIVATE TinyGLTF::TinyGLTF OpenImageIO::OpenImageIO Threads::Threads PkgConfig::VITRINE_ZSTD)
target_compile_definitions(vitrine_importer PUBLIC GLM_FORCE_DEPTH_ZERO_TO_ONE GLM_FORCE_RADIANS GLM_ENABLE_EXPERIMENTAL)
vitrine_warnings(vitrine_importer)
