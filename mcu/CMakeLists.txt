# SPDX-License-Identifier: MIT
# Cross build (preset `mcu`, BRISTLE_MCU): one replay image per behavior for QEMU's microbit
# machine (Cortex-M0, ARMv6-M), plus `mcu_harness`, the harness with an idle controller (its own
# share of flash and RAM). Host build: bristle_mcu_record, which writes replay recordings.
if(BRISTLE_MCU)
  set(_mcu_behaviors harness:0 scripted:1 rendezvous_leader:2 follow_leader:3 circle:4 com_rendezvous:5)
  foreach(_entry ${_mcu_behaviors})
    string(REPLACE ":" ";" _pair ${_entry})
    list(GET _pair 0 _name)
    list(GET _pair 1 _id)
    set(_target mcu_${_name})
    add_executable(${_target} firmware/startup.cpp firmware/semihosting.cpp firmware/replay_main.cpp firmware/factory.cpp)
    set_target_properties(${_target} PROPERTIES SUFFIX ".elf")
    target_compile_definitions(${_target} PRIVATE BRISTLE_MCU_BEHAVIOR_ID=${_id} BRISTLE_MCU_BEHAVIOR="${_name}")
    target_link_libraries(${_target} PRIVATE bristle_behaviors)
    target_link_options(${_target} PRIVATE -T${CMAKE_CURRENT_SOURCE_DIR}/firmware/nrf51.ld -nostartfiles
                        -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/${_target}.map)
    set_target_properties(${_target} PROPERTIES LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/firmware/nrf51.ld)
    bristle_warnings(${_target})
  endforeach()
else()
  add_executable(bristle_mcu_record record/record_main.cpp)
  target_link_libraries(bristle_mcu_record PRIVATE bristle_scenarios bristle_metrics bristle_registry)
  bristle_warnings(bristle_mcu_record)
endif()
