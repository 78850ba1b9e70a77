/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file mpu_enable.c
 * @brief Programming the null-pointer trap into the MPU (see mpu.h); target images only.
 */
#include "mpu.h"

/* ARMv7-M ARM B3.5 (MPU) and B3.2 (System Control Block) */
#define MPU_REG(addr) (*(volatile uint32_t *)(addr))
#define MPU_TYPE MPU_REG(0xE000ED90UL) /* DREGION bits 15..8 */
#define MPU_CTRL MPU_REG(0xE000ED94UL)
#define MPU_RNR MPU_REG(0xE000ED98UL)
#define MPU_RBAR MPU_REG(0xE000ED9CUL)
#define MPU_RASR MPU_REG(0xE000EDA0UL)
#define SCB_SHCSR MPU_REG(0xE000ED24UL)
#define SCB_SHCSR_MEMFAULTENA (0x00010000U) /* bit 16 */

int32_t mpu_enable_null_trap(void)
{
    mpu_region_t r;
    int32_t rc = mpu_null_trap_region((MPU_TYPE >> 8) & 0xFFU, &r);
    if (rc == 0) {
        __asm__ volatile("dmb" ::: "memory");
        MPU_CTRL = 0U; /* regions are changed with the MPU off; the others keep their words */
        MPU_RNR = r.rnr;
        MPU_RBAR = r.rbar;
        MPU_RASR = r.rasr;
        SCB_SHCSR |= SCB_SHCSR_MEMFAULTENA;
        MPU_CTRL = MPU_CTRL_PRIVDEFENA | MPU_CTRL_ENABLE;
        __asm__ volatile("dsb\n\tisb" ::: "memory");
        /* read back (RBAR bits 3..0 read as the RNR region number) */
        MPU_RNR = r.rnr;
        if (((MPU_RBAR & ~0x1FU) != r.rbar) || (MPU_RASR != r.rasr) || ((MPU_CTRL & MPU_CTRL_ENABLE) == 0U)) {
            rc = -1;
        }
    }
    return rc;
}

int32_t mpu_enable_map(const mpu_map_region_t *map, uint32_t n)
{
    const uint32_t dregion = (MPU_TYPE >> 8) & 0xFFU;
    int32_t rc = mpu_map_check(map, n, dregion);
    if (rc == 0) {
        uint32_t i;
        __asm__ volatile("dmb" ::: "memory");
        MPU_CTRL = 0U; /* regions are changed with the MPU off */
        /* dregion <= 255: every region, the map's, the trap and the unused ones (disabled) */
        for (i = 0U; i < dregion; i++) {
            mpu_region_t r;
            (void)mpu_map_words(map, n, dregion, i, &r); /* the map passed mpu_map_check */
            MPU_RNR = r.rnr;
            MPU_RBAR = r.rbar;
            MPU_RASR = r.rasr;
        }
        SCB_SHCSR |= SCB_SHCSR_MEMFAULTENA;
        MPU_CTRL = MPU_CTRL_ENABLE; /* no PRIVDEFENA: the map's background decides */
        __asm__ volatile("dsb\n\tisb" ::: "memory");
        /* read back (RBAR bits 3..0 read as the RNR region number) */
        for (i = 0U; i < dregion; i++) {
            mpu_region_t r;
            (void)mpu_map_words(map, n, dregion, i, &r);
            MPU_RNR = i;
            if (((MPU_RBAR & ~0x1FU) != r.rbar) || (MPU_RASR != r.rasr)) {
                rc = -1;
            }
        }
        if ((MPU_CTRL & (MPU_CTRL_ENABLE | MPU_CTRL_PRIVDEFENA)) != MPU_CTRL_ENABLE) {
            rc = -1;
        }
    }
    return rc;
}
