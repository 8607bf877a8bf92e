# SPDX-License-Identifier: MIT
# bristle_render: OSMesa frames, PNG files, figures and ffmpeg video. render/viewer is added by the top level.
find_package(Freetype REQUIRED)
find_package(Threads REQUIRED)
add_library(bristle_render STATIC
  src/scene.cpp
  src/world_scene.cpp
  src/mesh.cpp
  src/renderer.cpp
  src/text.cpp
  src/png_io.cpp
  src/video.cpp
  src/frame_writer.cpp
  src/figure.cpp
  src/heatmap.cpp)
add_library(bristle::render ALIAS bristle_render)
set_target_properties(bristle_render PROPERTIES EXPORT_NAME render)
target_include_directories(bristle_render PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(bristle_render
  PUBLIC bristle_engine
  PRIVATE PkgConfig::OSMESA PNG::PNG Freetype::Freetype Threads::Threads)
bristle_warnings(bristle_render)
install(TARGETS bristle_render EXPORT bristleTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
