/**
 * @file main.c
 * @brief Teensy 4.1 image: the application core between the receiver, the VN-200 and the flight
 *        controller (wiring and configuration in firmware/README.md).
 */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "clock.h"
#include "fw_config.h"
#include "fw_replay.h"
#include "imcbf/imcbf_airframe.h"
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

/** The configuration error line of the pre-arm failure state: "E config <field>: <reason>". */
static void config_error(void *ctx, const char *field, imcbf_error_t reason)
{
    static const char head[] = "E config ";
    static const char sep[] = ": ";
    static const char end[] = "\r\n";
    const char *why = imcbf_error_message(reason);
    (void)ctx;
    (void)lpuart_write(FW_UART_TEL, (const uint8_t *)head, (uint32_t)(sizeof(head) - 1U));
    (void)lpuart_write(FW_UART_TEL, (const uint8_t *)field, (uint32_t)strlen(field));
    (void)lpuart_write(FW_UART_TEL, (const uint8_t *)sep, (uint32_t)(sizeof(sep) - 1U));
    (void)lpuart_write(FW_UART_TEL, (const uint8_t *)why, (uint32_t)strlen(why));
    (void)lpuart_write(FW_UART_TEL, (const uint8_t *)end, (uint32_t)(sizeof(end) - 1U));
}

/** The site of fw_config.h into the configurations (checked afterwards, not here). */
static void site(imcbf_app_config_t *acfg, imcbf_config_t *fcfg)
{
    const double lo_d[3] = FW_FENCE_BOX_LO;
    const double hi_d[3] = FW_FENCE_BOX_HI;
    imcbf_real_t lo[3];
    imcbf_real_t hi[3];
    uint32_t i;
    acfg->origin_lla[0] = FW_ORIGIN_LAT_DEG;
    acfg->origin_lla[1] = FW_ORIGIN_LON_DEG;
    acfg->origin_lla[2] = FW_ORIGIN_ALT_M;
    for (i = 0U; i < 3U; i++) {
        lo[i] = (imcbf_real_t)lo_d[i];
        hi[i] = (imcbf_real_t)hi_d[i];
    }
    /* an inverted box is left to the check: the fence then stays invalid */
    if (imcbf_fence_set_box(&fcfg->fence, lo, hi) != IMCBF_OK) {
        fcfg->fence.n_halfspaces = 0U;
    }
#if FW_FENCE_HALFSPACE_COUNT > 0
    {
        static const double hs[FW_FENCE_HALFSPACE_COUNT][4] = FW_FENCE_HALFSPACES;
        for (i = 0U; (i < (uint32_t)FW_FENCE_HALFSPACE_COUNT) && (fcfg->fence.n_halfspaces < IMCBF_MAX_HALFSPACES); i++) {
            imcbf_halfspace_t *h = &fcfg->fence.halfspaces[fcfg->fence.n_halfspaces];
            h->normal[0] = (imcbf_real_t)hs[i][0];
            h->normal[1] = (imcbf_real_t)hs[i][1];
            h->normal[2] = (imcbf_real_t)hs[i][2];
            h->offset = (imcbf_real_t)hs[i][3];
            fcfg->fence.n_halfspaces++;
        }
    }
#endif
#if FW_FENCE_CYLINDER_COUNT > 0
    {
        static const double cy[FW_FENCE_CYLINDER_COUNT][3] = FW_FENCE_CYLINDERS;
        for (i = 0U; i < (uint32_t)FW_FENCE_CYLINDER_COUNT; i++) {
            const imcbf_real_t c[2] = {(imcbf_real_t)cy[i][0], (imcbf_real_t)cy[i][1]};
            if (imcbf_fence_add_cylinder(&fcfg->fence, c, (imcbf_real_t)cy[i][2]) != IMCBF_OK) {
                fcfg->fence.n_halfspaces = 0U; /* too many or a bad radius: invalid, reported */
            }
        }
    }
#endif
}

