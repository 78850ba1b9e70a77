/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file mpu.c
 * @brief The region words of the ARMv7-M MPU (see mpu.h): pure functions, built for the images
 *        and for the host test.
 */
#include "mpu.h"

#include <stddef.h>

#define MPU_SIZE_LOG2_MIN (5U)
#define MPU_SIZE_LOG2_MAX (32U)

int32_t mpu_region_words(uint32_t dregion, uint32_t region, uint32_t base, uint32_t size_log2, uint32_t attributes,
                         mpu_region_t *out)
{
    int32_t rc = -1;
    const uint32_t valid = ((out != NULL) && (dregion >= 1U) && (dregion <= 255U) && (region < dregion) &&
                            (size_log2 >= MPU_SIZE_LOG2_MIN) && (size_log2 <= MPU_SIZE_LOG2_MAX) &&
                            ((attributes & 0xFFU) == 0U)) ? 1U : 0U;
    if (valid != 0U) {
        const uint32_t one = 1U;
        /* the base is aligned to the size: its bits below log2(size) are 0 (for 4 GiB, all) */
        const uint32_t low = (size_log2 < 32U) ? ((one << size_log2) - 1U) : 0xFFFFFFFFU;
        if ((base & low) == 0U) {
            out->rnr = region;
            out->rbar = base;
            out->rasr = attributes | ((size_log2 - 1U) << 1) | MPU_RASR_ENABLE;
            rc = 0;
        }
    }
    return rc;
}

int32_t mpu_null_trap_region(uint32_t dregion, mpu_region_t *out)
{
    int32_t rc = -1;
    if (dregion >= 1U) {
        rc = mpu_region_words(dregion, dregion - 1U, 0U, MPU_SIZE_LOG2_MIN, MPU_RASR_XN | MPU_RASR_AP_NONE, out);
    }
    return rc;
}
