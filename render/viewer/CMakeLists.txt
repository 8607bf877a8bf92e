# SPDX-License-Identifier: MIT
# bristle_viewer: records a run for the browser replay viewer and writes one self-contained
# viewer.html. The page's HTML, JS and CSS live in web/ and are embedded at build time.
find_package(ZLIB REQUIRED)  # zlib1g-dev, which libpng-dev already depends on

set(_web ${CMAKE_CURRENT_SOURCE_DIR}/web)
set(_assets ${CMAKE_CURRENT_BINARY_DIR}/generated/viewer_assets.h)
add_custom_command(
  OUTPUT ${_assets}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/generated
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${_assets} -DHTML=${_web}/viewer.html -DJS=${_web}/viewer.js
          -DCSS=${_web}/viewer.css -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed.cmake
  DEPENDS ${_web}/viewer.html ${_web}/viewer.js ${_web}/viewer.css ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed.cmake
  COMMENT "Embedding the viewer's HTML, JS and CSS"
  VERBATIM)

add_library(bristle_viewer STATIC src/viewer_trace.cpp src/viewer_recorder.cpp ${_assets})
add_library(bristle::viewer ALIAS bristle_viewer)
set_target_properties(bristle_viewer PROPERTIES EXPORT_NAME viewer)
target_include_directories(bristle_viewer
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(bristle_viewer PUBLIC bristle_engine PRIVATE ZLIB::ZLIB nlohmann_json::nlohmann_json fmt::fmt)
bristle_warnings(bristle_viewer)
install(TARGETS bristle_viewer EXPORT bristleTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# The page is embedded in the library (viewer.html needs nothing at run time); its sources are installed
# next to the scenarios for reference and for tools that build their own pages.
install(FILES ${_web}/viewer.html ${_web}/viewer.js ${_web}/viewer.css DESTINATION ${CMAKE_INSTALL_DATADIR}/bristle/viewer)
