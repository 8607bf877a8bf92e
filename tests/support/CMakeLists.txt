# SPDX-License-Identifier: MIT
# What the tests share: a process runner (no shell), whole-file reading and writing, and a
# temporary folder per test. bristle_add_cli_test (tests/CMakeLists.txt) adds BRISTLE_BINARY.
add_library(bristle_test_support STATIC process.cpp files.cpp)
target_include_directories(bristle_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(bristle_test_support PUBLIC GTest::gtest)
bristle_warnings(bristle_test_support)

bristle_add_test(test_support_test SOURCES support_test.cpp LIBS bristle_test_support)
