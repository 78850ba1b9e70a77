/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file mpu_map.h
 * @brief The Teensy 4.1 image's memory map for the MPU (firmware/armv7m/mpu.h, mpu_enable_map):
 *        a no-access, execute-never background over the whole address space and a region for
 *        each memory the image uses, after PJRC's core (cores/teensy4/startup.c,
 *        configure_cache), with the null-pointer trap above them all.
 */
#ifndef FW_MPU_MAP_H
#define FW_MPU_MAP_H

#include "mpu.h"

/** @brief Regions of the map (region numbers 0..FW_MPU_MAP_LEN - 1; the trap is number 15). */
#define FW_MPU_MAP_LEN (6U)

/**
 * @brief The map, region number = index (a higher number decides where regions overlap):
 *        0 background, 4 GiB from 0: no access, execute-never, strongly ordered;
 *        1 ITCM, 128 KiB from 0x00000000 (the startup's FlexRAM split): code and read-only data,
 *          read-only and executable (the startup copied them before the MPU is on; nothing
 *          writes code afterwards), normal, not cacheable;
 *        2 DTCM, 256 KiB from 0x20000000: stack, data and bss, read-write, execute-never (the
 *          linker script puts the stack first: it grows down, so an overflow runs below
 *          0x20000000 into the background and faults instead of overwriting data);
 *        3 OCRAM, 1 MiB from 0x20200000 (OCRAM2 and FlexRAM's OCRAM part): read-write,
 *          execute-never, normal write-back (unused by the image today; PJRC's core opens it);
 *        4 peripherals, 64 MiB from 0x40000000 (AIPS-1..4, GPIO6..9): read-write,
 *          execute-never, device;
 *        5 FlexSPI NOR flash, 16 MiB from 0x60000000: read-only and executable (the boot header,
 *          the vectors and the startup run there; the initial data are copied from it).
 *        Left no-access by the background, unlike PJRC's core: the boot ROM (0x00200000; the
 *        image calls none of its functions) and FlexSPI2 (0x70000000; the Teensy 4.1's optional
 *        PSRAM, not used). The private peripheral bus (0xE0000000: SCB, NVIC, MPU, DWT) is
 *        outside the MPU's reach.
 */
extern const mpu_map_region_t fw_mpu_map[FW_MPU_MAP_LEN];

#endif
