# SPDX-License-Identifier: MIT
add_executable(bench_engine engine_bench.cpp)
target_link_libraries(bench_engine PRIVATE bristle_engine bristle_behaviors box2d::box2d benchmark::benchmark)
# The physics-alone baseline is the engine's own RoomPhysics (an internal header).
target_include_directories(bench_engine PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)
bristle_warnings(bench_engine)

# Bit-identity digest (not a timing): diff its output before and after a hot-path change.
add_executable(bench_digest digest.cpp)
target_link_libraries(bench_digest PRIVATE bristle_engine bristle_behaviors box2d::box2d)
bristle_warnings(bench_digest)

# The physics baseline is only a baseline if it is the same physics: every Physics/ benchmark
# first replays its World run's commands in RoomPhysics alone and compares StateHash, and
# reports an error on a mismatch (say, if World started to change bodies outside RoomPhysics). This runs that check for every behavior at the paper's sizes (no timing is judged).
add_test(NAME bench_engine_replica_matches_world
         COMMAND bench_engine "--benchmark_filter=^Physics/.*/allpairs/(8|20)$" --benchmark_min_time=0.001)
set_tests_properties(bench_engine_replica_matches_world PROPERTIES
                     FAIL_REGULAR_EXPRESSION "diverged;ERROR OCCURRED"
                     PASS_REGULAR_EXPRESSION "Physics/com_rendezvous/allpairs/20")

# compare.sh runs two builds' bench_engine interleaved and reports each (here the same binary
# twice, on the smallest benchmarks: the script's flow and its output, no timing judged); a
# missing binary exits 2 with the reason.
add_test(NAME bench_engine_compare_reports_both
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compare.sh $<TARGET_FILE:bench_engine> $<TARGET_FILE:bench_engine>
                 "^(Full|Physics)/scripted/allpairs/8$" 2 ${CMAKE_CURRENT_BINARY_DIR}/compare-test)
set_tests_properties(bench_engine_compare_reports_both PROPERTIES
                     PASS_REGULAR_EXPRESSION "== after .*fastest of 2.*\\| scripted \\| allpairs \\| 8 \\|")
add_test(NAME bench_engine_compare_rejects_a_missing_binary
         COMMAND bash -c "out=$(bash \"$0\" /nonexistent/bench_engine \"$1\" x 2>&1); rc=$?; echo \"$out\"; [ $rc -eq 2 ] && [[ $out == *'compare.sh: /nonexistent/bench_engine is not an executable bench_engine'* ]]"
                 ${CMAKE_CURRENT_SOURCE_DIR}/compare.sh $<TARGET_FILE:bench_engine>)

# placements.sh runs one filter on several placements and reports each cell and slope as the median
# over them (here two placements of the smallest benchmarks: the flow and its output, no timing
# judged); bad seed lists exit 2 with the reason, and so does bench_engine's own flag (listing only,
# so a flag wrongly accepted fails at once instead of running every benchmark).
add_test(NAME bench_engine_placements_reports_the_median
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/placements.sh $<TARGET_FILE:bench_engine>
                 "^(Full|Physics)/scripted/allpairs/(100|300)$" 1,2 1 ${CMAKE_CURRENT_BINARY_DIR}/placements-test)
set_tests_properties(bench_engine_placements_reports_the_median PROPERTIES
                     FAIL_REGULAR_EXPRESSION "Traceback;report.py:;ERROR OCCURRED"
                     PASS_REGULAR_EXPRESSION "Placements \\(seeds\\): 1, 2;.*\\| scripted \\| allpairs \\| 300 \\| [0-9.]+ \\[[0-9.]+, [0-9.]+\\] \\| [0-9.]+ \\[.*\\| Full scripted allpairs \\| 100 \\.\\. 300 \\| [0-9.]+ \\[[0-9.]+, [0-9.]+\\] \\| [0-9.]+, [0-9.]+ \\|")
add_test(NAME bench_engine_placements_rejects_bad_seeds
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/placements_errors_test.sh ${CMAKE_CURRENT_SOURCE_DIR}/placements.sh
                 $<TARGET_FILE:bench_engine>)
# --placement_seed places the robots: two seeds start them elsewhere, the same seed twice alike.
add_test(NAME bench_engine_placement_seed_moves_the_robots
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/placement_seed_test.sh $<TARGET_FILE:bench_engine>)
