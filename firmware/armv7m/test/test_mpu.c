/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file test_mpu.c
 * @brief Host tests of the MPU region words (firmware/armv7m/mpu.c) against the ARMv7-M rules:
 *        SIZE = log2(size) - 1, base aligned to the size, sizes from 32 bytes, the region number
 *        below DREGION; the null-pointer trap is the highest region, at 0, 32 bytes, no access,
 *        execute-never; the memory map of the Teensy 4.1 image (firmware/teensy41/mpu_map.c):
 *        its words, and the access every place of the image gets under it.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "mpu.h"
#include "mpu_map.h"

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


/** RASR TEX (21..19), C (17), B (16), written out here independently of mpu.h. */
#define RASR_TEX(v) ((uint32_t)(v) << 19)
#define RASR_C (1U << 17)
#define RASR_B (1U << 16)

/** The Teensy 4.1 map's register words, region by region, on the RT1062's 16 regions: every one
 *  written out from the ARMv7-M ARM and the RT1062 memory map (after PJRC's configure_cache). */
static void test_teensy_map_words(void **state)
{
    (void)state;
    static const mpu_region_t expect[16] = {
        {0, 0x00000000U, RASR_XN(1) | RASR_AP(0) | RASR_SIZE(31) | 1U},                       /* background 4 GiB */
        {1, 0x00000000U, RASR_AP(7) | RASR_TEX(1) | RASR_SIZE(16) | 1U},                      /* ITCM 128 KiB, RO, exec */
        {2, 0x20000000U, RASR_XN(1) | RASR_AP(3) | RASR_TEX(1) | RASR_SIZE(17) | 1U},         /* DTCM 256 KiB */
        {3, 0x20200000U, RASR_XN(1) | RASR_AP(3) | RASR_TEX(1) | RASR_C | RASR_B | RASR_SIZE(19) | 1U}, /* OCRAM 1 MiB */
        {4, 0x40000000U, RASR_XN(1) | RASR_AP(3) | RASR_TEX(2) | RASR_SIZE(25) | 1U},         /* peripherals 64 MiB */
        {5, 0x60000000U, RASR_AP(7) | RASR_TEX(1) | RASR_C | RASR_B | RASR_SIZE(23) | 1U},    /* flash 16 MiB */
        {6, 0, 0}, {7, 0, 0}, {8, 0, 0}, {9, 0, 0}, {10, 0, 0}, {11, 0, 0}, {12, 0, 0}, {13, 0, 0}, {14, 0, 0},
        {15, 0x00000000U, 0x10000009U}, /* the null-pointer trap */
    };
    assert_int_equal(mpu_map_check(fw_mpu_map, FW_MPU_MAP_LEN, 16U), 0);
    for (uint32_t i = 0; i < 16U; i++) {
        mpu_region_t r = {0xDEADBEEFU, 0xDEADBEEFU, 0xDEADBEEFU};
        assert_int_equal(mpu_map_words(fw_mpu_map, FW_MPU_MAP_LEN, 16U, i, &r), 0);
        assert_int_equal(r.rnr, expect[i].rnr);
        assert_int_equal(r.rbar, expect[i].rbar);
        assert_int_equal(r.rasr, expect[i].rasr);
    }
    /* QEMU's 8 regions would hold it too (trap at 7) */
    assert_int_equal(mpu_map_check(fw_mpu_map, FW_MPU_MAP_LEN, 8U), 0);
    mpu_region_t r;
    assert_int_equal(mpu_map_words(fw_mpu_map, FW_MPU_MAP_LEN, 8U, 7U, &r), 0);
    assert_int_equal(r.rasr, 0x10000009U);
    /* but not an MPU with no room for the trap above the map */
    assert_int_equal(mpu_map_check(fw_mpu_map, FW_MPU_MAP_LEN, FW_MPU_MAP_LEN), -1);
    assert_int_equal(mpu_map_words(fw_mpu_map, FW_MPU_MAP_LEN, 16U, 16U, &r), -1);
    assert_int_equal(mpu_map_words(fw_mpu_map, FW_MPU_MAP_LEN, 16U, 0U, NULL), -1);
}

/** What every place of the image gets under the map: the access the MPU decides, address by
 *  address, at the edges of each memory. */
