# SPDX-License-Identifier: MIT
# Scans sources for includes they must not have. By default: behaviors/ for anything but the
# controller API, its own headers and the standard library (Box2D lives in /usr/include, so
# include paths alone cannot hide it). With -DUNIT=render_mesh: the renderer's mesh builder and the
# headers it stands on for GL, OSMesa, libpng or FreeType, so the mesh is built without a GL context.
if(UNIT STREQUAL "render_mesh")
  set(sources
    ${ROOT}/render/src/mesh.cpp ${ROOT}/render/src/layout.h ${ROOT}/render/include/bristle/render/mesh.h
    ${ROOT}/render/include/bristle/render/scene.h ${ROOT}/render/include/bristle/render/style.h)
  set(forbidden "[<\"](GL/|osmesa|png|ft2build|freetype|bristle/render/render\\.h)")
  set(what "the mesh builder reaches GL or image libraries")
else()
  file(GLOB_RECURSE sources ${ROOT}/behaviors/*.h ${ROOT}/behaviors/*.cpp ${ROOT}/behaviors/*.hpp)
  set(forbidden "[<\"](box2d/|bristle/engine/|bristle/render/|bristle/scenarios/|bristle/metrics/|Eigen|GL/|png)")
  set(what "behaviors/ reaches past the controller API")
endif()
list(LENGTH sources count)
if(count EQUAL 0)
  message(FATAL_ERROR "no sources found to check (${what})")
endif()
set(bad)
foreach(file IN LISTS sources)
  if(NOT EXISTS ${file})
    message(FATAL_ERROR "missing ${file}")
  endif()
  file(STRINGS ${file} lines REGEX "^[ \t]*#[ \t]*include")
  foreach(line IN LISTS lines)
    if(line MATCHES "${forbidden}")
      list(APPEND bad "${file}: ${line}")
    endif()
  endforeach()
endforeach()
if(bad)
  string(REPLACE ";" "\n" bad "${bad}")
  message(FATAL_ERROR "${what}:\n${bad}")
endif()
