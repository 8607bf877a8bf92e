# SPDX-License-Identifier: MIT
# An outside project's contact-handling tests against an installed Bristle:
#   cmake -S examples/contact_test -B build/example -DCMAKE_PREFIX_PATH=<bristle install prefix>
cmake_minimum_required(VERSION 3.25)
project(bristle_contact_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(bristle 0.1 REQUIRED)
find_package(GTest REQUIRED)
enable_testing()
add_executable(my_contact_test my_contact_test.cpp)
target_link_libraries(my_contact_test PRIVATE bristle::testing bristle::engine bristle::behaviors GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(my_contact_test)
