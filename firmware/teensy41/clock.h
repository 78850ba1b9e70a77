/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file clock.h
 * @brief Core clock and time base of the Teensy 4.1 image.
 */
#ifndef FW_CLOCK_H
#define FW_CLOCK_H

#include <stdint.h>

/** @brief Core clock after clock_init_600mhz(), MHz. */
#define CLOCK_CORE_MHZ (600U)

/**
 * @brief VDD_SOC 1.25 V, then the ARM PLL to 1200 MHz (bypassed while reprogrammed), core and AHB
 *        at 600 MHz, IPG at 150 MHz; UART clock 24 MHz in every case. Every wait is bounded.
 * @return 0 at 600 MHz; -1 when a wait timed out: the core then stays at a low clock (its boot
 *         clock if VDD_SOC did not come up, the 24 MHz oscillator after that) and the time base
 *         of clock_now_us() is not valid.
 */
int32_t clock_init_600mhz(void);
/** @brief Start the DWT cycle counter. */
void clock_dwt_init(void);
/** @brief DWT cycle counter (600 MHz, wraps every 7.2 s): the step timing counter of the app. */
uint32_t clock_cycles(void);
/** @brief Microseconds since clock_dwt_init() (call at least every 7 s: the counter is extended in software). */
uint32_t clock_now_us(void);

#endif
