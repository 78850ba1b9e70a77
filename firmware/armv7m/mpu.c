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

int32_t mpu_map_check(const mpu_map_region_t *map, uint32_t n, uint32_t dregion)
{
    int32_t rc = -1;
    if ((map != NULL) && (n >= 1U) && (dregion >= 2U) && (dregion <= 255U) && (n < dregion)) {
        uint32_t i;
        mpu_region_t r;
        if ((map[0].base == 0U) && (map[0].size_log2 == MPU_SIZE_LOG2_4G) &&
            (map[0].attributes == (MPU_RASR_XN | MPU_RASR_AP_NONE | MPU_RASR_STRONGLY_ORDERED))) {
            rc = 0;
        }
        /* n < dregion <= 255 */
        for (i = 0U; (i < n) && (rc == 0); i++) {
            rc = mpu_region_words(dregion, i, map[i].base, map[i].size_log2, map[i].attributes, &r);
            /* subregions stay enabled: a region covers all of its size */
            if ((map[i].attributes & 0x0000FF00U) != 0U) {
                rc = -1;
            }
        }
    }
    return rc;
}

int32_t mpu_map_words(const mpu_map_region_t *map, uint32_t n, uint32_t dregion, uint32_t region, mpu_region_t *out)
{
    int32_t rc = -1;
    if ((out != NULL) && (mpu_map_check(map, n, dregion) == 0) && (region < dregion)) {
        if (region < n) {
            rc = mpu_region_words(dregion, region, map[region].base, map[region].size_log2, map[region].attributes, out);
        } else if (region == (dregion - 1U)) {
            rc = mpu_null_trap_region(dregion, out);
        } else {
            out->rnr = region;
            out->rbar = 0U;
            out->rasr = 0U; /* disabled */
            rc = 0;
        }
    }
    return rc;
}

int32_t mpu_map_lookup(const mpu_map_region_t *map, uint32_t n, uint32_t dregion, uint32_t address, uint32_t *attributes)
{
    int32_t found = -1;
    if ((attributes != NULL) && (mpu_map_check(map, n, dregion) == 0)) {
        uint32_t i;
        /* dregion <= 255 regions, the highest number first */
        for (i = dregion; (i > 0U) && (found < 0); i--) {
            mpu_region_t r;
            if ((mpu_map_words(map, n, dregion, i - 1U, &r) == 0) && ((r.rasr & MPU_RASR_ENABLE) != 0U)) {
                const uint32_t one = 1U;
                const uint32_t size_log2 = ((r.rasr >> 1) & 0x1FU) + 1U;
                const uint32_t mask = (size_log2 < 32U) ? ~((one << size_log2) - 1U) : 0U;
                if ((address & mask) == r.rbar) {
                    const uint32_t region = i - 1U; /* below dregion <= 255 */
                    *attributes = r.rasr & 0xFFFFFF00U;
                    found = (int32_t)region;
                }
            }
        }
    }
    return found;
}
