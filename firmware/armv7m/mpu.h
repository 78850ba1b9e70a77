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
/** @brief RASR AP field value 3: read and write, privileged and unprivileged. */
#define MPU_RASR_AP_RW (0x03000000U)
/** @brief RASR AP field value 7: read-only, privileged and unprivileged. */
#define MPU_RASR_AP_RO (0x07000000U)
/** @brief RASR TEX 000, C 0, B 0: strongly ordered (no speculative access: the background's type). */
#define MPU_RASR_STRONGLY_ORDERED (0x00000000U)
/** @brief RASR TEX 001, C 0, B 0: normal memory, not cacheable (the tightly coupled memories). */
#define MPU_RASR_NORMAL_NOCACHE (0x00080000U)
/** @brief RASR TEX 001, C 1, B 1: normal memory, write-back write-allocate (OCRAM, flash). */
#define MPU_RASR_NORMAL_WBWA (0x000B0000U)
/** @brief RASR TEX 010, C 0, B 0: device, not shareable (peripherals). */
#define MPU_RASR_DEVICE (0x00100000U)
/** @brief log2 of the 4 GiB address space: the size of a background region. */
#define MPU_SIZE_LOG2_4G (32U)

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

/** @brief One region of a memory map (mpu_enable_map): base, size and RASR attributes. */
typedef struct {
    uint32_t base;       /**< Base address, aligned to the size. */
    uint32_t size_log2;  /**< log2 of the size in bytes, 5..32. */
    uint32_t attributes; /**< RASR bits 31..8: XN, AP, TEX, S, C, B (SRD 0). */
} mpu_map_region_t;

/**
 * @brief Check a memory map (pure): 1..dregion - 1 regions (the null-pointer trap takes the
 *        highest number), region 0 the background (base 0, 4 GiB, no access, execute-never,
 *        strongly ordered, so that every address no other region opens faults, speculative reads
 *        included), and every region valid by the ARMv7-M rules (mpu_region_words).
 * @param[in] map the regions, region number = index; a higher number decides where they overlap.
 * @param[in] n number of regions.
 * @param[in] dregion MPU_TYPE.DREGION.
 * @return 0, or -1 (map NULL, n out of range, no background at 0 or a region outside the rules).
 */
int32_t mpu_map_check(const mpu_map_region_t *map, uint32_t n, uint32_t dregion);

/**
 * @brief The register words of region number `region` when a checked map is programmed (pure):
 *        below n the map's region, dregion - 1 the null-pointer trap, any other number disabled
 *        (RBAR and RASR 0).
 * @param[in] map the map (mpu_map_check passes it).
 * @param[in] n number of regions of the map.
 * @param[in] dregion MPU_TYPE.DREGION.
 * @param[in] region region number, below dregion.
 * @param[out] out the words; untouched on an error.
 * @return 0, or -1 (the map fails mpu_map_check, region out of range, out NULL).
 */
int32_t mpu_map_words(const mpu_map_region_t *map, uint32_t n, uint32_t dregion, uint32_t region, mpu_region_t *out);

/**
 * @brief The RASR attributes an address gets under a checked map and the trap (pure): those of
 *        the highest-numbered enabled region that covers it, as the MPU decides.
 * @param[in] map the map.
 * @param[in] n number of regions of the map.
 * @param[in] dregion MPU_TYPE.DREGION.
 * @param[in] address the address.
 * @param[out] attributes RASR bits 31..8 of the deciding region.
 * @return the deciding region's number, or -1 (the map fails mpu_map_check, attributes NULL).
 */
int32_t mpu_map_lookup(const mpu_map_region_t *map, uint32_t n, uint32_t dregion, uint32_t address, uint32_t *attributes);

/**
 * @brief Program a memory map with the null-pointer trap above it and enable the MPU without the
 *        default memory map (PRIVDEFENA 0: the map's background decides every address no region
 *        opens; HFNMIENA 0: fault handlers run without the MPU) and the MemManage fault. Regions
 *        the map and the trap do not use are disabled. Every region is read back. Call once the
 *        vector table is elsewhere than address 0 (VTOR), after the code is in place; the code
 *        that runs, the stack and every register the image touches must lie in the map's regions.
 *        The private peripheral bus (SCB, NVIC, MPU, DWT at 0xE0000000) is outside the MPU's
 *        reach (ARMv7-M ARM B3.5.1).
 * @param[in] map the map (mpu_map_check).
 * @param[in] n number of regions.
 * @return 0 when the MPU is enabled with the map and the trap (read back); -1 without an MPU or
 *         for a map that fails mpu_map_check (the MPU is left untouched), or a read-back that differs.
 */
int32_t mpu_enable_map(const mpu_map_region_t *map, uint32_t n);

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
