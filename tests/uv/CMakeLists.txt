# uv_tests: UV atlas, packing and hardening (pipeline/uv).
file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
vitrine_add_test_binary(uv_tests SOURCES ${SOURCES} LIBS vitrine_pipeline vitrine_importer)
