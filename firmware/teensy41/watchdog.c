/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file watchdog.c
 * @brief Application watchdog (RTWDOG, RM chapter 57) of the Teensy 4.1 image.
 */
#include "watchdog.h"

#include "imxrt1062.h"

#define WDOG_WAIT_LIMIT (100000UL) /* bounded waits: the unlock and reconfiguration take a few bus cycles */

int32_t watchdog_start(void)
{
    uint32_t n;
    int32_t rc = -1;
    __asm__ volatile("cpsid i" ::: "memory"); /* the unlock window is 255 bus clocks */
    RTWDOG_CNT = RTWDOG_UNLOCK;
    for (n = 0U; (n < WDOG_WAIT_LIMIT) && ((RTWDOG_CS & RTWDOG_CS_ULK) == 0U); n++) {
    }
    if ((RTWDOG_CS & RTWDOG_CS_ULK) != 0U) {
        RTWDOG_TOVAL = (RTWDOG_LPO_HZ / 1000UL) * FW_WATCHDOG_TIMEOUT_MS;
        RTWDOG_CS = RTWDOG_CS_EN | RTWDOG_CS_UPDATE | RTWDOG_CS_CLK_LPO | RTWDOG_CS_CMD32EN;
        for (n = 0U; (n < WDOG_WAIT_LIMIT) && ((RTWDOG_CS & RTWDOG_CS_RCS) == 0U); n++) {
        }
        rc = ((RTWDOG_CS & RTWDOG_CS_RCS) != 0U) ? 0 : -1;
    }
    __asm__ volatile("cpsie i" ::: "memory");
    return rc;
}

void watchdog_refresh(void)
{
    RTWDOG_CNT = RTWDOG_REFRESH;
}