static void test_teensy_map_access(void **state)
{
    (void)state;
    const uint32_t none = RASR_XN(1) | RASR_AP(0);
    const struct {
        uint32_t address;
        int32_t region;
        uint32_t xn_ap; /* XN and AP bits expected */
    } at[] = {
        {0x00000000U, 15, none},               /* null pointer */
        {0x00000008U, 15, none},               /* a member of a null struct pointer */
        {0x0000001FU, 15, none},
        {0x00000020U, 1, RASR_AP(7)},          /* the first code word: read-only, executable */
        {0x0001FFFFU, 1, RASR_AP(7)},          /* the end of the 128 KiB ITCM */
        {0x00020000U, 0, none},                /* past it: the rest of the ITCM window */
        {0x00200000U, 0, none},                /* the boot ROM: not opened */
        {0x1FFFFFFCU, 0, none},                /* below DTCM: a stack run off its bottom */
        {0x20000000U, 2, RASR_XN(1) | RASR_AP(3)}, /* DTCM: data, never run */
        {0x2003FFFFU, 2, RASR_XN(1) | RASR_AP(3)},
        {0x20040000U, 0, none},                /* past the 256 KiB DTCM */
        {0x20200000U, 3, RASR_XN(1) | RASR_AP(3)}, /* OCRAM */
        {0x202FFFFFU, 3, RASR_XN(1) | RASR_AP(3)},
        {0x20300000U, 0, none},
        {0x3FFFFFFFU, 0, none},
        {0x400FC000U, 4, RASR_XN(1) | RASR_AP(3)}, /* CCM */
        {0x42004000U, 4, RASR_XN(1) | RASR_AP(3)}, /* GPIO7 */
        {0x44000000U, 0, none},
        {0x60000000U, 5, RASR_AP(7)},          /* the boot header */
        {0x60001400U, 5, RASR_AP(7)},          /* vectors and startup: run from flash */
        {0x607FFFFFU, 5, RASR_AP(7)},
        {0x61000000U, 0, none},
        {0x70000000U, 0, none},                /* FlexSPI2 (PSRAM): not opened */
        {0xFFFFFFFFU, 0, none},
    };
    for (uint32_t k = 0; k < sizeof at / sizeof at[0]; k++) {
        uint32_t attr = 0xFFFFFFFFU;
        assert_int_equal(mpu_map_lookup(fw_mpu_map, FW_MPU_MAP_LEN, 16U, at[k].address, &attr), at[k].region);
        assert_int_equal(attr & (RASR_XN(1) | RASR_AP(7)), at[k].xn_ap);
    }
    /* unhappy paths */
    uint32_t attr = 5U;
    assert_int_equal(mpu_map_lookup(fw_mpu_map, FW_MPU_MAP_LEN, 16U, 0U, NULL), -1);
    assert_int_equal(mpu_map_lookup(NULL, FW_MPU_MAP_LEN, 16U, 0U, &attr), -1);
    assert_int_equal(attr, 5U);
}

/** A map is refused without the closed background first, with a region outside the rules, with
 *  subregions disabled, or with no room for the trap. */
static void test_map_rules(void **state)
{
    (void)state;
    mpu_map_region_t m[3] = {
        {0U, 32U, MPU_RASR_XN | MPU_RASR_AP_NONE},
        {0x20000000U, 18U, MPU_RASR_XN | MPU_RASR_AP_RW},
        {0x60000000U, 24U, MPU_RASR_AP_RO},
    };
    assert_int_equal(mpu_map_check(m, 3U, 16U), 0);
    assert_int_equal(mpu_map_check(m, 3U, 4U), 0);
    assert_int_equal(mpu_map_check(m, 3U, 3U), -1);   /* the trap needs region 3 */
    assert_int_equal(mpu_map_check(m, 0U, 16U), -1);
    assert_int_equal(mpu_map_check(NULL, 3U, 16U), -1);
    assert_int_equal(mpu_map_check(m, 3U, 256U), -1);
    m[0].attributes = MPU_RASR_XN | MPU_RASR_AP_RW; /* an open background */
    assert_int_equal(mpu_map_check(m, 3U, 16U), -1);
    m[0].attributes = MPU_RASR_AP_NONE; /* executable background */
    assert_int_equal(mpu_map_check(m, 3U, 16U), -1);
    m[0].attributes = MPU_RASR_XN | MPU_RASR_AP_NONE;
    m[0].size_log2 = 31U; /* half the address space */
    assert_int_equal(mpu_map_check(m, 3U, 16U), -1);
    m[0].size_log2 = 32U;
    m[1].base = 0x20010000U; /* not aligned to its 256 KiB */
    assert_int_equal(mpu_map_check(m, 3U, 16U), -1);
    m[1].base = 0x20000000U;
    m[2].attributes = MPU_RASR_AP_RO | 0x0100U; /* a subregion disabled */
    assert_int_equal(mpu_map_check(m, 3U, 16U), -1);
    mpu_region_t r = {1U, 2U, 3U};
    assert_int_equal(mpu_map_words(m, 3U, 16U, 1U, &r), -1);
    assert_int_equal(r.rnr, 1U);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_null_trap),
        cmocka_unit_test(test_region_rules),
        cmocka_unit_test(test_teensy_map_words),
        cmocka_unit_test(test_teensy_map_access),
        cmocka_unit_test(test_map_rules),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
