/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file mpu.h
 * @brief The ARMv7-M MPU (ARMv7-M ARM B3.5) of the Cortex-M7 images (mpu.c: the region words,
 *        pure; mpu_enable.c: the registers): a null-pointer trap, a
 *        no-access, execute-never region over the 32 bytes at address 0, with the default memory
 *        map as the background for every other address (MPU_CTRL.PRIVDEFENA: the images run
 *        privileged). Shared by the Teensy 4.1 image (code in ITCM from 0x00000020; the linker
 *        script leaves the first 32 bytes empty) and the QEMU mps2-an500 test image.
 *
 * Region rules (ARMv7-M ARM B3.5.8, B3.5.9): sizes are powers of two from 32 bytes, the RASR
 * SIZE field is log2(size) - 1, the base is aligned to the size, and where regions overlap the
 * highest region number decides: the trap is the highest region the MPU has (MPU_TYPE.DREGION - 1),
 * so no other region can open the first 32 bytes again.
 */
#ifndef FW_MPU_H
#define FW_MPU_H

#include <stdint.h>

/** @brief Size of the null-pointer trap, bytes (the smallest MPU region). */
/* cppcheck-suppress misra-c2012-2.5 ; MISRA.md D10: used by the QEMU trap image and the host test */
#define MPU_NULL_TRAP_BYTES (32U)
/** @brief RASR XN bit (28): no instruction fetch. */
#define MPU_RASR_XN (0x10000000U)
/** @brief RASR AP field (bits 26..24) value 0: no access, privileged or not. */
#define MPU_RASR_AP_NONE (0x00000000U)
/** @brief RASR ENABLE bit (0). */
#define MPU_RASR_ENABLE (0x00000001U)
/** @brief MPU_CTRL ENABLE bit (0). */
#define MPU_CTRL_ENABLE (0x00000001U)
/** @brief MPU_CTRL PRIVDEFENA bit (2): the default memory map for privileged accesses no region covers. */
#define MPU_CTRL_PRIVDEFENA (0x00000004U)

/** @brief The words that program one region: MPU_RNR, MPU_RBAR (VALID 0: the region is RNR's), MPU_RASR. */
typedef struct {
    uint32_t rnr;  /**< Region number. */
    uint32_t rbar; /**< Base address (bits 31..5). */
    uint32_t rasr; /**< Attributes, SIZE (bits 5..1) and ENABLE. */
} mpu_region_t;

/**
 * @brief The register words of a region (pure; no register access).
 * @param[in] dregion number of regions of the MPU (MPU_TYPE.DREGION), 1..255.
 * @param[in] region region number, below dregion.
 * @param[in] base base address, aligned to the size.
 * @param[in] size_log2 log2 of the size in bytes, 5 (32 B) .. 32 (4 GiB).
 * @param[in] attributes RASR bits 31..8 (XN, AP, TEX, S, C, B, SRD); the other bits must be 0.
 * @param[out] out the words; untouched on an error.
 * @return 0, or -1 for an argument outside these rules (or out NULL).
 */
int32_t mpu_region_words(uint32_t dregion, uint32_t region, uint32_t base, uint32_t size_log2, uint32_t attributes,
                         mpu_region_t *out);

/**
 * @brief The null-pointer trap region (pure): region dregion - 1, base 0, 32 bytes, no access,
 *        execute-never (RASR 0x10000009).
 * @param[in] dregion MPU_TYPE.DREGION (16 on the i.MX RT1062's Cortex-M7, 8 in QEMU's).
 * @param[out] out the words.
 * @return 0, or -1 when there is no MPU (dregion 0) or out is NULL.
 */
int32_t mpu_null_trap_region(uint32_t dregion, mpu_region_t *out);

/**
 * @brief Program the null-pointer trap and enable the MPU with the default memory map as the
 *        background (PRIVDEFENA; HFNMIENA 0: fault handlers run without the MPU) and the
 *        MemManage fault (SCB_SHCSR.MEMFAULTENA): a load, store or branch to 0x00000000..0x1F then
 *        raises MemManage with MMFAR the address. Regions programmed before are kept. Call once
 *        the vector table is elsewhere than address 0 (VTOR), after the code is in place.
 * @return 0 when the MPU is enabled with the trap (read back), -1 without an MPU.
 */
int32_t mpu_enable_null_trap(void);

#endif
