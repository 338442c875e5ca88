file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
find_package(X11 REQUIRED)
vitrine_add_test_binary(viewer_tests SOURCES ${SOURCES} mini_wm.cpp LIBS vitrine_renderer vitrine_importer X11::X11 Threads::Threads)
