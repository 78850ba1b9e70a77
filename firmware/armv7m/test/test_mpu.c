/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file test_mpu.c
 * @brief Host tests of the MPU region words (firmware/armv7m/mpu.c) against the ARMv7-M rules:
 *        SIZE = log2(size) - 1, base aligned to the size, sizes from 32 bytes, the region number
 *        below DREGION; the null-pointer trap is the highest region, at 0, 32 bytes, no access,
 *        execute-never.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "mpu.h"

/** RASR fields of the ARMv7-M ARM (B3.5.9), written out here independently of mpu.h. */
#define RASR_XN(v) ((uint32_t)(v) << 28)
#define RASR_AP(v) ((uint32_t)(v) << 24)
#define RASR_SIZE(v) ((uint32_t)(v) << 1)

static void test_null_trap(void **state)
{
    (void)state;
    mpu_region_t r;
    /* the i.MX RT1062's Cortex-M7 has 16 regions, QEMU's 8: the trap is the last one */
    for (uint32_t dregion = 1; dregion <= 16; dregion++) {
        r.rnr = r.rbar = r.rasr = 0xDEADBEEFU;
        assert_int_equal(mpu_null_trap_region(dregion, &r), 0);
        assert_int_equal(r.rnr, dregion - 1U);
        assert_int_equal(r.rbar, 0U);
        /* XN, AP 000 (no access), TEX/S/C/B 0, no subregion disabled, SIZE 4 (32 = 2^(4+1)), enabled */
        assert_int_equal(r.rasr, RASR_XN(1) | RASR_AP(0) | RASR_SIZE(4) | 1U);
        assert_int_equal(r.rasr, 0x10000009U);
    }
    assert_int_equal(MPU_NULL_TRAP_BYTES, 1U << (((r.rasr >> 1) & 0x1FU) + 1U));
    /* no MPU, no output buffer */
    r.rasr = 7U;
    assert_int_equal(mpu_null_trap_region(0U, &r), -1);
    assert_int_equal(r.rasr, 7U);
    assert_int_equal(mpu_null_trap_region(16U, NULL), -1);
}

static void test_region_rules(void **state)
{
    (void)state;
    mpu_region_t r;
    /* SIZE = log2(size) - 1 for every size from 32 bytes to 4 GiB, at a base aligned to it */
    for (uint32_t k = 5; k <= 32; k++) {
        /* an arbitrary address with its bits below log2(size) cleared */
        const uint32_t aligned = (k < 32U) ? (0xA5A5A5A5U & ~((1U << k) - 1U)) : 0U;
        assert_int_equal(mpu_region_words(16, 3, aligned, k, RASR_AP(3), &r), 0);
        assert_int_equal(r.rnr, 3U);
        assert_int_equal(r.rbar, aligned);
        assert_int_equal((r.rasr >> 1) & 0x1FU, k - 1U);
        assert_int_equal(r.rasr & 1U, 1U);
        assert_int_equal(r.rasr & 0xFFFFFF00U, RASR_AP(3));
        /* a base off the size's alignment is refused (for k = 32 any base but 0) */
        const uint32_t off = (k < 32U) ? (aligned | (1U << (k - 1U))) : 0x20U;
        r.rnr = 99U;
        assert_int_equal(mpu_region_words(16, 3, off, k, 0U, &r), -1);
        assert_int_equal(r.rnr, 99U);
    }
    /* 128 KiB ITCM region at 0, as a larger region under the trap */
    assert_int_equal(mpu_region_words(16, 0, 0U, 17, RASR_AP(3), &r), 0);
    assert_int_equal(r.rasr, RASR_AP(3) | RASR_SIZE(16) | 1U);
    /* sizes below 32 bytes or above 4 GiB, region numbers at or above DREGION, bad DREGION,
     * attribute bits in the SIZE/ENABLE byte, NULL output */
    assert_int_equal(mpu_region_words(16, 0, 0U, 4, 0U, &r), -1);
    assert_int_equal(mpu_region_words(16, 0, 0U, 33, 0U, &r), -1);
    assert_int_equal(mpu_region_words(16, 16, 0U, 5, 0U, &r), -1);
    assert_int_equal(mpu_region_words(8, 8, 0U, 5, 0U, &r), -1);
    assert_int_equal(mpu_region_words(0, 0, 0U, 5, 0U, &r), -1);
    assert_int_equal(mpu_region_words(256, 0, 0U, 5, 0U, &r), -1);
    assert_int_equal(mpu_region_words(16, 0, 0U, 5, 0x01U, &r), -1);
    assert_int_equal(mpu_region_words(16, 0, 0U, 5, 0x100U, &r), 0); /* SRD bit 0: allowed */
    assert_int_equal(mpu_region_words(16, 0, 0U, 5, 0U, NULL), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_null_trap),
        cmocka_unit_test(test_region_rules),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
