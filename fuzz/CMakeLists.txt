# libFuzzer harnesses for every reader (docs/testing.md, "Fuzzing"). Built only by the `fuzz` preset
# (VITRINE_FUZZ=ON, clang): the preset compiles everything with -fsanitize=fuzzer-no-link,address,undefined
# and the harnesses link -fsanitize=fuzzer (libFuzzer's main). scripts/fuzz.sh builds, seeds and runs them.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "VITRINE_FUZZ needs clang (libFuzzer): use `cmake --preset fuzz`")
endif()

# The colour stage's sources, for loadProfile (colour_profile.cpp), compiled here with the fuzz flags
# instead of building the whole pipeline library (CGAL, Embree, ...), which the harnesses do not need.
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc mcc)
find_package(nlohmann_json REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(VITRINE_FUZZ_LIBRAW REQUIRED IMPORTED_TARGET libraw_r)
pkg_check_modules(VITRINE_FUZZ_LCMS2 REQUIRED IMPORTED_TARGET lcms2)
file(GLOB VITRINE_FUZZ_COLOUR_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/pipeline/colour/*.cpp)
add_library(vitrine_fuzz_colour STATIC ${VITRINE_FUZZ_COLOUR_SOURCES})
target_include_directories(vitrine_fuzz_colour PUBLIC ${PROJECT_SOURCE_DIR}/pipeline/include PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(vitrine_fuzz_colour PUBLIC vitrine_importer
  PRIVATE Eigen3::Eigen TBB::tbb OpenImageIO::OpenImageIO ${OpenCV_LIBS} nlohmann_json::nlohmann_json
          PkgConfig::VITRINE_FUZZ_LIBRAW PkgConfig::VITRINE_FUZZ_LCMS2)
include(EmbedText) # reference.cpp's built-in ColorChecker data, as in pipeline/colour/deps.cmake
vitrine_embed_text(${CMAKE_CURRENT_BINARY_DIR}/colorchecker_refs_csv.cpp
                   ${PROJECT_SOURCE_DIR}/data/colour/colorchecker_refs.csv colorcheckerRefsCsv)
target_sources(vitrine_fuzz_colour PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/colorchecker_refs_csv.cpp)

add_library(vitrine_fuzz_support STATIC fuzz_support.cpp)
target_link_libraries(vitrine_fuzz_support PUBLIC vitrine_importer)
vitrine_warnings(vitrine_fuzz_support)

# vitrine_fuzz_target(NAME SOURCE [LIBS ...] [DEFINES ...]): one libFuzzer binary, fuzz_NAME.
set(VITRINE_FUZZ_TARGETS "")
function(vitrine_fuzz_target name source)
  cmake_parse_arguments(F "" "" "LIBS;DEFINES" ${ARGN})
  add_executable(fuzz_${name} ${source})
  target_link_libraries(fuzz_${name} PRIVATE vitrine_fuzz_support ${F_LIBS})
  target_compile_definitions(fuzz_${name} PRIVATE ${F_DEFINES})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  vitrine_warnings(fuzz_${name})
  set(VITRINE_FUZZ_TARGETS ${VITRINE_FUZZ_TARGETS} fuzz_${name} PARENT_SCOPE)
endfunction()

vitrine_fuzz_target(gltf fuzz_gltf.cpp DEFINES VITRINE_FUZZ_GLTF_EXT=".gltf")
vitrine_fuzz_target(glb fuzz_gltf.cpp DEFINES VITRINE_FUZZ_GLTF_EXT=".glb")
vitrine_fuzz_target(stl fuzz_mesh.cpp DEFINES VITRINE_FUZZ_MESH=1)
vitrine_fuzz_target(ply fuzz_mesh.cpp DEFINES VITRINE_FUZZ_MESH=2)
vitrine_fuzz_target(obj fuzz_mesh.cpp DEFINES VITRINE_FUZZ_MESH=3)
vitrine_fuzz_target(ktx2 fuzz_ktx2.cpp)
vitrine_fuzz_target(image fuzz_image.cpp LIBS OpenImageIO::OpenImageIO)
vitrine_fuzz_target(colour_profile fuzz_colour_profile.cpp LIBS vitrine_fuzz_colour)

# The seed corpus writer (a plain program: the fuzz flags' coverage hooks come from fuzzer-no-link).
add_executable(vitrine_fuzz_seeds make_seeds.cpp)
target_link_libraries(vitrine_fuzz_seeds PRIVATE vitrine_importer vitrine_fuzz_colour nlohmann_json::nlohmann_json)
vitrine_warnings(vitrine_fuzz_seeds)

add_custom_target(fuzz_all DEPENDS ${VITRINE_FUZZ_TARGETS} vitrine_fuzz_seeds)
