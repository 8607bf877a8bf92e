# SPDX-License-Identifier: MIT
add_test(NAME examples.find_package_contact_test
  COMMAND ${CMAKE_COMMAND} -DBUILD=${CMAKE_BINARY_DIR} -DSOURCE=${PROJECT_SOURCE_DIR}
          -DWORK=${CMAKE_BINARY_DIR}/example-install -DCMAKE_CTEST_COMMAND=${CMAKE_CTEST_COMMAND}
          # The installed libraries carry this build's instrumentation (asan preset): so must their user.
          "-DEXAMPLE_CXX_FLAGS=${CMAKE_CXX_FLAGS}" "-DEXAMPLE_LINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_build.cmake)
set_tests_properties(examples.find_package_contact_test PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)

# examples/my_behavior: a behavior of its own with the whole command line (bristle::cli), built against
# the installed package; also runs the installed bristle from outside the source tree.
add_test(NAME examples.my_behavior
  COMMAND ${CMAKE_COMMAND} -DBUILD=${CMAKE_BINARY_DIR} -DSOURCE=${PROJECT_SOURCE_DIR}
          -DWORK=${CMAKE_BINARY_DIR}/example-my-behavior -DCMAKE_CTEST_COMMAND=${CMAKE_CTEST_COMMAND}
          "-DEXAMPLE_CXX_FLAGS=${CMAKE_CXX_FLAGS}" "-DEXAMPLE_LINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/my_behavior.cmake)
set_tests_properties(examples.my_behavior PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)
