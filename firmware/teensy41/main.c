/* SPDX-License-Identifier: Apache-2.0 */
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
#include "imcbf_vn_setup.h"
#include "imxrt1062.h"
#include "lpuart.h"
#include "watchdog.h"

static imcbf_app_t app;
static imcbf_vn_setup_t vn_setup;
/** Baud the navigation UART is at. */
static uint32_t nav_baud;
/** 1 when the watchdog did not start (reported with the sensor line). */
static uint32_t watchdog_failed;

static void to_flight_controller(void *ctx, const uint8_t *bytes, uint32_t len)
{
    (void)ctx;
    (void)lpuart_write(FW_UART_RX, bytes, len);
}

/** CRSF telemetry toward the receiver (pin 17 to its RX): the radio shows why as its flight mode. */
static void to_radio(void *ctx, const uint8_t *bytes, uint32_t len)
{
    (void)ctx;
    (void)lpuart_write(FW_UART_RADIO, bytes, len);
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

/** The LED on pin 13 (GPIO_B0_03) as an output, off. */
static void led_init(void)
{
    CCM_CCGR0 |= CCM_CCGR0_GPIO2;
    IOMUXC_MUX_GPIO_B0_03 = IOMUXC_MUX_ALT5;
    IOMUXC_PAD_GPIO_B0_03 = IOMUXC_PAD_LED;
    GPIO2_GDIR |= GPIO2_LED;
    GPIO2_DR_CLEAR = GPIO2_LED;
}

/** The LED shows the app's status pattern (imcbf_app_led: why the drone will not arm). */
static void led_pass(uint32_t now)
{
    if (imcbf_app_led(&app, now) != 0U) {
        GPIO2_DR_SET = GPIO2_LED;
    } else {
        GPIO2_DR_CLEAR = GPIO2_LED;
    }
}

/** A line of text on the telemetry UART. */
static void tel_text(const char *text)
{
    (void)lpuart_write(FW_UART_TEL, (const uint8_t *)text, (uint32_t)strlen(text));
}

/** The VN-200 bring-up, one main-loop pass (imcbf_vn_setup.h): the UART follows the baud the
 *  bring-up names, its commands are sent, and READY confirms the sensor to the app. A failure
 *  leaves arming refused and is reported on the telemetry UART once a second. */
static void vn200_pass(uint32_t now, const uint8_t *rx, uint32_t n)
{
    /* time of the last failure report, us, and whether one was made */
    static uint32_t sensor_report_us;
    static uint32_t sensor_reported;
    imcbf_vn_setup_failure_t why = IMCBF_VN_SETUP_NO_FAILURE;
    uint32_t command = 0U;
    imcbf_vn_setup_state_t st = imcbf_vn_setup_status(&vn_setup, &why, &command);
    if (st == IMCBF_VN_SETUP_RUNNING) {
        char cmd[IMCBF_APP_VN_COMMAND_MAX];
        uint32_t baud = nav_baud;
        uint32_t len;
        imcbf_vn_setup_rx(&vn_setup, rx, n);
        len = imcbf_vn_setup_poll(&vn_setup, now, cmd, (uint32_t)sizeof(cmd), &baud);
        if (baud != nav_baud) {
            /* the last command left the UART before its reply or timeout (at least 50 ms) */
            lpuart_init(FW_UART_NAV, baud, 0U, 0U);
            nav_baud = baud;
        }
        if (len > 0U) {
            (void)lpuart_write(FW_UART_NAV, (const uint8_t *)cmd, len);
        }
        st = imcbf_vn_setup_status(&vn_setup, &why, &command);
        if ((st == IMCBF_VN_SETUP_READY) && (watchdog_failed == 0U)) {
            (void)imcbf_app_set_sensor_ready(&app, 1U);
        }
    }
    if (((st == IMCBF_VN_SETUP_FAILED) || (watchdog_failed != 0U)) &&
        ((sensor_reported == 0U) || ((now - sensor_report_us) >= IMCBF_APP_ERROR_PERIOD_US))) {
        static const char *const reason[3] = {"", "silent (no reply at any baud)", "refused or read back wrong"};
        static const char digits[] = "0123456789";
        char k[2];
        sensor_reported = 1U;
        sensor_report_us = now;
        if (st == IMCBF_VN_SETUP_FAILED) {
            k[0] = digits[command % 10U];
            k[1] = '\0';
            tel_text("E sensor VN-200 ");
            tel_text(reason[((uint32_t)why < 3U) ? (uint32_t)why : 2U]);
            tel_text(", command ");
            tel_text(k);
            tel_text(": arming refused\r\n");
        }
        if (watchdog_failed != 0U) {
            tel_text("E watchdog not started\r\n");
        }
    }
}

/** Append v in hexadecimal (8 digits) and a space to line at *n. */
static void put_hex32(char *line, uint32_t *n, uint32_t v)
{
    static const char hex[] = "0123456789abcdef";
    uint32_t i;
    for (i = 8U; i > 0U; i--) {
        line[*n] = hex[(v >> (4U * (i - 1U))) & 0xFU];
        (*n)++;
    }
    line[*n] = ' ';
    (*n)++;
}

/** Once a second, the line `C <rx overflow> <rx overrun> <nav overflow> <nav overrun>
 *  <tel dropped> <deadline misses> <arm refusals> <nav losses> <rx errors> <radio dropped>
 *  <history resets>` (hexadecimal): what the UARTs and the app lost or refused since boot. */
static void counters_line(uint32_t now)
{
    static uint32_t counters_us; /* time of the last line */
    if ((now - counters_us) >= 1000000U) {
        char line[2U + (11U * 9U) + 2U];
        uint32_t n = 0U;
        fw_uart_counters_t rx;
        fw_uart_counters_t nav;
        fw_uart_counters_t tel;
        fw_uart_counters_t radio;
        imcbf_app_counters_t c;
        counters_us = now;
        lpuart_counters(FW_UART_RX, &rx);
        lpuart_counters(FW_UART_NAV, &nav);
        lpuart_counters(FW_UART_TEL, &tel);
        lpuart_counters(FW_UART_RADIO, &radio);
        imcbf_app_counters(&app, &c);
        line[0] = 'C';
        line[1] = ' ';
        n = 2U;
        put_hex32(line, &n, rx.rx_overflow);
        put_hex32(line, &n, rx.rx_overrun);
        put_hex32(line, &n, nav.rx_overflow);
        put_hex32(line, &n, nav.rx_overrun);
        put_hex32(line, &n, tel.tx_dropped);
        put_hex32(line, &n, c.deadline_misses);
        put_hex32(line, &n, c.arm_refusals);
        put_hex32(line, &n, c.nav_losses);
        put_hex32(line, &n, c.rx_errors);
        put_hex32(line, &n, radio.tx_dropped);
        put_hex32(line, &n, c.history_resets);
        line[n - 1U] = '\r';
        line[n] = '\n';
        n++;
        (void)lpuart_write(FW_UART_TEL, (const uint8_t *)line, n);
    }
}

static void setup(void)
{
    static imcbf_real_t plan[IMCBF_PLAN_BUFFER_LEN(IMCBF_MAX_STEPS, IMCBF_QUAD_INPUTS)];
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
    /* a step may take half the 2.5 ms control period of CPU cycles (600 MHz), the rest is the loop's */
    acfg.step_budget_ticks = FW_STEP_BUDGET_CYCLES;
    io.frame = to_flight_controller;
    io.telemetry = telemetry;
    io.counter = clock_cycles;
    io.ctx = NULL;
    io.error = config_error;
    io.radio = to_radio; /* called with CRSF only: SBUS has no direction toward the radio */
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
        lpuart_init(FW_UART_RADIO, 420000U, 0U, 0U);
    } else {
        lpuart_init(FW_UART_RX, 100000U, 1U, 1U);
    }
    /* the VN-200 is brought up from the main loop, so that the receiver frames pass meanwhile */
    nav_baud = FW_NAV_BAUD;
    lpuart_init(FW_UART_NAV, nav_baud, 0U, 0U);
    (void)imcbf_vn_setup_init(&vn_setup, FW_NAV_BAUD, FW_VN200_BOOT_WAIT_US, clock_now_us());
    lpuart_init(FW_UART_TEL, FW_TEL_BAUD, 0U, 0U);
    led_init(); /* after the UARTs: their set-up gates the IOMUXC clock */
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
    if (watchdog_start() != 0) {
        /* no watchdog: the image runs, reports it, and the sensor is not confirmed, so the
         * drone cannot arm */
        watchdog_failed = 1U;
    }
    for (;;) {
        watchdog_refresh();
        uint8_t buf[64];
        uint32_t stamps[64];
        uint8_t nav[64];
        uint32_t nav_stamps[64];
        uint32_t byte_error = 0U;
        uint32_t i;
        /* both UARTs first, then the time: every stamp is older than now_cycles */
        uint32_t n = lpuart_read(FW_UART_RX, buf, stamps, (uint32_t)sizeof(buf), &byte_error);
        const uint32_t nav_n = lpuart_read(FW_UART_NAV, nav, nav_stamps, (uint32_t)sizeof(nav), NULL);
        const uint32_t now = clock_now_us();
        const uint32_t now_cycles = clock_cycles();
        /* every byte is fed at the time its interrupt took it (its age in cycles, read within
         * the 100 ms watchdog, is exact modulo 2^32): idle gaps and arrival times do not move
         * with a late loop */
        for (i = 0U; i < n; i++) {
            (void)imcbf_app_rx_bytes(&app, &buf[i], 1U, now - ((now_cycles - stamps[i]) / CLOCK_CORE_MHZ));
        }
        if (byte_error != 0U) {
            /* SBUS has no checksum: parity is its only check, the frame is dropped */
            (void)imcbf_app_rx_error(&app, now - ((now_cycles - stamps[n]) / CLOCK_CORE_MHZ));
        }
        /* navigation packets carry a CRC: an errored byte only makes its packet fail the check */
        for (i = 0U; i < nav_n; i++) {
            (void)imcbf_app_nav_bytes(&app, &nav[i], 1U, now - ((now_cycles - nav_stamps[i]) / CLOCK_CORE_MHZ));
        }
        vn200_pass(now, nav, nav_n);
        counters_line(now);
        led_pass(now);
        (void)imcbf_app_poll(&app, now);
    }
}
