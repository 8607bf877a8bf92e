# SPDX-License-Identifier: MIT
# bristle_behaviors: controllers. Links the controller API and nothing else (checked below
# and by the isolation tests): no engine, no Box2D, no renderer.
add_library(bristle_behaviors STATIC
  src/circle.cpp
  src/circle_params.cpp
  src/com_rendezvous.cpp
  src/filter_params.cpp
  src/follow_leader.cpp
  src/leader_tracker.cpp
  src/portable_math.cpp
  src/registry.cpp
  src/rendezvous_leader.cpp
  src/scripted.cpp
  src/seeker.cpp
  src/variant.cpp
  src/wire.cpp)
add_library(bristle::behaviors ALIAS bristle_behaviors)
set_target_properties(bristle_behaviors PROPERTIES EXPORT_NAME behaviors)
target_include_directories(bristle_behaviors PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(bristle_behaviors PUBLIC bristle_api)
bristle_warnings(bristle_behaviors)
install(TARGETS bristle_behaviors EXPORT bristleTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# Isolation, enforced at configure time: the only library behaviors may link is bristle_api.
get_target_property(_bristle_behavior_links bristle_behaviors LINK_LIBRARIES)
if(NOT _bristle_behavior_links STREQUAL "bristle_api")
  message(FATAL_ERROR "bristle_behaviors must link only bristle_api (controller API), found: ${_bristle_behavior_links}")
endif()
