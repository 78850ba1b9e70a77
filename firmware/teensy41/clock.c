/**
 * @file clock.c
 * @brief 600 MHz core clock (RM chapter 14, CCM, and chapter 13, CCM_ANALOG) and the DWT cycle
 *        counter of the Teensy 4.1 image.
 */
#include "clock.h"

#include "imxrt1062.h"

#define WAIT_LIMIT (10000000UL) /* bounded waits: far longer than any lock or handshake */

static void wait_set(volatile const uint32_t *reg, uint32_t mask)
{
    uint32_t n;
    for (n = 0U; (n < WAIT_LIMIT) && ((*reg & mask) == 0U); n++) {
    }
}

static void wait_clear(volatile const uint32_t *reg, uint32_t mask)
{
    uint32_t n;
    for (n = 0U; (n < WAIT_LIMIT) && ((*reg & mask) != 0U); n++) {
    }
}

void clock_init_600mhz(void)
{
    /* 1. VDD_SOC to 1.25 V for 600 MHz (DCDC_REG3.TRG = 18), wait DCDC_REG0.STS_DC_OK */
    DCDC_REG3 = (DCDC_REG3 & ~0x1FUL) | 18UL;
    wait_set(&DCDC_REG0, 1UL << 31);
    /* 2. run the core from the 24 MHz oscillator while PLL1 changes: CBCMR.PERIPH_CLK2_SEL = 1,
          CBCDR.PERIPH_CLK_SEL = 1, wait CDHIPR.PERIPH_CLK_SEL_BUSY */
    CCM_CBCMR = (CCM_CBCMR & ~(3UL << 12)) | (1UL << 12);
    CCM_CBCDR |= (1UL << 25);
    wait_clear(&CCM_CDHIPR, 1UL << 5);
    /* 3. ARM PLL to 1200 MHz: DIV_SELECT 100 (24 MHz x 100 / 2), ENABLE, not powered down, wait LOCK */
    CCM_ANALOG_PLL_ARM = (1UL << 13) | 100UL;
    wait_set(&CCM_ANALOG_PLL_ARM, 1UL << 31);
    /* 4. ARM_PODF = 1 (divide by 2): 600 MHz; AHB_PODF = 0 (core = AHB = 600 MHz), IPG_PODF = 3 (150 MHz) */
    CCM_CACRR = 1UL;
    wait_clear(&CCM_CDHIPR, 1UL << 16);
    CCM_CBCDR = (CCM_CBCDR & ~((7UL << 10) | (3UL << 8))) | (3UL << 8);
    wait_clear(&CCM_CDHIPR, 1UL << 1);
    /* 5. back to PLL1: CBCMR.PRE_PERIPH_CLK_SEL = 3 (PLL1 / ARM_PODF), CBCDR.PERIPH_CLK_SEL = 0 */
    CCM_CBCMR = (CCM_CBCMR & ~(3UL << 18)) | (3UL << 18);
    CCM_CBCDR &= ~(1UL << 25);
    wait_clear(&CCM_CDHIPR, 1UL << 5);
    /* UART clock root: the 24 MHz oscillator, no division (CSCDR1.UART_CLK_SEL = 1, UART_CLK_PODF = 0) */
    CCM_CSCDR1 = (CCM_CSCDR1 & ~0x7FUL) | (1UL << 6);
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