/** Send the VN-200 configuration commands 0..last at the UART's current baud, then wait for them. */
static void vn200_send(uint32_t last)
{
    char cmd[IMCBF_APP_VN_COMMAND_MAX];
    uint32_t k;
    for (k = 0U; k <= last; k++) {
        const uint32_t n = imcbf_app_vn_command(k, FW_NAV_BAUD, cmd, (uint32_t)sizeof(cmd));
        (void)lpuart_write(FW_UART_NAV, (const uint8_t *)cmd, n);
    }
    (void)lpuart_flush(FW_UART_NAV);
}

/** The VN-200 to the output the app decodes, at every boot: first at the factory baud (ASCII
 *  output off, binary output at 400 Hz, then the baud FW_NAV_BAUD), then again at FW_NAV_BAUD for
 *  a sensor that was already there. Nothing is saved in the sensor; its ASCII replies are dropped
 *  by the navigation decoder. */
static void vn200_configure(void)
{
    const uint32_t t0 = clock_now_us();
    lpuart_init(FW_UART_NAV, FW_VN200_FACTORY_BAUD, 0U, 0U);
    vn200_send(IMCBF_APP_VN_COMMANDS - 1U);
    /* let the sensor switch its baud (bounded by the clock) */
    while ((clock_now_us() - t0) < 50000U) {
    }
    lpuart_init(FW_UART_NAV, FW_NAV_BAUD, 0U, 0U);
    vn200_send(1U);
}

static void setup(void)
{
    imcbf_app_config_t acfg;
    imcbf_config_t fcfg;
    imcbf_app_io_t io;
    imcbf_airframe_t af;
    imcbf_error_t airframe_err;
    const char *field = NULL;
    imcbf_error_t err;
    imcbf_app_default_config(&acfg, (FW_RX_PROTOCOL == 1) ? IMCBF_APP_RX_CRSF : IMCBF_APP_RX_SBUS);
    imcbf_default_airframe(&af);
    af.latency_s = (imcbf_real_t)FW_AIRFRAME_LATENCY_S;
    af.latency_bound_s = (imcbf_real_t)FW_AIRFRAME_LATENCY_BOUND_S;
    /* the filter configuration and the latency compensation derived from the airframe (the
     * defaults on an error, reported) */
    airframe_err = imcbf_airframe_config(&af, &fcfg, &acfg.nav_delay_s);
    site(&acfg, &fcfg);
    io.frame = to_flight_controller;
    io.telemetry = telemetry;
    io.counter = clock_cycles;
    io.ctx = NULL;
    io.error = config_error;
    if (airframe_err != IMCBF_OK) {
        err = airframe_err;
        field = "airframe (FW_AIRFRAME_LATENCY_S, FW_AIRFRAME_LATENCY_BOUND_S)";
    } else {
        err = imcbf_app_check_config(&acfg, &fcfg, &field);
    }
    if (err == IMCBF_OK) {
        err = imcbf_app_init(&app, &acfg, &fcfg, plan, IMCBF_PLAN_BUFFER_LEN(IMCBF_MAX_STEPS, IMCBF_QUAD_INPUTS), &io);
        field = "filter initialisation";
    }
    if (err != IMCBF_OK) {
        /* pre-arm failure: frames pass with the arm channel disarmed, the field is reported */
        (void)imcbf_app_init_prearm_failure(&app, &acfg, &io, field, err);
    }
    if (FW_RX_PROTOCOL == 1) {
        lpuart_init(FW_UART_RX, 420000U, 0U, 0U);
    } else {
        lpuart_init(FW_UART_RX, 100000U, 1U, 1U);
    }
    vn200_configure();
    lpuart_init(FW_UART_TEL, FW_TEL_BAUD, 0U, 0U);
}

int main(void)
{
    const int32_t clock_rc = clock_init_600mhz();
    clock_dwt_init();
    if (clock_rc != 0) {
        /* no 600 MHz clock, so no time base: send nothing (the flight controller fails safe) */
        for (;;) {
        }
    }
    setup();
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
