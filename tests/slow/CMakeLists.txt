# SPDX-License-Identifier: MIT
# Checks too slow for the default suite (label `slow`; the test presets leave it out). Run them with
# `ctest --preset slow` after a release build; .ci/run runs them once, outside the sanitizers.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME slow.follow_leader_fresh_seeds
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/follow_leader_targets.py $<TARGET_FILE:bristle>
                 ${CMAKE_CURRENT_BINARY_DIR}/follow_leader)
set_tests_properties(slow.follow_leader_fresh_seeds PROPERTIES LABELS slow TIMEOUT 3600)
