# SPDX-License-Identifier: MIT
# bristle_metrics: success criteria and metrics per algorithm (observers with the global view).
add_library(bristle_metrics STATIC src/evaluators.cpp src/evaluators_circle_com.cpp)
add_library(bristle::metrics ALIAS bristle_metrics)
set_target_properties(bristle_metrics PROPERTIES EXPORT_NAME metrics)
target_include_directories(bristle_metrics PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(bristle_metrics PUBLIC bristle_engine PRIVATE Eigen3::Eigen)
bristle_warnings(bristle_metrics)
install(TARGETS bristle_metrics EXPORT bristleTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
