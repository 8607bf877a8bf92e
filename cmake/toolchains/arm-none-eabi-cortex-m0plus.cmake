# SPDX-License-Identifier: MIT
# Cross toolchain for an ARM Cortex-M0+ (ARMv6-M, Thumb, no FPU): Debian's gcc-arm-none-eabi
# with newlib-nano and libstdc++-arm-none-eabi-newlib (scripts/packages-mcu.txt). Used by the
# `mcu` preset; only the controller API, the behaviors and the replay firmware build with it.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)

find_program(BRISTLE_ARM_GCC arm-none-eabi-gcc)
find_program(BRISTLE_ARM_GXX arm-none-eabi-g++)
if(NOT BRISTLE_ARM_GCC OR NOT BRISTLE_ARM_GXX)
  message(FATAL_ERROR "arm-none-eabi-gcc/g++ not found: run `bash scripts/setup mcu` (installs scripts/packages-mcu.txt)")
endif()
set(CMAKE_C_COMPILER ${BRISTLE_ARM_GCC})
set(CMAKE_CXX_COMPILER ${BRISTLE_ARM_GXX})
set(CMAKE_ASM_COMPILER ${BRISTLE_ARM_GCC})
# No operating system to link test programs against: CMake's compiler checks build a static library.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

# -ffunction-sections/-fdata-sections with --gc-sections keep only the code an image reaches.
set(_bristle_mcu_flags "-mcpu=cortex-m0plus -mthumb -mfloat-abi=soft -ffunction-sections -fdata-sections")
set(CMAKE_C_FLAGS_INIT "${_bristle_mcu_flags}")
set(CMAKE_CXX_FLAGS_INIT "${_bristle_mcu_flags}")
set(CMAKE_ASM_FLAGS_INIT "${_bristle_mcu_flags}")
set(CMAKE_EXE_LINKER_FLAGS_INIT "--specs=nano.specs -Wl,--gc-sections")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
