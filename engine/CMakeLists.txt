# SPDX-License-Identifier: MIT
add_subdirectory(api)

# bristle_engine: the Box2D world, sensing, radio, contacts, the round loop. Box2D stays private.
file(GLOB _engine_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(bristle_engine STATIC ${_engine_sources})
add_library(bristle::engine ALIAS bristle_engine)
set_target_properties(bristle_engine PROPERTIES EXPORT_NAME engine)
target_include_directories(bristle_engine PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(bristle_engine PUBLIC bristle_api PRIVATE box2d::box2d Eigen3::Eigen)
bristle_warnings(bristle_engine)
# Perception's batch distances are a square root per pair in a loop: without errno to set,
# GCC vectorises it (the results are the same correctly rounded square roots). The ziggurat
# batch has an x86-64-v4 clone; with contraction off in it and in the scalar noise, no build
# flag or clone can fuse a multiply-add on one path and not the other (BatchSensing checks).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/senses.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/ziggurat_batch.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/noise.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-ffp-contract=off")
install(TARGETS bristle_engine EXPORT bristleTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/metrics/CMakeLists.txt)
  add_subdirectory(metrics)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/testing/CMakeLists.txt)
  add_subdirectory(testing)
endif()
