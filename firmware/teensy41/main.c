/**
 * @file main.c
 * @brief Teensy 4.1 image: the application core between the receiver, the VN-200 and the flight
 *        controller (wiring and configuration in firmware/README.md).
 */
#include <stddef.h>
#include <stdint.h>

#include "clock.h"
#include "fw_config.h"
#include "fw_replay.h"
#include "imcbf_app.h"
#include "lpuart.h"
#include "watchdog.h"

static imcbf_app_t app;
static imcbf_real_t plan[IMCBF_PLAN_BUFFER_LEN(IMCBF_MAX_STEPS, IMCBF_QUAD_INPUTS)];

static void to_flight_controller(void *ctx, const uint8_t *bytes, uint32_t len)
{
    (void)ctx;
    (void)lpuart_write(FW_UART_RX, bytes, len);
}

static void telemetry(void *ctx, const imcbf_app_telemetry_t *tel)
{
    char line[FW_LINE_MAX];
    const uint32_t n = fw_format_telemetry(tel, line);
    (void)ctx;
    /* dropped when the telemetry UART is behind: the filter never waits for it */
    (void)lpuart_write(FW_UART_TEL, (const uint8_t *)line, n);
}

static int32_t setup(void)
{
    imcbf_app_config_t acfg;
    imcbf_config_t fcfg;
    const imcbf_real_t lo[3] = {-(imcbf_real_t)FW_FENCE_HALF_XY, -(imcbf_real_t)FW_FENCE_HALF_XY,
                                (imcbf_real_t)FW_FENCE_FLOOR};
    const imcbf_real_t hi[3] = {(imcbf_real_t)FW_FENCE_HALF_XY, (imcbf_real_t)FW_FENCE_HALF_XY,
                                (imcbf_real_t)FW_FENCE_CEILING};
    imcbf_app_io_t io;
    int32_t rc = 0;
    imcbf_app_default_config(&acfg, (FW_RX_PROTOCOL == 1) ? IMCBF_APP_RX_CRSF : IMCBF_APP_RX_SBUS);
    acfg.origin_lla[0] = FW_ORIGIN_LAT_DEG;
    acfg.origin_lla[1] = FW_ORIGIN_LON_DEG;
    acfg.origin_lla[2] = FW_ORIGIN_ALT_M;
    imcbf_default_config(&fcfg);
    if (imcbf_fence_set_box(&fcfg.fence, lo, hi) != IMCBF_OK) {
        rc = -1;
    }
    io.frame = to_flight_controller;
    io.telemetry = telemetry;
    io.counter = clock_cycles;
    io.ctx = NULL;
    if ((rc == 0) && (imcbf_app_init(&app, &acfg, &fcfg, plan, IMCBF_PLAN_BUFFER_LEN(IMCBF_MAX_STEPS, IMCBF_QUAD_INPUTS),
                                     &io) != IMCBF_OK)) {
        rc = -1;
    }
    if (FW_RX_PROTOCOL == 1) {
        lpuart_init(FW_UART_RX, 420000U, 0U, 0U);
    } else {
        lpuart_init(FW_UART_RX, 100000U, 1U, 1U);
    }
    lpuart_init(FW_UART_NAV, FW_NAV_BAUD, 0U, 0U);
    lpuart_init(FW_UART_TEL, FW_TEL_BAUD, 0U, 0U);
    return rc;
}

int main(void)
{
    const int32_t clock_rc = clock_init_600mhz();
    clock_dwt_init();
    if ((clock_rc != 0) || (setup() != 0)) {
        /* no 600 MHz clock (no time base) or an invalid compile-time configuration: send nothing
           (the flight controller fails safe) */
        for (;;) {
        }
    }
    (void)watchdog_start();
    for (;;) {
        watchdog_refresh();
        uint8_t buf[64];
        const uint32_t now = clock_now_us();
        uint32_t byte_error = 0U;
        uint32_t n = lpuart_read(FW_UART_RX, buf, sizeof buf, &byte_error);
        if (n > 0U) {
            (void)imcbf_app_rx_bytes(&app, buf, n, now);
        }
        if (byte_error != 0U) {
            /* SBUS has no checksum: parity is its only check, the frame is dropped */
            (void)imcbf_app_rx_error(&app, now);
        }
        /* navigation packets carry a CRC: an errored byte only makes its packet fail the check */
        n = lpuart_read(FW_UART_NAV, buf, sizeof buf, NULL);
        if (n > 0U) {
            (void)imcbf_app_nav_bytes(&app, buf, n, now);
        }
        (void)imcbf_app_poll(&app, now);
    }
}
