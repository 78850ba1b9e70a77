/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file clock.c
 * @brief 600 MHz core clock (RM chapter 14, CCM, and chapter 13, CCM_ANALOG) and the DWT cycle
 *        counter of the Teensy 4.1 image.
 */
#include "clock.h"

#include "imxrt1062.h"

#define WAIT_LIMIT (10000000UL) /* bounded waits: far longer than any lock or handshake */

/* bounded waits; 1 when the condition came true */
static uint32_t wait_set(volatile const uint32_t *reg, uint32_t mask)
{
    uint32_t n;
    for (n = 0U; (n < WAIT_LIMIT) && ((*reg & mask) == 0U); n++) {
    }
    return ((*reg & mask) != 0U) ? 1U : 0U;
}

static uint32_t wait_clear(volatile const uint32_t *reg, uint32_t mask)
{
    uint32_t n;
    for (n = 0U; (n < WAIT_LIMIT) && ((*reg & mask) != 0U); n++) {
    }
    return ((*reg & mask) == 0U) ? 1U : 0U;
}

int32_t clock_init_600mhz(void)
{
    uint32_t ok;
    /* 1. DCDC clock gate on, then VDD_SOC to 1.25 V for 600 MHz (DCDC_REG3.TRG = 18), wait
          DCDC_REG0.STS_DC_OK; without it the clock is not raised */
    CCM_CCGR6 |= CCM_CCGR6_DCDC;
    DCDC_REG3 = (DCDC_REG3 & ~0x1FUL) | 18UL;
    ok = wait_set(&DCDC_REG0, 1UL << 31);
    if (ok != 0U) {
        /* 2. run the core from the 24 MHz oscillator while PLL1 changes: CBCMR.PERIPH_CLK2_SEL = 1
              (wait PERIPH2_CLK_SEL_BUSY), CBCDR.PERIPH_CLK_SEL = 1 (wait PERIPH_CLK_SEL_BUSY) */
        CCM_CBCMR = (CCM_CBCMR & ~(3UL << 12)) | (1UL << 12);
        ok &= wait_clear(&CCM_CDHIPR, CCM_CDHIPR_PERIPH2_CLK_SEL_BUSY);
        CCM_CBCDR |= (1UL << 25);
        ok &= wait_clear(&CCM_CDHIPR, CCM_CDHIPR_PERIPH_CLK_SEL_BUSY);
    }
    if (ok != 0U) {
        /* 3. ARM PLL to 1200 MHz, bypassed while it is reprogrammed: power down, then enable with
              DIV_SELECT 100 (24 MHz x 100 / 2), wait LOCK, then leave bypass */
        CCM_ANALOG_PLL_ARM = PLL_ARM_BYPASS | PLL_ARM_POWERDOWN;
        CCM_ANALOG_PLL_ARM = PLL_ARM_BYPASS | PLL_ARM_ENABLE | 100UL;
        ok = wait_set(&CCM_ANALOG_PLL_ARM, PLL_ARM_LOCK);
    }
    if (ok != 0U) {
        CCM_ANALOG_PLL_ARM = PLL_ARM_ENABLE | 100UL;
        /* 4. ARM_PODF = 1 (divide by 2): 600 MHz; AHB_PODF = 0 (core = AHB = 600 MHz), IPG_PODF = 3 (150 MHz) */
        CCM_CACRR = 1UL;
        ok &= wait_clear(&CCM_CDHIPR, 1UL << 16);
        CCM_CBCDR = (CCM_CBCDR & ~((7UL << 10) | (3UL << 8))) | (3UL << 8);
        ok &= wait_clear(&CCM_CDHIPR, 1UL << 1);
    }
    if (ok != 0U) {
        /* 5. back to PLL1: CBCMR.PRE_PERIPH_CLK_SEL = 3 (PLL1 / ARM_PODF), CBCDR.PERIPH_CLK_SEL = 0 */
        CCM_CBCMR = (CCM_CBCMR & ~(3UL << 18)) | (3UL << 18);
        CCM_CBCDR &= ~(1UL << 25);
        ok = wait_clear(&CCM_CDHIPR, CCM_CDHIPR_PERIPH_CLK_SEL_BUSY);
    }
    /* UART clock root: the 24 MHz oscillator, no division (CSCDR1.UART_CLK_SEL = 1, UART_CLK_PODF = 0) */
    CCM_CSCDR1 = (CCM_CSCDR1 & ~0x7FUL) | (1UL << 6);
    return (ok != 0U) ? 0 : -1;
}

static uint32_t last_cycles;
static uint64_t cycles_hi;

void clock_dwt_init(void)
{
    DEMCR |= DEMCR_TRCENA;
    DWT_LAR = DWT_LAR_KEY;
    DWT_CYCCNT = 0U;
    DWT_CTRL |= DWT_CTRL_CYCCNTENA;
    last_cycles = 0U;
    cycles_hi = 0U;
}

uint32_t clock_cycles(void)
{
    return DWT_CYCCNT;
}

uint32_t clock_now_us(void)
{
    const uint32_t c = DWT_CYCCNT;
    if (c < last_cycles) {
        cycles_hi += (1ULL << 32);
    }
    last_cycles = c;
    return (uint32_t)((cycles_hi + c) / CLOCK_CORE_MHZ);
}
