/**
 * @file clock.h
 * @brief Core clock and time base of the Teensy 4.1 image.
 */
#ifndef FW_CLOCK_H
#define FW_CLOCK_H

#include <stdint.h>

/** @brief Core clock after clock_init_600mhz(), MHz. */
#define CLOCK_CORE_MHZ (600U)

/** @brief ARM PLL to 1200 MHz, core and AHB at 600 MHz, IPG at 150 MHz, VDD_SOC 1.25 V; UART clock 24 MHz. */
void clock_init_600mhz(void);
/** @brief Start the DWT cycle counter. */
void clock_dwt_init(void);
/** @brief DWT cycle counter (600 MHz, wraps every 7.2 s): the step timing counter of the app. */
uint32_t clock_cycles(void);
/** @brief Microseconds since clock_dwt_init() (call at least every 7 s: the counter is extended in software). */
uint32_t clock_now_us(void);

#endif
