/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file mpu_map.c
 * @brief The Teensy 4.1 image's memory map for the MPU (see mpu_map.h); pure data, also built
 *        into the host test of the map (firmware/armv7m/test/test_mpu.c).
 */
#include "mpu_map.h"

const mpu_map_region_t fw_mpu_map[FW_MPU_MAP_LEN] = {
    {0x00000000U, 32U, MPU_RASR_XN | MPU_RASR_AP_NONE | MPU_RASR_STRONGLY_ORDERED}, /* background */
    {0x00000000U, 17U, MPU_RASR_AP_RO | MPU_RASR_NORMAL_NOCACHE},                  /* ITCM 128 KiB */
    {0x20000000U, 18U, MPU_RASR_XN | MPU_RASR_AP_RW | MPU_RASR_NORMAL_NOCACHE},    /* DTCM 256 KiB */
    {0x20200000U, 20U, MPU_RASR_XN | MPU_RASR_AP_RW | MPU_RASR_NORMAL_WBWA},       /* OCRAM 1 MiB */
    {0x40000000U, 26U, MPU_RASR_XN | MPU_RASR_AP_RW | MPU_RASR_DEVICE},            /* peripherals 64 MiB */
    {0x60000000U, 24U, MPU_RASR_AP_RO | MPU_RASR_NORMAL_WBWA},                     /* flash 16 MiB */
};
