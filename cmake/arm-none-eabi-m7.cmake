# SPDX-License-Identifier: Apache-2.0
# Toolchain file: Cortex-M7 with double-precision FPU (FPv5-D16), hard float ABI.
set(CMAKE_SYSTEM_PROCESSOR cortex-m7)
set(IMCBF_ARM_CPU_FLAGS "-mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard")
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi.cmake)
