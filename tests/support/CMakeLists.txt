add_library(vitrine_testsupport STATIC testsupport.cpp golden.cpp)
target_include_directories(vitrine_testsupport PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vitrine_testsupport PUBLIC vitrine_importer GTest::gtest)
vitrine_warnings(vitrine_testsupport)
