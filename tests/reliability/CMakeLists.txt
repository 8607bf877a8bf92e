# SPDX-License-Identifier: MIT
# Reliability: scenario values at the edges, physics under stress (short soak, crowd, corner),
# faults end to end through `bristle run`, and kill/interrupt safety of the outputs.
bristle_add_test(reliability_edge_test SOURCES edge_input_test.cpp LIBS bristle_scenarios)
bristle_add_test(reliability_stress_test SOURCES stress_test.cpp LIBS bristle_scenarios)

# The long soak (1,000,000 rounds of 20 robots by default): a command, not part of ctest.
add_executable(reliability_soak soak.cpp)
target_link_libraries(reliability_soak PRIVATE bristle_scenarios)
bristle_warnings(reliability_soak)

# `bristle run` as a child process: faults end to end, SIGKILL and SIGINT/SIGTERM.
bristle_add_cli_test(reliability_outputs_test SOURCES outputs_test.cpp LIBS nlohmann_json::nlohmann_json)

# The edge values through the binary: exit 2 with a clear message, or a finished run.
bristle_add_cli_test(reliability_edge_cli_test SOURCES edge_cli_test.cpp LIBS nlohmann_json::nlohmann_json)

# `bristle sweep` as a child process: SIGKILL at random moments then resume, SIGINT.
bristle_add_cli_test(reliability_sweep_outputs_test SOURCES sweep_outputs_test.cpp LIBS nlohmann_json::nlohmann_json)
