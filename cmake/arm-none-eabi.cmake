# SPDX-License-Identifier: Apache-2.0
# Shared part of the arm-none-eabi toolchain files (arm-none-eabi-m7.cmake, arm-none-eabi-m4f.cmake):
# the including file sets IMCBF_ARM_CPU_FLAGS (core, FPU, float ABI) first.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_AR arm-none-eabi-ar)
set(CMAKE_RANLIB arm-none-eabi-ranlib)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)
set(CMAKE_C_FLAGS_INIT "${IMCBF_ARM_CPU_FLAGS} -mthumb -ffunction-sections -fdata-sections -fno-math-errno")
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
