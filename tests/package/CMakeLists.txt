# package_tests: output folders (pipeline/package/output_folder.h) — the rules that keep a run from
# deleting or overwriting what Vitrine did not make, in the library and through every subcommand that
# writes a folder, and SIGKILL at several points of `vitrine process`; what a package weighs (package_size.h).
file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
find_package(nlohmann_json REQUIRED)
vitrine_add_test_binary(package_tests SOURCES ${SOURCES} LIBS vitrine_pipeline vitrine_importer nlohmann_json::nlohmann_json)
