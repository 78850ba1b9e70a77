/**
 * @file test_app.c
 * @brief Host tests of the application core: configuration, the rate curve and its inverse,
 *        the navigation frames, and every row of the failsafe table of imcbf_app.h.
 */
#include <stdio.h>

#include "test_util.h"
#include "imcbf_app.h"
#include "imcbf_vn_encode.h"

#define MAX_FRAMES 4096

typedef struct {
    uint8_t last[IMCBF_APP_MAX_FRAME];
    uint32_t last_len;
    uint32_t frames;
    imcbf_app_telemetry_t tel;
    uint32_t tels;
    uint32_t stale_tels;
} capture_t;

static capture_t cap;
static imcbf_app_t app;
static imcbf_real_t plan[TEST_PLAN_LEN];
static imcbf_app_config_t acfg;
static imcbf_config_t fcfg;
static uint32_t fake_counter;

static void on_frame(void *ctx, const uint8_t *b, uint32_t len)
{
    capture_t *c = ctx;
    assert_true(len <= IMCBF_APP_MAX_FRAME);
    memcpy(c->last, b, len);
    c->last_len = len;
    c->frames++;
}

static void on_tel(void *ctx, const imcbf_app_telemetry_t *t)
{
    capture_t *c = ctx;
    c->tel = *t;
    c->tels++;
    if (t->flags & IMCBF_APP_FLAG_NAV_STALE) c->stale_tels++;
    /* every step's output is finite and inside U */
    assert_true(input_in_bounds(&fcfg.model, &t->applied));
}

static uint32_t counter(void)
{
    fake_counter += 7U;
    return fake_counter;
}

/** The defaults with a site: the origin is never built in (imcbf_app_default_config leaves it unset). */
static void site_config(imcbf_app_config_t *c, imcbf_app_rx_protocol_t proto)
{
    imcbf_app_default_config(c, proto);
    c->origin_lla[0] = 0.0;
    c->origin_lla[1] = 0.0;
    c->origin_lla[2] = 0.0;
}

static void setup_app(imcbf_app_rx_protocol_t proto, uint32_t decimation)
{
    memset(&cap, 0, sizeof cap);
    site_config(&acfg, proto);
    acfg.output_decimation = decimation;
    imcbf_default_config(&fcfg);
    const imcbf_app_io_t io = {on_frame, on_tel, counter, &cap, NULL};
    assert_int_equal(imcbf_app_init(&app, &acfg, &fcfg, plan, TEST_PLAN_LEN, &io), IMCBF_OK);
}

static void sticks(imcbf_rc_frame_t *f, double thr, double roll, double pitch, double yaw, int armed, int filter_on)
{
    memset(f, 0, sizeof *f);
    for (int c = 0; c < 16; c++) f->channels[c] = 992;
    imcbf_quad_input_t u = {(imcbf_real_t)thr, {(imcbf_real_t)roll, (imcbf_real_t)pitch, (imcbf_real_t)yaw}};
    assert_int_equal(imcbf_app_input_to_channels(&acfg, &u, f), IMCBF_OK);
    f->channels[4] = armed ? 1811 : 172;
    f->channels[5] = filter_on ? 1811 : 172;
}

static void send_rx(const imcbf_rc_frame_t *f, uint32_t t_us)
{
    uint8_t b[IMCBF_CRSF_RC_FRAME_LEN];
    uint32_t n;
    if (acfg.rx_protocol == IMCBF_APP_RX_CRSF) {
        assert_int_equal(imcbf_crsf_encode_rc(f, b), IMCBF_OK);
        n = IMCBF_CRSF_RC_FRAME_LEN;
    } else {
        assert_int_equal(imcbf_sbus_encode(f, b), IMCBF_OK);
        n = IMCBF_SBUS_FRAME_LEN;
    }
    assert_int_equal(imcbf_app_rx_bytes(&app, b, n, t_us), IMCBF_OK);
}

static uint32_t nav_bytes(const imcbf_quad_state_t *x, uint16_t ins, uint8_t *b)
{
    imcbf_vn_common_t p;
    uint32_t n = 0;
    assert_int_equal(imcbf_app_state_to_nav(&acfg, x, 0, ins, &p), IMCBF_OK);
    assert_int_equal(imcbf_vn_encode_common(&p, b, IMCBF_VN_MAX_PACKET, &n), IMCBF_OK);
    return n;
}

/** A navigation packet whose east velocity is a NaN on the wire, with a correct CRC: the encoder
 *  refuses non-finite fields, so a sentinel is encoded and its bytes are replaced. */
static uint32_t nav_bytes_nan_velocity(const imcbf_quad_state_t *x0, uint16_t ins, uint8_t *b)
{
    imcbf_quad_state_t x = *x0;
    const float sentinel = 12345.0f;
    const uint32_t nan_bits = 0x7FC00000UL;
    uint8_t pat[4];
    uint32_t k;
    x.v[0] = (imcbf_real_t)sentinel;
    const uint32_t n = nav_bytes(&x, ins, b);
    memcpy(pat, &sentinel, sizeof pat);
    for (k = 1U; (k + 4U) <= (n - 2U); k++) {
        if (memcmp(&b[k], pat, sizeof pat) == 0) {
            break;
        }
    }
    assert_true((k + 4U) <= (n - 2U));
    memcpy(&b[k], &nan_bits, sizeof nan_bits);
    const uint16_t crc = imcbf_crc16_xmodem(&b[1], n - 3U);
    b[n - 2U] = (uint8_t)(crc >> 8);
    b[n - 1U] = (uint8_t)(crc & 0xFFU);
    return n;
}

static void send_nav(const imcbf_quad_state_t *x, uint32_t t_us)
{
    uint8_t b[IMCBF_VN_MAX_PACKET];
    const uint32_t n = nav_bytes(x, 0x0006, b);
    assert_int_equal(imcbf_app_nav_bytes(&app, b, n, t_us), IMCBF_OK);
}

static void decode_last(imcbf_rc_frame_t *out)
{
    assert_int_equal(cap.last_len, IMCBF_SBUS_FRAME_LEN);
    imcbf_sbus_decoder_t d;
    imcbf_sbus_decoder_init(&d);
    uint32_t got = 0;
    for (uint32_t i = 0; i < cap.last_len; i++) {
        uint32_t r = 0;
        assert_int_equal(imcbf_sbus_push(&d, cap.last[i], out, &r), IMCBF_OK);
        got += r;
    }
    assert_int_equal(got, 1U);
}

/** A CRSF link statistics frame as an ExpressLRS receiver sends it, with uplink LQ lq (%) and
 *  its CRC. */
static void link_frame(uint8_t lq, uint8_t out[IMCBF_CRSF_LINK_STATISTICS_FRAME_LEN])
{
    const uint8_t payload[IMCBF_CRSF_LINK_STATISTICS_PAYLOAD_LEN] = {48, 51, lq, 7, 0, 4, 2, 66, 100, 0xF9};
    out[0] = IMCBF_CRSF_ADDRESS_FLIGHT_CONTROLLER;
    out[1] = (uint8_t)(IMCBF_CRSF_LINK_STATISTICS_PAYLOAD_LEN + 2U);
    out[2] = IMCBF_CRSF_TYPE_LINK_STATISTICS;
    memcpy(&out[3], payload, sizeof payload);
    out[IMCBF_CRSF_LINK_STATISTICS_FRAME_LEN - 1U] = imcbf_crc8_dvb_s2(&out[2], IMCBF_CRSF_LINK_STATISTICS_PAYLOAD_LEN + 1U);
}

static void hover_state(imcbf_quad_state_t *x) { cl_level_state(x, 0.0, 0.0, 20.0); }

static void toward_wall_state(imcbf_quad_state_t *x)
{
    cl_level_state(x, 46.0, 0.0, 20.0);
    x->v[0] = (imcbf_real_t)25.0;
}

/* ------------------------------------------------------------------ configuration */

