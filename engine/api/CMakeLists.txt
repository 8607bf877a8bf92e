# SPDX-License-Identifier: MIT
# bristle_api: the controller API, the only thing behaviors may link against.
add_library(bristle_api STATIC src/controller.cpp src/filters.cpp src/params.cpp src/static_perception.cpp)
add_library(bristle::api ALIAS bristle_api)
set_target_properties(bristle_api PROPERTIES EXPORT_NAME api)
target_include_directories(bristle_api PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(bristle_api PUBLIC cxx_std_20)
bristle_warnings(bristle_api)
install(TARGETS bristle_api EXPORT bristleTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
