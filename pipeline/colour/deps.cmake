# Colour stage (issue 8): ColorChecker detection (OpenCV mcc), RAW development (LibRaw, thread-safe
# flavour), ICC profiles for the corrected TIFFs (lcms2), JSON profiles and reports (nlohmann_json).
find_package(OpenCV REQUIRED COMPONENTS core imgproc mcc)
find_package(nlohmann_json REQUIRED)
pkg_check_modules(VITRINE_COLOUR_LIBRAW REQUIRED IMPORTED_TARGET libraw_r)
pkg_check_modules(VITRINE_COLOUR_LCMS2 REQUIRED IMPORTED_TARGET lcms2)
target_link_libraries(vitrine_pipeline PRIVATE ${OpenCV_LIBS} nlohmann_json::nlohmann_json
                      PkgConfig::VITRINE_COLOUR_LIBRAW PkgConfig::VITRINE_COLOUR_LCMS2)
target_include_directories(vitrine_pipeline PRIVATE ${OpenCV_INCLUDE_DIRS})
# The default reference data (../shared/data/colorchecker_refs.csv); the CLI and the library accept
# another path, and VITRINE_SHARED_DATA overrides this at run time.
target_compile_definitions(vitrine_pipeline PRIVATE
                           VITRINE_COLOUR_DEFAULT_REFERENCE_CSV="${PROJECT_SOURCE_DIR}/../shared/data/colorchecker_refs.csv")
