# SPDX-License-Identifier: MIT
# A downstream project: its own behavior with the whole bristle command line, against an installed Bristle:
#   cmake -S examples/my_behavior -B build/my -DCMAKE_PREFIX_PATH=<bristle install prefix>
#   cmake --build build/my && build/my/my-bristle run examples/my_behavior/approach.toml
cmake_minimum_required(VERSION 3.25)
project(my_bristle LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(bristle 0.1 REQUIRED)

add_executable(my-bristle my_bristle.cpp)
target_link_libraries(my-bristle PRIVATE bristle::cli)
install(TARGETS my-bristle RUNTIME DESTINATION bin)

# The command line, run on our behavior as a user would.
enable_testing()
set(_scenario ${CMAKE_CURRENT_SOURCE_DIR}/approach.toml)
set(_out ${CMAKE_CURRENT_BINARY_DIR}/out)
add_test(NAME my_bristle.list COMMAND my-bristle list)
set_tests_properties(my_bristle.list PROPERTIES PASS_REGULAR_EXPRESSION "approach: drive forward")
add_test(NAME my_bristle.run COMMAND my-bristle run ${_scenario} --trace --contacts --quiet --out ${_out}/run)
set_tests_properties(my_bristle.run PROPERTIES PASS_REGULAR_EXPRESSION "approach: success at round [0-9]+")
add_test(NAME my_bristle.viewer COMMAND my-bristle run ${_scenario} --viewer --quiet --out ${_out}/viewer)
add_test(NAME my_bristle.viewer_written COMMAND ${CMAKE_COMMAND} -E cat ${_out}/viewer/viewer.html)
set_tests_properties(my_bristle.viewer_written PROPERTIES DEPENDS my_bristle.viewer PASS_REGULAR_EXPRESSION "<html")
add_test(NAME my_bristle.sweep COMMAND my-bristle sweep ${_scenario} --noise 0,0.05 --seeds 1..3 -j 2 --out ${_out}/sweep)
add_test(NAME my_bristle.sweep_table COMMAND ${CMAKE_COMMAND} -E cat ${_out}/sweep/table.csv)
set_tests_properties(my_bristle.sweep_table PROPERTIES DEPENDS my_bristle.sweep
                     PASS_REGULAR_EXPRESSION "mean_distance.*\napproach,10,0,")
add_test(NAME my_bristle.budget COMMAND my-bristle budget ${_scenario} --out ${_out}/budget)
set_tests_properties(my_bristle.budget PROPERTIES PASS_REGULAR_EXPRESSION "ns per Decide")
add_test(NAME my_bristle.budget_json COMMAND ${CMAKE_COMMAND} -E cat ${_out}/budget/budget.json)
set_tests_properties(my_bristle.budget_json PROPERTIES DEPENDS my_bristle.budget
                     PASS_REGULAR_EXPRESSION "\"behavior\": \"approach\".*\"decide_ns_p10\"")
add_test(NAME my_bristle.validate COMMAND my-bristle validate ${_scenario})
set_tests_properties(my_bristle.validate PROPERTIES PASS_REGULAR_EXPRESSION "name = \"approach\"")
add_test(NAME my_bristle.frames COMMAND my-bristle run ${_scenario} --frames --rounds 6 --quiet --out ${_out}/frames)
add_test(NAME my_bristle.frames_written COMMAND ${CMAKE_COMMAND} -E cat ${_out}/frames/frames/frame_000001.png)
set_tests_properties(my_bristle.frames_written PROPERTIES DEPENDS my_bristle.frames PASS_REGULAR_EXPRESSION "PNG")
# A sweep split in two shards and merged: the same table as the sweep above.
foreach(_k 1 2)
  add_test(NAME my_bristle.shard${_k} COMMAND my-bristle sweep ${_scenario} --noise 0,0.05 --seeds 1..3 --shard ${_k}/2
                                              --no-plots --quiet --out ${_out}/shard${_k})
endforeach()
add_test(NAME my_bristle.merge COMMAND my-bristle merge ${_out}/shard1 ${_out}/shard2 --no-plots --out ${_out}/merged)
set_tests_properties(my_bristle.merge PROPERTIES DEPENDS "my_bristle.shard1;my_bristle.shard2")
add_test(NAME my_bristle.merged_table COMMAND ${CMAKE_COMMAND} -E compare_files ${_out}/merged/table.csv
                                              ${_out}/sweep/table.csv)
set_tests_properties(my_bristle.merged_table PROPERTIES DEPENDS "my_bristle.merge;my_bristle.sweep")