static void test_config(void **state)
{
    (void)state;
    imcbf_app_config_t c;
    /* no built-in site: the defaults are invalid until the origin is given */
    imcbf_app_default_config(&c, IMCBF_APP_RX_SBUS);
    assert_int_equal(imcbf_app_validate_config(&c), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    site_config(&c, IMCBF_APP_RX_SBUS);
    assert_int_equal(imcbf_app_validate_config(&c), IMCBF_OK);
    assert_int_equal(c.output_decimation, 2U);
    site_config(&c, IMCBF_APP_RX_CRSF);
    assert_int_equal(c.output_decimation, 1U);
    assert_int_equal(imcbf_app_validate_config(&c), IMCBF_OK);
    imcbf_app_default_config(NULL, IMCBF_APP_RX_SBUS);
    assert_int_equal(imcbf_app_validate_config(NULL), IMCBF_ERR_NULL_POINTER);
    struct { const char *what; void (*edit)(imcbf_app_config_t *); } bad[] = {
        {"protocol", NULL}, {"dup", NULL}, {"ch16", NULL}, {"super", NULL}, {"rate", NULL},
        {"dec0", NULL}, {"dec17", NULL}, {"rx_to", NULL}, {"nav_to", NULL}, {"origin", NULL}, {"ins", NULL}};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        site_config(&c, IMCBF_APP_RX_SBUS);
        switch (i) {
        case 0: c.rx_protocol = (imcbf_app_rx_protocol_t)7; break;
        case 1: c.ch_yaw = c.ch_roll; break;
        case 2: c.ch_arm = 16; break;
        case 3: c.rates[1].super_rate = (imcbf_real_t)0.96; break;
        case 4: c.rates[2].rc_rate = (imcbf_real_t)NAN; break;
        case 5: c.output_decimation = 0; break;
        case 6: c.output_decimation = 17; break;
        case 7: c.rx_timeout_us = 999; break;
        case 8: c.nav_stale_us = 10000001; break;
        case 9: c.origin_lla[1] = (double)NAN; break;
        default: c.ins_mode_mask = 0x30; break;
        }
        assert_int_equal(imcbf_app_validate_config(&c), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    }
    /* init: bad arguments, and an app that was never initialised refuses bytes and polls */
    site_config(&c, IMCBF_APP_RX_SBUS);
    imcbf_default_config(&fcfg);
    static imcbf_app_t fresh;
    memset(&fresh, 0, sizeof fresh);
    uint8_t b[4] = {0};
    assert_int_equal(imcbf_app_init(NULL, &c, &fcfg, plan, TEST_PLAN_LEN, NULL), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_app_init(&fresh, &c, &fcfg, NULL, TEST_PLAN_LEN, NULL), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_app_init(&fresh, &c, &fcfg, plan, 3, NULL), IMCBF_ERR_BUFFER_TOO_SMALL);
    c.ch_pitch = c.ch_roll;
    assert_int_equal(imcbf_app_init(&fresh, &c, &fcfg, plan, TEST_PLAN_LEN, NULL), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    assert_int_equal(imcbf_app_rx_bytes(&fresh, b, 4, 0), IMCBF_ERR_NOT_INITIALISED);
    assert_int_equal(imcbf_app_nav_bytes(&fresh, b, 4, 0), IMCBF_ERR_NOT_INITIALISED);
    assert_int_equal(imcbf_app_poll(&fresh, 0), IMCBF_ERR_NOT_INITIALISED);
    assert_int_equal(imcbf_app_rx_bytes(NULL, b, 4, 0), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_app_nav_bytes(&fresh, NULL, 4, 0), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_app_poll(NULL, 0), IMCBF_ERR_NULL_POINTER);
    /* init without callbacks works and steps silently */
    c.ch_pitch = 1;
    assert_int_equal(imcbf_app_init(&fresh, &c, &fcfg, plan, TEST_PLAN_LEN, NULL), IMCBF_OK);
    assert_int_equal(imcbf_app_poll(&fresh, 0), IMCBF_OK);
    imcbf_app_counters_t k;
    imcbf_app_counters(&fresh, &k);
    assert_int_equal(k.stale_steps, 1U);
    imcbf_app_counters(NULL, &k);
    assert_int_equal(k.stale_steps, 0U);
}

/* ------------------------------------------------------------------ pre-arm failure */

static const char *err_field;
static imcbf_error_t err_reason;
static uint32_t err_reports;

static void on_error(void *ctx, const char *field, imcbf_error_t reason)
{
    (void)ctx;
    err_field = field;
    err_reason = reason;
    err_reports++;
}

/** The whole configuration is checked in one place and names the first invalid field. */
static void test_check_config(void **state)
{
    (void)state;
    imcbf_app_config_t c;
    imcbf_config_t f;
    const char *field = "unchanged";
    imcbf_default_config(&f);
    imcbf_app_default_config(&c, IMCBF_APP_RX_SBUS);
    assert_int_equal(imcbf_app_check_config(&c, &f, &field), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    assert_non_null(strstr(field, "origin_lla[0]"));
    c.origin_lla[0] = 47.0;
    c.origin_lla[1] = 8.5;
    assert_int_equal(imcbf_app_check_config(&c, &f, &field), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    assert_non_null(strstr(field, "origin_lla[2]"));
    assert_non_null(strstr(field, "WGS-84 ellipsoid"));
    c.origin_lla[2] = 450.0;
    assert_int_equal(imcbf_app_check_config(&c, &f, &field), IMCBF_OK);
    assert_null(field);
    c.origin_lla[1] = 181.0;
    assert_int_equal(imcbf_app_check_config(&c, &f, &field), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    assert_non_null(strstr(field, "origin_lla[1]"));
    c.origin_lla[1] = 8.5;
    c.rates[2].super_rate = (imcbf_real_t)0.99;
    assert_int_equal(imcbf_app_check_config(&c, &f, &field), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    assert_string_equal(field, "rates[2].super_rate");
    c.rates[2].super_rate = (imcbf_real_t)0.7;
    /* the library's validation: a fence whose box is inverted, a model with a bad gravity */
    const imcbf_real_t lo[3] = {-10, -10, 0.5}, hi[3] = {10, 10, 30};
    assert_int_equal(imcbf_fence_set_box(&f.fence, lo, hi), IMCBF_OK);
    f.fence.halfspaces[0].offset = (imcbf_real_t)NAN;
    assert_int_not_equal(imcbf_app_check_config(&c, &f, &field), IMCBF_OK);
    assert_non_null(strstr(field, "fence.halfspaces[0].offset"));
    imcbf_default_config(&f);
    f.model.gravity = (imcbf_real_t)-1.0;
    assert_int_not_equal(imcbf_app_check_config(&c, &f, &field), IMCBF_OK);
    assert_non_null(strstr(field, "model.gravity"));
    imcbf_default_config(&f);
    f.settings.steps = 0;
    assert_int_not_equal(imcbf_app_check_config(&c, &f, &field), IMCBF_OK);
    assert_non_null(strstr(field, "settings.steps"));
    assert_int_equal(imcbf_app_check_config(NULL, &f, &field), IMCBF_ERR_NULL_POINTER);
}

/** An invalid configuration is a pre-arm failure: frames pass with the arm channel disarmed, no
 *  filter step runs, the invalid field is reported every second. */
static void test_prearm_failure(void **state)
{
    (void)state;
    for (int proto = 0; proto < 2; proto++) {
        imcbf_app_config_t c;
        imcbf_rc_frame_t f, out;
        imcbf_quad_state_t x;
        const char *field = NULL;
        memset(&cap, 0, sizeof cap);
        err_reports = 0;
        imcbf_default_config(&fcfg);
        imcbf_app_default_config(&c, proto == 0 ? IMCBF_APP_RX_SBUS : IMCBF_APP_RX_CRSF); /* no origin */
        c.ch_arm = 6;
        const imcbf_error_t e = imcbf_app_check_config(&c, &fcfg, &field);
        assert_int_not_equal(e, IMCBF_OK);
        assert_int_not_equal(imcbf_app_init(&app, &c, &fcfg, plan, TEST_PLAN_LEN, NULL), IMCBF_OK);
        const imcbf_app_io_t io = {on_frame, on_tel, counter, &cap, on_error};
        assert_int_equal(imcbf_app_init_prearm_failure(&app, &c, &io, field, e), IMCBF_OK);
        site_config(&acfg, c.rx_protocol); /* for the encoding helpers */
        sticks(&f, 0.5, 0.1, 0.0, 0.0, 1, 1);
        f.channels[6] = 1811; /* armed on the configured arm channel */
        send_rx(&f, 1000);
        assert_int_equal(cap.frames, 1U);
        if (proto == 0) {
            decode_last(&out);
        } else {
            imcbf_crsf_decoder_t d;
            imcbf_crsf_link_statistics_t ls;
            uint32_t got = 0;
            imcbf_crsf_decoder_init(&d);
            for (uint32_t i = 0; i < cap.last_len; i++) {
                uint32_t r = 0;
                (void)imcbf_crsf_push(&d, cap.last[i], &out, &ls, &r);
                got += (r == IMCBF_CRSF_READY_RC) ? 1U : 0U;
            }
            assert_int_equal(got, 1U);
        }
        for (int ch = 0; ch < 16; ch++) assert_int_equal(out.channels[ch], ch == 6 ? IMCBF_APP_DISARMED_VALUE : f.channels[ch]);
        if (proto == 1) {
            /* link statistics pass unchanged in this state too */
            uint8_t lf[IMCBF_CRSF_LINK_STATISTICS_FRAME_LEN];
            link_frame(60, lf);
            assert_int_equal(imcbf_app_rx_bytes(&app, lf, sizeof lf, 1500), IMCBF_OK);
            assert_int_equal(cap.frames, 2U);
            assert_int_equal(cap.last_len, sizeof lf);
            assert_memory_equal(cap.last, lf, sizeof lf);
        }
        /* navigation does not step a filter */
        hover_state(&x);
        send_nav(&x, 2000);
        assert_int_equal(cap.tels, 0U);
        /* the report: at once, then once a second */
        for (uint32_t t = 3000; t <= 2003000; t += 1000) assert_int_equal(imcbf_app_poll(&app, t), IMCBF_OK);
        assert_int_equal(err_reports, 3U);
        assert_non_null(strstr(err_field, "origin_lla[0]"));
        assert_int_equal(err_reason, IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
        assert_int_equal(cap.tels, 0U);
    }
    /* an invalid channel map: the defaults are used (arm on channel 5 = index 4) */
    imcbf_app_config_t c;
    imcbf_rc_frame_t f, out;
    memset(&cap, 0, sizeof cap);
    site_config(&c, IMCBF_APP_RX_SBUS);
    c.ch_yaw = c.ch_roll;
    assert_int_equal(imcbf_app_init_prearm_failure(&app, &c, NULL, NULL, IMCBF_ERR_ARGUMENT_OUT_OF_RANGE), IMCBF_OK);
    assert_int_equal(imcbf_app_poll(&app, 0), IMCBF_OK); /* no callbacks: nothing to report to */
    const imcbf_app_io_t io = {on_frame, NULL, NULL, &cap, NULL};
    assert_int_equal(imcbf_app_init_prearm_failure(&app, &c, &io, NULL, IMCBF_ERR_ARGUMENT_OUT_OF_RANGE), IMCBF_OK);
    site_config(&acfg, IMCBF_APP_RX_SBUS);
    sticks(&f, 0.5, 0.0, 0.0, 0.0, 1, 1);
    send_rx(&f, 1000);
    decode_last(&out);
    assert_int_equal(out.channels[4], IMCBF_APP_DISARMED_VALUE);
    assert_int_equal(out.channels[5], f.channels[5]);
    assert_int_equal(imcbf_app_init_prearm_failure(NULL, &c, &io, NULL, IMCBF_OK), IMCBF_ERR_NULL_POINTER);
}

/* ------------------------------------------------------------------ VN-200 configuration */

/** The configuration commands for the VN-200, byte for byte, with checksums computed here. */
static void test_vn_commands(void **state)
{
    (void)state;
    const char *want[IMCBF_APP_VN_COMMANDS] = {"$VNWRG,06,0", "$VNWRG,75,1,2,01,10F1", "$VNWRG,05,921600"};
    char buf[IMCBF_APP_VN_COMMAND_MAX];
    for (uint32_t k = 0; k < IMCBF_APP_VN_COMMANDS; k++) {
        const uint32_t n = imcbf_app_vn_command(k, 921600U, buf, sizeof buf);
        const size_t body = strlen(want[k]);
        assert_int_equal(n, body + 5U);
        assert_memory_equal(buf, want[k], body);
        unsigned cs = 0;
        for (size_t i = 1; i < body; i++) cs ^= (unsigned char)want[k][i];
        char tail[6];
        snprintf(tail, sizeof tail, "*%02X\r\n", cs);
        assert_memory_equal(&buf[body], tail, 5);
    }
    /* by hand: the XOR of "VNWRG,06,0" is 0x6C */
    assert_int_equal(imcbf_app_vn_command(0, 921600U, buf, sizeof buf), 16U);
    assert_memory_equal(buf, "$VNWRG,06,0*6C\r\n", 16);
    assert_int_equal(imcbf_app_vn_command(2, 115200U, buf, sizeof buf), 21U);
    assert_memory_equal(buf, "$VNWRG,05,115200*", 17);
    assert_int_equal(imcbf_app_vn_command(3, 921600U, buf, sizeof buf), 0U);
    assert_int_equal(imcbf_app_vn_command(2, 0U, buf, sizeof buf), 0U);
    assert_int_equal(imcbf_app_vn_command(1, 921600U, buf, 10U), 0U);
    assert_int_equal(imcbf_app_vn_command(1, 921600U, NULL, sizeof buf), 0U);
}

/* ------------------------------------------------------------------ rate curve */

static void test_rate_curve(void **state)
{
    (void)state;
    site_config(&acfg, IMCBF_APP_RX_SBUS);
    imcbf_rc_frame_t f;
    imcbf_quad_input_t u;
    memset(&f, 0, sizeof f);
    for (int c = 0; c < 16; c++) f.channels[c] = 992;
    f.channels[2] = 172;
    assert_int_equal(imcbf_app_channels_to_input(&acfg, &f, &u), IMCBF_OK);
    assert_true(fabs((double)u.throttle) < TEST_TOL && fabs((double)u.rate[0]) < TEST_TOL);
    /* full right roll: 200 R / (1 - s) deg/s = 666.7 deg/s; yaw right is -w_z */
    f.channels[0] = 1792;
    f.channels[2] = 1811;
    f.channels[3] = 1792;
    assert_int_equal(imcbf_app_channels_to_input(&acfg, &f, &u), IMCBF_OK);
    const double full = 200.0 / 0.3 * M_PI / 180.0;
    assert_true(fabs((double)u.rate[0] - full) < 1e-4);
    assert_true(fabs((double)u.rate[2] + full) < 1e-4);
    assert_true(fabs((double)u.throttle - 1.0) < TEST_TOL);
    /* half stick: 100 R / (1 - s/2) */
    f.channels[1] = 992 - 400;
    assert_int_equal(imcbf_app_channels_to_input(&acfg, &f, &u), IMCBF_OK);
    assert_true(fabs((double)u.rate[1] + 100.0 / 0.65 * M_PI / 180.0) < 1e-4);
    /* the inverse gives back every stick value on every axis, and every throttle value */
    for (uint16_t v = 172; v <= 1811; v++) {
        imcbf_rc_frame_t g = f, h;
        for (int c = 0; c < 4; c++) g.channels[c] = (uint16_t)((c == 2) ? v : (v < 192 ? 192 : (v > 1792 ? 1792 : v)));
        assert_int_equal(imcbf_app_channels_to_input(&acfg, &g, &u), IMCBF_OK);
        h = g;
        for (int c = 0; c < 4; c++) h.channels[c] = 0;
        assert_int_equal(imcbf_app_input_to_channels(&acfg, &u, &h), IMCBF_OK);
        for (int c = 0; c < 4; c++) assert_int_equal(h.channels[c], g.channels[c]);
        assert_int_equal(h.channels[4], g.channels[4]); /* other channels untouched */
    }
    /* saturation and non-finite inputs */
    u.throttle = (imcbf_real_t)5.0;
    u.rate[0] = (imcbf_real_t)1e6;
    u.rate[1] = (imcbf_real_t)-1e6;
    u.rate[2] = (imcbf_real_t)NAN;
    assert_int_equal(imcbf_app_input_to_channels(&acfg, &u, &f), IMCBF_OK);
    assert_int_equal(f.channels[2], 1811);
    assert_int_equal(f.channels[0], 1792);
    assert_int_equal(f.channels[1], 192);
    assert_int_equal(f.channels[3], 992);
    u.throttle = (imcbf_real_t)NAN;
    assert_int_equal(imcbf_app_input_to_channels(&acfg, &u, &f), IMCBF_OK);
    assert_int_equal(f.channels[2], 172);
    assert_int_equal(imcbf_app_input_to_channels(&acfg, NULL, &f), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_app_channels_to_input(&acfg, &f, NULL), IMCBF_ERR_NULL_POINTER);
    acfg.ch_roll = acfg.ch_yaw;
    assert_int_equal(imcbf_app_channels_to_input(&acfg, &f, &u), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    assert_int_equal(imcbf_app_input_to_channels(&acfg, &u, &f), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
}

/* ------------------------------------------------------------------ navigation frames */

static void test_nav_frames(void **state)
{
    (void)state;
    site_config(&acfg, IMCBF_APP_RX_SBUS);
    acfg.origin_lla[0] = 47.0;
    acfg.origin_lla[1] = 8.0;
    acfg.origin_lla[2] = 400.0;
    imcbf_vn_common_t p;
    imcbf_quad_state_t x, y;
    memset(&p, 0, sizeof p);
    p.present = (1u << IMCBF_VN_QUATERNION) | (1u << IMCBF_VN_ANGULAR_RATE) | (1u << IMCBF_VN_POSITION) |
                (1u << IMCBF_VN_VELOCITY) | (1u << IMCBF_VN_INS_STATUS);
    /* 10 m north, 20 m east, 5 m up; moving east 3 m/s and down 1 m/s; nose-right yaw rate */
    p.position_lla[0] = 47.0 + 10.0 / (IMCBF_APP_EARTH_RADIUS_M * M_PI / 180.0);
    p.position_lla[1] = 8.0 + 20.0 / (IMCBF_APP_EARTH_RADIUS_M * M_PI / 180.0 * cos(47.0 * M_PI / 180.0));
    p.position_lla[2] = 405.0;
    p.quaternion[0] = (imcbf_real_t)1.0;
    p.velocity_ned[1] = (imcbf_real_t)3.0;
    p.velocity_ned[2] = (imcbf_real_t)1.0;
    p.angular_rate[2] = (imcbf_real_t)0.5;
    p.ins_status = 0x0006;
    assert_int_equal(imcbf_app_nav_to_state(&acfg, &p, &x), IMCBF_OK);
    assert_true(fabs((double)x.p[0] - 10.0) < 1e-6 && fabs((double)x.p[1] + 20.0) < 1e-6 && fabs((double)x.p[2] - 5.0) < 1e-6);
    assert_true(fabs((double)x.v[1] + 3.0) < TEST_TOL && fabs((double)x.v[2] + 1.0) < TEST_TOL);
    assert_true(fabs((double)x.w[2] + 0.5) < TEST_TOL);
    /* a 90 deg yaw to the east in NED (q = [c, 0, 0, s]) is a yaw to the right, -z in NWU */
    p.quaternion[0] = (imcbf_real_t)0.7071067811865476;
    p.quaternion[3] = (imcbf_real_t)0.7071067811865476;
    assert_int_equal(imcbf_app_nav_to_state(&acfg, &p, &x), IMCBF_OK);
    assert_true((double)x.q[3] < -0.7);
    /* round trip through the inverse */
    assert_int_equal(imcbf_app_state_to_nav(&acfg, &x, 5, 0x0006, &p), IMCBF_OK);
    assert_int_equal(imcbf_app_nav_to_state(&acfg, &p, &y), IMCBF_OK);
    assert_memory_equal(&x.q, &y.q, sizeof x.q);
    for (int i = 0; i < 3; i++) assert_true(fabs((double)(x.p[i] - y.p[i])) < 1e-6);
    /* INS mode 1 (aligning) and 3 (GNSS lost) rejected by default; missing field rejected */
    p.ins_status = 0x0005;
    assert_int_equal(imcbf_app_nav_to_state(&acfg, &p, &y), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    p.ins_status = 0x0003;
    assert_int_equal(imcbf_app_nav_to_state(&acfg, &p, &y), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    p.ins_status = 0x0006;
    p.present &= (uint16_t)~(1u << IMCBF_VN_VELOCITY);
    assert_int_equal(imcbf_app_nav_to_state(&acfg, &p, &y), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    /* without an INS status field only an all-modes mask accepts the packet */
    p.present = (uint16_t)((1u << IMCBF_VN_QUATERNION) | (1u << IMCBF_VN_ANGULAR_RATE) | (1u << IMCBF_VN_POSITION) |
                           (1u << IMCBF_VN_VELOCITY));
    assert_int_equal(imcbf_app_nav_to_state(&acfg, &p, &y), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    acfg.ins_mode_mask = 0x0F;
    assert_int_equal(imcbf_app_nav_to_state(&acfg, &p, &y), IMCBF_OK);
    assert_int_equal(imcbf_app_nav_to_state(NULL, &p, &y), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_app_state_to_nav(&acfg, NULL, 0, 0, &p), IMCBF_ERR_NULL_POINTER);
}

/* ------------------------------------------------------------------ failsafe table */

/** Row 1: valid frame, disarmed or filter off: the frame goes out unchanged, bit for bit. */
static void test_row_passthrough(void **state)
{
    (void)state;
    for (int variant = 0; variant < 2; variant++) {
        setup_app(IMCBF_APP_RX_SBUS, 1);
        imcbf_rc_frame_t f;
        imcbf_quad_state_t x;
        uint8_t sent[IMCBF_SBUS_FRAME_LEN];
        toward_wall_state(&x); /* the filter would intervene here */
        sticks(&f, 0.6, 0.0, 5.0, 0.0, variant == 0 ? 0 : 1, variant == 0 ? 1 : 0);
        f.digital17 = 1;
        assert_int_equal(imcbf_sbus_encode(&f, sent), IMCBF_OK);
        send_rx(&f, 1000);
        send_nav(&x, 2000);
        assert_int_equal(cap.frames, 1U);
        assert_memory_equal(cap.last, sent, IMCBF_SBUS_FRAME_LEN);
        assert_int_equal(cap.tel.flags & IMCBF_APP_FLAG_ENFORCING, 0U);
        assert_int_not_equal(cap.tel.status, IMCBF_STATUS_PASSIVE); /* but it was computed */
    }
}

/** Row 1: armed and on; passive far from the fence (raw sticks), intervening near it. */
static void test_row_enforcing(void **state)
{
    (void)state;
    setup_app(IMCBF_APP_RX_SBUS, 1);
    imcbf_rc_frame_t f, out;
    imcbf_quad_state_t x;
    uint8_t sent[IMCBF_SBUS_FRAME_LEN];
    hover_state(&x);
    sticks(&f, 0.4, 0.3, -0.2, 0.1, 1, 1);
    assert_int_equal(imcbf_sbus_encode(&f, sent), IMCBF_OK);
    send_rx(&f, 1000);
    send_nav(&x, 2000); /* the first step has no certified plan yet: backup */
    assert_int_equal(cap.tel.status, IMCBF_STATUS_BACKUP);
    send_nav(&x, 4500);
    assert_int_equal(cap.tel.status, IMCBF_STATUS_PASSIVE);
    assert_int_not_equal(cap.tel.flags & IMCBF_APP_FLAG_ENFORCING, 0U);
    assert_memory_equal(cap.last, sent, IMCBF_SBUS_FRAME_LEN);
    /* toward the wall at 25 m/s, 4 m away, pilot pushing on: the output is the filter's */
    toward_wall_state(&x);
    sticks(&f, 0.6, 0.0, 5.0, 0.0, 1, 1);
    send_rx(&f, 3000);
    for (uint32_t k = 0; k < 4; k++) send_nav(&x, 4500 + 2500 * k);
    assert_true(cap.tel.status == IMCBF_STATUS_BACKUP || cap.tel.status == IMCBF_STATUS_BLENDED);
    decode_last(&out);
    imcbf_rc_frame_t expect = f;
    assert_int_equal(imcbf_app_input_to_channels(&acfg, &cap.tel.applied, &expect), IMCBF_OK);
    for (int c = 0; c < 16; c++) assert_int_equal(out.channels[c], expect.channels[c]);
    assert_true(out.channels[1] < f.channels[1]); /* less nose-down than the pilot */
    assert_int_equal(cap.tel.step_ticks, 7U);     /* the counter is read around the step */
}

/** Row 3: the failsafe flag (with or without frame lost): flags out unchanged, neutral pilot,
 *  switches latched. */
static void test_row_rx_failsafe(void **state)
{
    (void)state;
    for (int flag = 0; flag < 2; flag++) {
        setup_app(IMCBF_APP_RX_SBUS, 1);
        imcbf_rc_frame_t f, out;
        imcbf_quad_state_t x;
        hover_state(&x);
        sticks(&f, 0.5, 0.5, 0.5, 0.5, 1, 1);
        send_rx(&f, 1000);
        send_nav(&x, 2000);
        /* the receiver's failsafe frame: preset channels with the switches low */
        sticks(&f, 0.8, 1.0, 1.0, 1.0, 0, 0);
        f.failsafe = 1;
        f.frame_lost = (uint8_t)(flag == 0);
        send_rx(&f, 3000);
        send_nav(&x, 4500);
        decode_last(&out);
        assert_int_equal(out.failsafe, 1);
        assert_int_equal(out.frame_lost, f.frame_lost);
        assert_int_not_equal(cap.tel.flags & IMCBF_APP_FLAG_RX_FAILSAFE, 0U);
        assert_int_not_equal(cap.tel.flags & IMCBF_APP_FLAG_ARMED, 0U);     /* latched */
        assert_int_not_equal(cap.tel.flags & IMCBF_APP_FLAG_ENFORCING, 0U); /* latched */
        /* neutral pilot, far from the fence: passes as throttle 0, centred rates */
        assert_int_equal(cap.tel.status, IMCBF_STATUS_PASSIVE);
        assert_int_equal(out.channels[2], 172);
        assert_int_equal(out.channels[0], 992);
        assert_int_equal(out.channels[1], 992);
        assert_int_equal(out.channels[3], 992);
        assert_int_equal(out.channels[4], 172); /* non-stick channels as received */
    }
}

/** Row 2: SBUS frame lost only (one missed radio packet): a repeat of the last valid data, not a
 *  failsafe: the sticks and switches of the last frame without flags, frame lost passed on. */
static void test_row_rx_frame_lost(void **state)
{
    (void)state;
    setup_app(IMCBF_APP_RX_SBUS, 1);
    imcbf_rc_frame_t f, lost, out;
    imcbf_quad_state_t x;
    hover_state(&x);
    sticks(&f, 0.5, 0.2, -0.1, 0.0, 1, 1);
    send_rx(&f, 1000);
    send_nav(&x, 2000);
    send_nav(&x, 4500);
    assert_int_equal(cap.tel.status, IMCBF_STATUS_PASSIVE);
    /* a frame-lost frame with other channels: the last valid data is used */
    sticks(&lost, 0.9, 1.0, 1.0, 1.0, 0, 0);
    lost.frame_lost = 1;
    send_rx(&lost, 5000);
    send_nav(&x, 7000);
    decode_last(&out);
    assert_int_equal(out.frame_lost, 1);
    assert_int_equal(out.failsafe, 0);
    assert_int_equal(cap.tel.flags & IMCBF_APP_FLAG_RX_FAILSAFE, 0U);
    assert_int_not_equal(cap.tel.flags & IMCBF_APP_FLAG_RX_FRAME_LOST, 0U);
    assert_int_not_equal(cap.tel.flags & IMCBF_APP_FLAG_ENFORCING, 0U);
    assert_int_equal(cap.tel.status, IMCBF_STATUS_PASSIVE);
    for (int c = 0; c < 16; c++) assert_int_equal(out.channels[c], f.channels[c]);
    assert_true(out.channels[2] > 172); /* not the neutral throttle of a failsafe */
    /* frame lost before any frame without flags: nothing to repeat, neutral */
    setup_app(IMCBF_APP_RX_SBUS, 1);
    send_rx(&lost, 1000);
    send_nav(&x, 2000);
    decode_last(&out);
    assert_int_not_equal(cap.tel.flags & IMCBF_APP_FLAG_RX_FAILSAFE, 0U);
    assert_int_equal(cap.tel.flags & IMCBF_APP_FLAG_ARMED, 0U);
}

/** Row 3 at the fence: in receiver failsafe the filter keeps enforcing (free fall to the floor). */
static void test_row_rx_failsafe_freefall(void **state)
{
    (void)state;
    setup_app(IMCBF_APP_RX_SBUS, 1);
    imcbf_rc_frame_t f, out;
    imcbf_quad_state_t x;
    cl_level_state(&x, 0.0, 0.0, 1.5);
    x.v[2] = (imcbf_real_t)-12.0; /* 1 m above the 0.5 m floor at 12 m/s: the stop needs ~1 m */
    sticks(&f, 0.3, 0.0, 0.0, 0.0, 1, 1);
    send_rx(&f, 1000);
    f.failsafe = 1;
    send_rx(&f, 2000);
    for (uint32_t k = 0; k < 3; k++) send_nav(&x, 3000 + 2500 * k);
    assert_int_not_equal(cap.tel.status, IMCBF_STATUS_PASSIVE);
    decode_last(&out);
    assert_int_equal(out.failsafe, 1);
    assert_true(out.channels[2] > 172 + 1639 / 2); /* the backup brakes hard */
}

/** Row 3: no valid frame for rx_timeout_us: last frame with frame lost and failsafe set. */
static void test_row_rx_timeout(void **state)
{
    (void)state;
    setup_app(IMCBF_APP_RX_SBUS, 1);
    imcbf_rc_frame_t f, out;
    imcbf_quad_state_t x;
    hover_state(&x);
    sticks(&f, 0.5, 0.2, 0.0, 0.0, 1, 1);
    f.digital18 = 1;
    send_rx(&f, 1000);
    send_nav(&x, 2000);
    decode_last(&out);
    assert_int_equal(out.failsafe, 0);
    send_nav(&x, 1000 + acfg.rx_timeout_us); /* exactly the timeout: not yet lost */
    assert_int_equal(cap.tel.flags & IMCBF_APP_FLAG_RX_LOST, 0U);
    send_nav(&x, 1001 + acfg.rx_timeout_us);
    assert_int_not_equal(cap.tel.flags & IMCBF_APP_FLAG_RX_LOST, 0U);
    decode_last(&out);
    assert_int_equal(out.failsafe, 1);
    assert_int_equal(out.frame_lost, 1);
    assert_int_equal(out.digital18, 1);
    assert_int_equal(out.channels[2], 172); /* neutral pilot */
    assert_int_equal(out.channels[0], 992);
    /* a new valid frame ends it */
    send_rx(&f, 200000);
    send_nav(&x, 200500);
    decode_last(&out);
    assert_int_equal(out.failsafe, 0);
    assert_int_equal(cap.tel.flags & IMCBF_APP_FLAG_RX_LOST, 0U);
}

/** Row 4: no valid receiver frame since start: nothing is sent, disarmed, steps still run. */
static void test_row_no_rx(void **state)
{
    (void)state;
    setup_app(IMCBF_APP_RX_SBUS, 1);
    imcbf_quad_state_t x;
    hover_state(&x);
    for (uint32_t k = 0; k < 10; k++) send_nav(&x, 1000 + 2500 * k);
    assert_int_equal(cap.frames, 0U);
    assert_int_equal(cap.tels, 10U);
    assert_int_equal(cap.tel.flags & (IMCBF_APP_FLAG_ARMED | IMCBF_APP_FLAG_ENFORCING), 0U);
}

/** Row 5: no navigation since start: armed and on, the frame still passes unchanged. */
static void test_row_no_nav_yet(void **state)
{
    (void)state;
    setup_app(IMCBF_APP_RX_SBUS, 1);
    imcbf_rc_frame_t f;
    uint8_t sent[IMCBF_SBUS_FRAME_LEN];
    sticks(&f, 0.1, 0.0, 0.0, 0.0, 1, 1);
    assert_int_equal(imcbf_sbus_encode(&f, sent), IMCBF_OK);
    send_rx(&f, 1000);
    for (uint32_t t = 1500; t < 20000; t += 500) assert_int_equal(imcbf_app_poll(&app, t), IMCBF_OK);
    assert_true(cap.frames > 5U);
    assert_memory_equal(cap.last, sent, IMCBF_SBUS_FRAME_LEN);
    assert_int_equal(cap.tel.flags & IMCBF_APP_FLAG_ENFORCING, 0U);
    assert_int_not_equal(cap.tel.flags & IMCBF_APP_FLAG_NAV_STALE, 0U);
    assert_int_equal(cap.tels, cap.stale_tels);
    /* the first navigation packet starts the enforcing */
    imcbf_quad_state_t x;
    hover_state(&x);
    send_nav(&x, 20100);
    assert_int_not_equal(cap.tel.flags & IMCBF_APP_FLAG_ENFORCING, 0U);
}

/** Row 6: navigation stale: the app steps every period without a state; plan followed. */
static void test_row_nav_stale(void **state)
{
    (void)state;
    setup_app(IMCBF_APP_RX_SBUS, 1);
    imcbf_rc_frame_t f, out;
    imcbf_quad_state_t x;
    toward_wall_state(&x);
    x.p[0] = (imcbf_real_t)30.0;
    sticks(&f, 0.6, 0.0, 3.0, 0.0, 1, 1);
    send_rx(&f, 500);
    for (uint32_t k = 0; k < 8; k++) send_nav(&x, 1000 + 2500 * k);
    const uint32_t last_nav = 1000 + 2500 * 7;
    const uint32_t steps_before = cap.tels;
    /* within the stale limit: no extra step */
    assert_int_equal(imcbf_app_poll(&app, last_nav + acfg.nav_stale_us), IMCBF_OK);
    assert_int_equal(cap.tels, steps_before);
    /* poll every 500 us for 50 ms: one step per 2.5 ms period after the limit */
    for (uint32_t t = last_nav + 500; t <= last_nav + 50000; t += 500) assert_int_equal(imcbf_app_poll(&app, t), IMCBF_OK);
    assert_int_equal(cap.tels - steps_before, 20U);
    assert_int_equal(cap.stale_tels, 20U);
    assert_int_equal(cap.tel.status, IMCBF_STATUS_REJECTED_HOLD);
    assert_int_equal(cap.tel.time_us, last_nav + 50000);
    assert_int_not_equal(cap.tel.flags & IMCBF_APP_FLAG_NAV_STALE, 0U);
    decode_last(&out);
    assert_int_equal(out.failsafe, 0); /* receiver flags unchanged */
    /* the output follows the certified plan: braking (pitch back), not the pilot's push */
    assert_true(out.channels[1] < f.channels[1]);
    /* a stall longer than the catch-up: at most IMCBF_APP_MAX_CATCHUP steps, then the grid restarts */
    const uint32_t before = cap.tels;
    assert_int_equal(imcbf_app_poll(&app, last_nav + 1000000), IMCBF_OK);
    assert_int_equal(cap.tels - before, IMCBF_APP_MAX_CATCHUP);
    assert_int_equal(imcbf_app_poll(&app, last_nav + 1000000 + 2499), IMCBF_OK);
    assert_int_equal(cap.tels - before, IMCBF_APP_MAX_CATCHUP);
    /* navigation back: a normal step */
    send_nav(&x, last_nav + 1010000);
    assert_int_equal(cap.tel.flags & IMCBF_APP_FLAG_NAV_STALE, 0U);
}

/** Latency compensation: with nav_delay_s the filter steps at the packet's state predicted over
 *  its age with the inputs the app sent (imcbf_latency.h), so a drone flying toward the wall is
 *  judged closer than the packet says; with 0 it steps at the packet's state. Both see the same
 *  packets and sticks. */
static void test_latency_compensation(void **state)
{
    (void)state;
    double h_delay[2] = {0.0, 0.0};
    const double delays[2] = {0.0, 0.025};
    for (int k = 0; k < 2; k++) {
        memset(&cap, 0, sizeof cap);
        site_config(&acfg, IMCBF_APP_RX_SBUS);
        acfg.nav_delay_s = (imcbf_real_t)delays[k];
        acfg.output_decimation = 1U;
        /* the exact model (h_I moves with the position alone) declaring the 25 ms it is given */
        imcbf_exact_model_config(&fcfg);
        fcfg.settings.latency_s = (imcbf_real_t)0.025;
        const imcbf_app_io_t io = {on_frame, on_tel, counter, &cap, NULL};
        assert_int_equal(imcbf_app_init(&app, &acfg, &fcfg, plan, TEST_PLAN_LEN, &io), IMCBF_OK);
        imcbf_rc_frame_t f;
        imcbf_quad_state_t x;
        toward_wall_state(&x);
        x.p[0] = (imcbf_real_t)40.0;
        sticks(&f, 0.33, 0.0, 0.0, 0.0, 1, 1);
        send_rx(&f, 500);
        /* 97.5 ms: the filter holds until its history covers the 25 ms (10 steps), then steps on the compensated state */
        for (uint32_t j = 0; j < 40; j++) send_nav(&x, 1000 + 2500 * j);
        h_delay[k] = (double)cap.tel.h_implicit;
    }
    print_message("  h_I at the last step: no compensation %.4f m, 25 ms compensated %.4f m\n", h_delay[0], h_delay[1]);
    /* the compensated state is 25 ms farther along toward the wall at 25 m/s: h_I 0.625 m smaller */
    assert_true(fabs((h_delay[0] - h_delay[1]) - 0.625) < 0.02);
    /* a delay beyond the filter's declared latency bound is refused, naming the field: the
     * exact-model settings declare 0 +- 2.5 ms */
    imcbf_config_t exact;
    imcbf_exact_model_config(&exact);
    const char *field = NULL;
    site_config(&acfg, IMCBF_APP_RX_SBUS);
    acfg.nav_delay_s = (imcbf_real_t)0.025;
    assert_int_equal(imcbf_app_check_config(&acfg, &exact, &field), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    assert_non_null(strstr(field, "nav_delay_s"));
    assert_int_equal(imcbf_app_init(&app, &acfg, &exact, plan, TEST_PLAN_LEN, NULL), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    assert_int_equal(imcbf_app_check_config(&acfg, &fcfg, &field), IMCBF_OK);
    imcbf_default_config(&fcfg); /* the default declares 25 +- 2.5 ms */
    assert_int_equal(imcbf_app_check_config(&acfg, &fcfg, &field), IMCBF_OK);
    /* a delay beyond the library's limit is an invalid configuration */
    site_config(&acfg, IMCBF_APP_RX_SBUS);
    acfg.nav_delay_s = (imcbf_real_t)0.5;
    assert_int_equal(imcbf_app_init(&app, &acfg, &fcfg, plan, TEST_PLAN_LEN, NULL), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
}

/** Row 7: bad navigation packets are dropped, counted, and do not refresh the navigation time. */
static void test_row_bad_nav(void **state)
{
    (void)state;
    setup_app(IMCBF_APP_RX_SBUS, 1);
    imcbf_quad_state_t x;
    uint8_t b[IMCBF_VN_MAX_PACKET];
    hover_state(&x);
    send_nav(&x, 1000);
    assert_int_equal(cap.tels, 1U);
    uint32_t n = nav_bytes(&x, 0x0006, b);
    b[10] ^= 0x40; /* CRC error */
    assert_int_equal(imcbf_app_nav_bytes(&app, b, n, 3500), IMCBF_OK);
    n = nav_bytes(&x, 0x0005, b); /* INS aligning */
    assert_int_equal(imcbf_app_nav_bytes(&app, b, n, 3600), IMCBF_OK);
    assert_int_equal(cap.tels, 1U);
    imcbf_app_counters_t k;
    imcbf_app_counters(&app, &k);
    assert_int_equal(k.nav_packets, 1U);
    assert_int_equal(k.nav_rejected, 1U);
    assert_int_equal(imcbf_app_poll(&app, 1000 + acfg.nav_stale_us + 1), IMCBF_OK);
    assert_int_equal(cap.stale_tels, 1U);
    /* a NaN velocity on the wire (correct CRC): the decoder drops the packet, so no step runs on
     * it and the app stays defined (the filter never sees a non-finite measurement) */
    const uint32_t tels_before = cap.tels;
    n = nav_bytes_nan_velocity(&x, 0x0006, b);
    assert_int_equal(imcbf_app_nav_bytes(&app, b, n, 6000), IMCBF_OK);
    assert_int_equal(cap.tels, tels_before);
    imcbf_app_counters(&app, &k);
    assert_int_equal(k.nav_packets, 1U);
}

/** Row 8: corrupted receiver bytes: no frame from garbage, resynchronisation after an idle gap. */
static void test_row_rx_garbage(void **state)
{
    (void)state;
    setup_app(IMCBF_APP_RX_SBUS, 1);
    imcbf_rc_frame_t f;
    uint8_t b[IMCBF_SBUS_FRAME_LEN];
    uint64_t rng = 12345;
    uint8_t junk[200];
    for (int i = 0; i < 200; i++) junk[i] = (uint8_t)(cl_uniform(&rng) * 256.0);
    junk[0] = 0x0F;
    assert_int_equal(imcbf_app_rx_bytes(&app, junk, 13, 1000), IMCBF_OK); /* a cut frame */
    sticks(&f, 0.5, 0.0, 0.0, 0.0, 1, 1);
    assert_int_equal(imcbf_sbus_encode(&f, b), IMCBF_OK);
    b[24] = 0x77; /* bad footer */
    assert_int_equal(imcbf_app_rx_bytes(&app, b, 25, 1100), IMCBF_OK);
    imcbf_app_counters_t k;
    imcbf_app_counters(&app, &k);
    assert_int_equal(k.rx_frames, 0U);
    /* after an idle gap (> 1 ms) a good frame decodes */
    send_rx(&f, 5000);
    imcbf_app_counters(&app, &k);
    assert_int_equal(k.rx_frames, 1U);
    assert_int_equal(app.armed, 1U);
}

/** Output decimation (SBUS default 2) and the CRSF output path. */
static void test_decimation_and_crsf(void **state)
{
    (void)state;
    imcbf_quad_state_t x;
    imcbf_rc_frame_t f;
    hover_state(&x);
    setup_app(IMCBF_APP_RX_SBUS, 2);
    sticks(&f, 0.4, 0.0, 0.0, 0.0, 1, 1);
    send_rx(&f, 500);
    for (uint32_t k = 0; k < 10; k++) send_nav(&x, 1000 + 2500 * k);
    assert_int_equal(cap.frames, 5U);
    setup_app(IMCBF_APP_RX_CRSF, 1);
    sticks(&f, 0.4, 0.1, 0.0, 0.0, 1, 1);
    send_rx(&f, 500);
    send_nav(&x, 1000);
    send_nav(&x, 3500);
    assert_int_equal(cap.tel.status, IMCBF_STATUS_PASSIVE);
    assert_int_equal(cap.frames, 2U);
    assert_int_equal(cap.last_len, IMCBF_CRSF_RC_FRAME_LEN);
    uint8_t expect[IMCBF_CRSF_RC_FRAME_LEN];
    assert_int_equal(imcbf_crsf_encode_rc(&f, expect), IMCBF_OK);
    assert_memory_equal(cap.last, expect, IMCBF_CRSF_RC_FRAME_LEN);
    /* CRSF timeout: the output stops (a CRSF RC frame has no failsafe flag), so that the flight
       controller's own receiver-loss failsafe fires; a valid frame starts it again */
    send_nav(&x, 500 + acfg.rx_timeout_us + 1000);
    assert_int_not_equal(cap.tel.flags & IMCBF_APP_FLAG_RX_LOST, 0U);
    for (uint32_t k = 1; k <= 20; k++) send_nav(&x, 500 + acfg.rx_timeout_us + 1000 + 2500 * k);
    for (uint32_t t = 200000; t <= 400000; t += 500) assert_int_equal(imcbf_app_poll(&app, t), IMCBF_OK);
    assert_int_equal(cap.frames, 2U);
    send_rx(&f, 400100);
    send_nav(&x, 400500);
    assert_int_equal(cap.tel.flags & IMCBF_APP_FLAG_RX_LOST, 0U);
    assert_int_equal(cap.frames, 3U);
    assert_int_equal(cap.last_len, IMCBF_CRSF_RC_FRAME_LEN);
}

/** CRSF link statistics: forwarded byte for byte as soon as they complete, between the RC frames
 *  the steps send; not before the first RC frame, nor after the receiver timeout (the flight
 *  controller must hear nothing to fail safe), again once RC frames return; frames with a bad
 *  CRC or length, or cut, are dropped and counted; the RC output is unchanged by them. */
static void test_crsf_link_statistics(void **state)
{
    (void)state;
    imcbf_quad_state_t x;
    imcbf_rc_frame_t f;
    imcbf_app_counters_t k;
    uint8_t lf[IMCBF_CRSF_LINK_STATISTICS_FRAME_LEN];
    uint8_t rc[IMCBF_CRSF_RC_FRAME_LEN];
    hover_state(&x);
    setup_app(IMCBF_APP_RX_CRSF, 1);
    sticks(&f, 0.4, 0.1, 0.0, 0.0, 1, 1);
    assert_int_equal(imcbf_crsf_encode_rc(&f, rc), IMCBF_OK);
    link_frame(97, lf);
    /* before any RC frame: held */
    assert_int_equal(imcbf_app_rx_bytes(&app, lf, sizeof lf, 200), IMCBF_OK);
    assert_int_equal(cap.frames, 0U);
    imcbf_app_counters(&app, &k);
    assert_int_equal(k.link_held, 1U);
    assert_int_equal(k.link_out, 0U);
    /* RC then link statistics in one read: the link frame goes out at once, unchanged */
    uint8_t both[IMCBF_CRSF_RC_FRAME_LEN + IMCBF_CRSF_LINK_STATISTICS_FRAME_LEN];
    memcpy(both, rc, sizeof rc);
    memcpy(&both[sizeof rc], lf, sizeof lf);
    assert_int_equal(imcbf_app_rx_bytes(&app, both, sizeof both, 500), IMCBF_OK);
    assert_int_equal(cap.frames, 1U);
    assert_int_equal(cap.last_len, IMCBF_CRSF_LINK_STATISTICS_FRAME_LEN);
    assert_memory_equal(cap.last, lf, sizeof lf);
    /* the steps still send the RC frame, byte for byte as without link statistics */
    send_nav(&x, 1000);
    send_nav(&x, 1500);
    assert_int_equal(cap.tel.status, IMCBF_STATUS_PASSIVE);
    assert_int_equal(cap.frames, 3U);
    assert_int_equal(cap.last_len, IMCBF_CRSF_RC_FRAME_LEN);
    assert_memory_equal(cap.last, rc, sizeof rc);
    imcbf_app_counters(&app, &k);
    assert_int_equal(k.rx_frames, 1U);
    assert_int_equal(k.frames_out, 2U);
    assert_int_equal(k.link_out, 1U);
    /* a changed payload (LQ 12 %) is forwarded as it is */
    link_frame(12, lf);
    assert_int_equal(imcbf_app_rx_bytes(&app, lf, sizeof lf, 2000), IMCBF_OK);
    assert_int_equal(cap.frames, 4U);
    assert_memory_equal(cap.last, lf, sizeof lf);
    /* bad CRC, bad length (good CRC), cut short by an RC frame: nothing forwarded, counted */
    {
        uint8_t bad[IMCBF_CRSF_LINK_STATISTICS_FRAME_LEN + 1U];
        memcpy(bad, lf, sizeof lf);
        bad[5] ^= 0x10;
        assert_int_equal(imcbf_app_rx_bytes(&app, bad, sizeof lf, 2100), IMCBF_OK);
        assert_int_equal(app.crsf.crc_errors, 1U);
        memcpy(bad, lf, sizeof lf);
        bad[1] = 13; /* an 11-byte payload */
        bad[13] = 0x55;
        bad[14] = imcbf_crc8_dvb_s2(&bad[2], 12);
        assert_int_equal(imcbf_app_rx_bytes(&app, bad, sizeof bad, 2200), IMCBF_OK);
        assert_int_equal(app.crsf.length_errors, 1U);
        assert_int_equal(imcbf_app_rx_bytes(&app, lf, 9, 2300), IMCBF_OK);
        assert_int_equal(cap.frames, 4U);
        assert_int_equal(imcbf_app_rx_bytes(&app, rc, sizeof rc, 2400), IMCBF_OK);
        assert_int_equal(cap.frames, 4U);
        assert_true(app.crsf.crc_errors >= 2U);
        imcbf_app_counters(&app, &k);
        assert_int_equal(k.rx_frames, 2U); /* the RC frame after the cut one was taken */
        assert_int_equal(k.link_out, 2U);
    }
    /* receiver timeout: the RC output stops and so do the link statistics */
    const uint32_t late = 2400 + acfg.rx_timeout_us + 1000;
    send_nav(&x, late);
    assert_int_not_equal(cap.tel.flags & IMCBF_APP_FLAG_RX_LOST, 0U);
    const uint32_t before = cap.frames;
    assert_int_equal(imcbf_app_rx_bytes(&app, lf, sizeof lf, late + 100), IMCBF_OK);
    assert_int_equal(imcbf_app_rx_bytes(&app, lf, sizeof lf, late + 5000), IMCBF_OK);
    send_nav(&x, late + 5500);
    assert_int_equal(cap.frames, before);
    imcbf_app_counters(&app, &k);
    assert_int_equal(k.link_held, 3U);
    /* RC frames again: link statistics pass again */
    assert_int_equal(imcbf_app_rx_bytes(&app, both, sizeof both, late + 6000), IMCBF_OK);
    assert_int_equal(cap.frames, before + 1U);
    assert_memory_equal(cap.last, &both[sizeof rc], sizeof lf);
    /* SBUS: a byte sequence that is a CRSF link frame is no SBUS frame, nothing goes out */
    setup_app(IMCBF_APP_RX_SBUS, 1);
    sticks(&f, 0.4, 0.0, 0.0, 0.0, 1, 1);
    send_rx(&f, 500);
    assert_int_equal(imcbf_app_rx_bytes(&app, lf, sizeof lf, 600), IMCBF_OK);
    assert_int_equal(cap.frames, 0U);
    imcbf_app_counters(&app, &k);
    assert_int_equal(k.link_out + k.link_held, 0U);
    /* no frame callback: counted as nothing forwarded, no crash */
    memset(&cap, 0, sizeof cap);
    site_config(&acfg, IMCBF_APP_RX_CRSF);
    const imcbf_app_io_t io = {NULL, NULL, NULL, &cap, NULL};
    assert_int_equal(imcbf_app_init(&app, &acfg, &fcfg, plan, TEST_PLAN_LEN, &io), IMCBF_OK);
    assert_int_equal(imcbf_app_rx_bytes(&app, both, sizeof both, 500), IMCBF_OK);
    imcbf_app_counters(&app, &k);
    assert_int_equal(k.link_out, 0U);
    assert_int_equal(k.link_held, 0U);
}

/** Receiver byte errors (parity, framing, noise): the frame in progress is dropped; SBUS drops
 *  every byte up to the next idle gap; CRSF restarts its decoder. */
static void test_row_rx_byte_error(void **state)
{
    (void)state;
    imcbf_rc_frame_t f;
    imcbf_app_counters_t k;
    uint8_t b[IMCBF_CRSF_RC_FRAME_LEN];
    setup_app(IMCBF_APP_RX_SBUS, 1);
    sticks(&f, 0.4, 0.0, 0.0, 0.0, 1, 1);
    assert_int_equal(imcbf_sbus_encode(&f, b), IMCBF_OK);
    assert_int_equal(imcbf_app_rx_bytes(&app, b, 10, 1000), IMCBF_OK);
    assert_int_equal(imcbf_app_rx_error(&app, 1000), IMCBF_OK);
    assert_int_equal(imcbf_app_rx_bytes(&app, &b[11], IMCBF_SBUS_FRAME_LEN - 11U, 1000), IMCBF_OK);
    /* the same frame again without an idle gap: still dropped */
    assert_int_equal(imcbf_app_rx_bytes(&app, b, IMCBF_SBUS_FRAME_LEN, 1500), IMCBF_OK);
    imcbf_app_counters(&app, &k);
    assert_int_equal(k.rx_frames, 0U);
    assert_int_equal(k.rx_errors, 1U);
    /* after the idle gap the next frame is taken */
    assert_int_equal(imcbf_app_rx_bytes(&app, b, IMCBF_SBUS_FRAME_LEN, 8500), IMCBF_OK);
    imcbf_app_counters(&app, &k);
    assert_int_equal(k.rx_frames, 1U);
    /* CRSF: an error in the middle of a frame drops it; the next frame is taken at once */
    setup_app(IMCBF_APP_RX_CRSF, 1);
    assert_int_equal(imcbf_crsf_encode_rc(&f, b), IMCBF_OK);
    assert_int_equal(imcbf_app_rx_bytes(&app, b, 12, 1000), IMCBF_OK);
    assert_int_equal(imcbf_app_rx_error(&app, 1000), IMCBF_OK);
    assert_int_equal(imcbf_app_rx_bytes(&app, &b[13], IMCBF_CRSF_RC_FRAME_LEN - 13U, 1000), IMCBF_OK);
    imcbf_app_counters(&app, &k);
    assert_int_equal(k.rx_frames, 0U);
    assert_int_equal(imcbf_app_rx_bytes(&app, b, IMCBF_CRSF_RC_FRAME_LEN, 1100), IMCBF_OK);
    imcbf_app_counters(&app, &k);
    assert_int_equal(k.rx_frames, 1U);
    assert_int_equal(imcbf_app_rx_error(NULL, 0), IMCBF_ERR_NULL_POINTER);
    static imcbf_app_t fresh;
    memset(&fresh, 0, sizeof fresh);
    assert_int_equal(imcbf_app_rx_error(&fresh, 0), IMCBF_ERR_NOT_INITIALISED);
}

/** Garbage and hostile packets on both UARTs, random time steps: every output stays defined. */
static void test_random_input(void **state)
{
    (void)state;
    setup_app(IMCBF_APP_RX_SBUS, 1);
    uint64_t rng = 777;
    uint32_t t = 1000;
    uint8_t b[IMCBF_VN_MAX_PACKET];
    for (uint32_t it = 0; it < 20000; it++) {
        const double r = cl_uniform(&rng);
        t += (uint32_t)(cl_uniform(&rng) * 3000.0);
        assert_int_equal(imcbf_app_poll(&app, t), IMCBF_OK);
        if (r < 0.15) {
            /* a valid navigation packet of a random, possibly absurd state */
            imcbf_quad_state_t x;
            hover_state(&x);
            const double pick = cl_uniform(&rng);
            x.p[0] = (imcbf_real_t)((cl_uniform(&rng) - 0.5) * 200.0);
            x.v[0] = (imcbf_real_t)((cl_uniform(&rng) - 0.5) * 80.0);
            if (pick > 0.9) x.q[0] = (imcbf_real_t)5.0;
            const uint16_t ins = (uint16_t)(cl_uniform(&rng) < 0.9 ? 6 : 5);
            const uint32_t n = (pick < 0.1) ? nav_bytes_nan_velocity(&x, ins, b) : nav_bytes(&x, ins, b);
            assert_int_equal(imcbf_app_nav_bytes(&app, b, n, t), IMCBF_OK);
        } else if (r < 0.3) {
            /* a valid receiver frame with random channels and flags */
            imcbf_rc_frame_t f;
            memset(&f, 0, sizeof f);
            for (int c = 0; c < 16; c++) f.channels[c] = (uint16_t)(cl_uniform(&rng) * 2048.0);
            f.failsafe = (uint8_t)(cl_uniform(&rng) < 0.2);
            f.frame_lost = (uint8_t)(cl_uniform(&rng) < 0.2);
            send_rx(&f, t);
        } else {
            const uint32_t n = 1U + (uint32_t)(cl_uniform(&rng) * 63.0);
            for (uint32_t i = 0; i < n; i++) b[i] = (uint8_t)(cl_uniform(&rng) * 256.0);
            if (r < 0.65) {
                assert_int_equal(imcbf_app_rx_bytes(&app, b, n, t), IMCBF_OK);
            } else {
                assert_int_equal(imcbf_app_nav_bytes(&app, b, n, t), IMCBF_OK);
            }
        }
        if (cap.last_len > 0) {
            imcbf_rc_frame_t out;
            decode_last(&out); /* every frame sent is a well-formed SBUS frame */
        }
        assert_true(cap.tel.lambda >= 0 && cap.tel.lambda <= 1);
    }
    assert_true(cap.tels > 1000U && cap.stale_tels > 100U && cap.frames > 1000U);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_config),
        cmocka_unit_test(test_check_config),
        cmocka_unit_test(test_prearm_failure),
        cmocka_unit_test(test_vn_commands),
        cmocka_unit_test(test_rate_curve),
        cmocka_unit_test(test_nav_frames),
        cmocka_unit_test(test_row_passthrough),
        cmocka_unit_test(test_row_enforcing),
        cmocka_unit_test(test_row_rx_failsafe),
        cmocka_unit_test(test_row_rx_frame_lost),
        cmocka_unit_test(test_row_rx_byte_error),
        cmocka_unit_test(test_row_rx_failsafe_freefall),
        cmocka_unit_test(test_row_rx_timeout),
        cmocka_unit_test(test_row_no_rx),
        cmocka_unit_test(test_row_no_nav_yet),
        cmocka_unit_test(test_row_nav_stale),
        cmocka_unit_test(test_latency_compensation),
        cmocka_unit_test(test_row_bad_nav),
        cmocka_unit_test(test_row_rx_garbage),
        cmocka_unit_test(test_decimation_and_crsf),
        cmocka_unit_test(test_crsf_link_statistics),
        cmocka_unit_test(test_random_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
