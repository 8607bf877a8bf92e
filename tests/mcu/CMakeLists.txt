# SPDX-License-Identifier: MIT
# The Cortex-M0+ replay (label mcu): skipped, with a message, when the cross toolchain is absent.
add_test(NAME mcu.replay
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/replay_test.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:bristle_mcu_record>
                 ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(mcu.replay PROPERTIES LABELS mcu SKIP_RETURN_CODE 77 TIMEOUT 600)

# scripts/mcu-budget's steps on short recordings of every behavior, and report.py's mcu.json (label mcu).
add_test(NAME mcu.report
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report_test.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:bristle_mcu_record>
                 ${CMAKE_CURRENT_BINARY_DIR}/report-work)
set_tests_properties(mcu.report PROPERTIES LABELS mcu SKIP_RETURN_CODE 77 TIMEOUT 900)
