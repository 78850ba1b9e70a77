# SPDX-License-Identifier: Apache-2.0
# Toolchain file: Cortex-M4F, single-precision FPU only (FPv4-SP-D16), hard float ABI. Every double
# operation is a libgcc soft-float call here: build the library with IMCBF_USE_FLOAT (the qemu-m4f
# preset does, and its images fail to link if a double-precision helper is pulled in).
set(CMAKE_SYSTEM_PROCESSOR cortex-m4)
set(IMCBF_ARM_CPU_FLAGS "-mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi.cmake)
