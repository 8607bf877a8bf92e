# SPDX-License-Identifier: MIT
# Installs the build tree into a scratch prefix, then (1) runs the installed bristle from another
# folder, so it must find its scenarios under the prefix and never in the source tree, and (2)
# configures, builds and runs examples/my_behavior (its own behavior with bristle::cli) against it.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK}/elsewhere)
function(step)
  execute_process(COMMAND ${ARGN} WORKING_DIRECTORY ${WORK}/elsewhere RESULT_VARIABLE result OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "step failed (${result}): ${ARGN}\n${out}\n${err}")
  endif()
  set(step_out "${out}" PARENT_SCOPE)
endfunction()

step(${CMAKE_COMMAND} --install ${BUILD} --prefix ${WORK}/prefix)
foreach(file share/bristle/scenarios/fig1_rendezvous_leader.toml share/bristle/viewer/viewer.js
             include/bristle/cli/main.h lib/cmake/bristle/bristleConfig.cmake)
  if(NOT EXISTS ${WORK}/prefix/${file})
    message(FATAL_ERROR "not installed: ${file}")
  endif()
endforeach()

# The installed binary, with the source tree out of reach of its environment.
set(ENV{BRISTLE_SCENARIOS} "")
step(${WORK}/prefix/bin/bristle list)
string(FIND "${step_out}" "Shipped scenarios (${WORK}/prefix/share/bristle/scenarios)" found)
if(found EQUAL -1)
  message(FATAL_ERROR "the installed bristle does not list its own scenarios:\n${step_out}")
endif()
string(FIND "${step_out}" "fig3_circle" found)
if(found EQUAL -1)
  message(FATAL_ERROR "the installed bristle lists no shipped scenario:\n${step_out}")
endif()
step(${WORK}/prefix/bin/bristle run fig1_rendezvous_leader --rounds 5 --viewer --quiet --out ${WORK}/elsewhere/fig1)
foreach(file summary.json viewer.html)
  if(NOT EXISTS ${WORK}/elsewhere/fig1/${file})
    message(FATAL_ERROR "the installed bristle wrote no ${file}")
  endif()
endforeach()

# The downstream project.
step(${CMAKE_COMMAND} -S ${SOURCE}/examples/my_behavior -B ${WORK}/build -G Ninja -DCMAKE_BUILD_TYPE=Release
     -DCMAKE_PREFIX_PATH=${WORK}/prefix "-DCMAKE_CXX_FLAGS=${EXAMPLE_CXX_FLAGS}"
     "-DCMAKE_EXE_LINKER_FLAGS=${EXAMPLE_LINKER_FLAGS}")
step(${CMAKE_COMMAND} --build ${WORK}/build)
step(${CMAKE_CTEST_COMMAND} --test-dir ${WORK}/build --output-on-failure)
# Installed next to nothing of Bristle's: it finds the shipped scenarios through the package.
step(${CMAKE_COMMAND} --install ${WORK}/build --prefix ${WORK}/mine)
step(${WORK}/mine/bin/my-bristle validate fig2_follow_leader)
# Neither it nor the uninstalled program in the downstream build folder (which lies inside Bristle's
# build tree here) may read the source tree: both list the package's scenarios.
foreach(program ${WORK}/mine/bin/my-bristle ${WORK}/build/my-bristle)
  step(${program} list)
  string(FIND "${step_out}" "Shipped scenarios (${WORK}/prefix/share/bristle/scenarios)" found)
  if(found EQUAL -1)
    message(FATAL_ERROR "${program} does not read the installed package's scenarios:\n${step_out}")
  endif()
endforeach()
