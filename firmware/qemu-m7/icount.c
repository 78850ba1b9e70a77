/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file icount.c
 * @brief SysTick-based instruction counter for QEMU -icount shift=0,sleep=off (see icount.h).
 */
#include "icount.h"

/* Armv7-M SysTick (System Control Space): SYST_CSR, SYST_RVR, SYST_CVR. */
#define SYST_CSR (*(volatile uint32_t *)0xE000E010UL)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014UL)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018UL)
#define SYST_CSR_ENABLE (1UL << 0)
#define SYST_CSR_CLKSOURCE_CPU (1UL << 2)
#define SYST_MAX (0x00FFFFFFUL)

static uint32_t last_cvr;
static uint32_t ticks;

void icount_init(void)
{
    SYST_CSR = 0U;
    SYST_RVR = SYST_MAX;
    SYST_CVR = 0U; /* any write clears the counter; it reloads on the next tick */
    SYST_CSR = SYST_CSR_ENABLE | SYST_CSR_CLKSOURCE_CPU;
    last_cvr = SYST_CVR;
    ticks = 0U;
}

uint32_t icount_now(void)
{
    const uint32_t cvr = SYST_CVR & SYST_MAX;
    /* down-counter: elapsed ticks since the last read, modulo the 24-bit period */
    ticks += (last_cvr - cvr) & SYST_MAX;
    last_cvr = cvr;
    return ticks * ICOUNT_PER_TICK;
}

uint32_t icount_calibrate(uint32_t iterations)
{
    uint32_t n = (iterations > 0U) ? iterations : 1U;
    const uint32_t t0 = icount_now();
    __asm__ volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(n) : : "cc");
    return icount_now() - t0;
}
