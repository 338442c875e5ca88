# package_tests: output folders (pipeline/package/output_folder.h) — the rules that keep a run from
# deleting or overwriting what Vitrine did not make, in the library and through every subcommand that
# writes a folder, and SIGKILL at several points of `vitrine process`.
file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
vitrine_add_test_binary(package_tests SOURCES ${SOURCES} LIBS vitrine_pipeline vitrine_importer)
