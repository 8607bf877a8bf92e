# SPDX-License-Identifier: MIT
# bristle_testing (bristle::testing): GoogleTest assertions over a World's contact log and
# trajectories, for users' contact-handling tests. Built and installed when GoogleTest is found.
find_package(GTest CONFIG QUIET)
if(NOT GTest_FOUND)
  message(STATUS "bristle::testing not built: GoogleTest (libgtest-dev) not found")
  return()
endif()
add_library(bristle_testing STATIC src/contacts.cpp)
add_library(bristle::testing ALIAS bristle_testing)
set_target_properties(bristle_testing PROPERTIES EXPORT_NAME testing)
target_include_directories(bristle_testing PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(bristle_testing PUBLIC bristle_engine GTest::gtest)
bristle_warnings(bristle_testing)
install(TARGETS bristle_testing EXPORT bristleTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# The package's config must then find GoogleTest for its users (cmake/bristleConfig.cmake.in).
set_property(GLOBAL PROPERTY BRISTLE_PACKAGE_NEEDS_GTEST ON)
