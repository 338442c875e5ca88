# Colour stage (issue 8): ColorChecker detection (OpenCV mcc), RAW development (LibRaw, thread-safe
# flavour), ICC profiles for the corrected TIFFs (lcms2), JSON profiles and reports (nlohmann_json).
find_package(OpenCV REQUIRED COMPONENTS core imgproc mcc)
find_package(nlohmann_json REQUIRED)
pkg_check_modules(VITRINE_COLOUR_LIBRAW REQUIRED IMPORTED_TARGET libraw_r)
pkg_check_modules(VITRINE_COLOUR_LCMS2 REQUIRED IMPORTED_TARGET lcms2)
target_link_libraries(vitrine_pipeline PRIVATE ${OpenCV_LIBS} nlohmann_json::nlohmann_json
                      PkgConfig::VITRINE_COLOUR_LIBRAW PkgConfig::VITRINE_COLOUR_LCMS2)
target_include_directories(vitrine_pipeline PRIVATE ${OpenCV_INCLUDE_DIRS})
# The default reference data (data/colour/colorchecker_refs.csv) is compiled in, so that the program
# needs no data file wherever it runs; the CLI and the library accept another file.
include(EmbedText)
vitrine_embed_text(${CMAKE_CURRENT_BINARY_DIR}/colorchecker_refs_csv.cpp
                   ${PROJECT_SOURCE_DIR}/data/colour/colorchecker_refs.csv colorcheckerRefsCsv)
target_sources(vitrine_pipeline PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/colorchecker_refs_csv.cpp)
