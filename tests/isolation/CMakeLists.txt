# SPDX-License-Identifier: MIT
# Behaviors see only the controller API: three checks, plus the configure-time link check
# in behaviors/CMakeLists.txt.
set(_includes "$<JOIN:$<TARGET_PROPERTY:bristle_behaviors,INTERFACE_INCLUDE_DIRECTORIES>,|>")
add_test(NAME isolation.behaviors_cannot_include_engine
  COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER} "-DINCLUDES=${_includes}"
          -DPROBE=${CMAKE_CURRENT_SOURCE_DIR}/probe_engine.cpp -DEXPECT=fail -P ${CMAKE_CURRENT_SOURCE_DIR}/check_include.cmake)
add_test(NAME isolation.behaviors_can_include_api
  COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER} "-DINCLUDES=${_includes}"
          -DPROBE=${CMAKE_CURRENT_SOURCE_DIR}/probe_api.cpp -DEXPECT=pass -P ${CMAKE_CURRENT_SOURCE_DIR}/check_include.cmake)
add_test(NAME isolation.behavior_sources_include_only_the_api
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_sources.cmake)

# The renderer's mesh builder needs no GL (render/src/mesh.cpp, bristle/render/mesh.h).
add_test(NAME isolation.render_mesh_is_cpu_only
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DUNIT=render_mesh -P ${CMAKE_CURRENT_SOURCE_DIR}/check_sources.cmake)
