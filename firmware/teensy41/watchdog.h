/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file watchdog.h
 * @brief Application watchdog of the Teensy 4.1 image (RTWDOG, WDOG3, clocked by the 32 kHz LPO):
 *        a main loop that stops refreshing it for the timeout resets the board.
 */
#ifndef FW_WATCHDOG_H
#define FW_WATCHDOG_H

#include <stdint.h>

/** @brief Timeout of the application watchdog, ms (the main loop runs every few microseconds). */
#define FW_WATCHDOG_TIMEOUT_MS (100U)

/**
 * @brief Start the watchdog with FW_WATCHDOG_TIMEOUT_MS (unlock, timeout, enable; bounded waits).
 * @return 0 when the new configuration took effect, -1 otherwise (the watchdog then stays as
 *         the startup left it: disabled).
 */
int32_t watchdog_start(void);

/** @brief Refresh the watchdog (32-bit refresh word). */
void watchdog_refresh(void);

#endif
