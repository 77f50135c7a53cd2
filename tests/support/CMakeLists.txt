add_library(solspace_test_support STATIC cli.cpp temp_dir.cpp)
target_include_directories(solspace_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(solspace_test_support PUBLIC solspace_flags solspace::core GTest::gtest)
target_compile_definitions(solspace_test_support PRIVATE SOLSPACE_BINARY_DIR="${CMAKE_BINARY_DIR}")
