/* SPDX-License-Identifier: Apache-2.0 */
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

/** The app with a site, the sensor confirmed, output through frame_fn; decimation 0 keeps the
 *  protocol's default. */
static void setup_app_with(imcbf_app_rx_protocol_t proto, uint32_t decimation, imcbf_app_nav_loss_action_t action,
                           imcbf_app_frame_fn frame_fn)
{
    memset(&cap, 0, sizeof cap);
    site_config(&acfg, proto);
    if (decimation != 0U) acfg.output_decimation = decimation;
    acfg.nav_loss_action = action;
    imcbf_default_config(&fcfg);
    const imcbf_app_io_t io = {frame_fn, on_tel, counter, &cap, NULL, NULL};
    assert_int_equal(imcbf_app_init(&app, &acfg, &fcfg, plan, TEST_PLAN_LEN, &io), IMCBF_OK);
    assert_int_equal(imcbf_app_set_sensor_ready(&app, 1U), IMCBF_OK);
}

static void setup_app(imcbf_app_rx_protocol_t proto, uint32_t decimation)
{
    setup_app_with(proto, decimation, IMCBF_APP_NAV_LOSS_FC_FAILSAFE, on_frame);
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

/** Exactly one SBUS frame in b. */
static void decode_sbus(const uint8_t *b, uint32_t len, imcbf_rc_frame_t *out)
{
    assert_int_equal(len, IMCBF_SBUS_FRAME_LEN);
    imcbf_sbus_decoder_t d;
    imcbf_sbus_decoder_init(&d);
    uint32_t got = 0;
    for (uint32_t i = 0; i < len; i++) {
        uint32_t r = 0;
        assert_int_equal(imcbf_sbus_push(&d, b[i], out, &r), IMCBF_OK);
        got += r;
    }
    assert_int_equal(got, 1U);
}

static void decode_last(imcbf_rc_frame_t *out) { decode_sbus(cap.last, cap.last_len, out); }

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
    /* a protocol outside the table gives SBUS's row */
    site_config(&c, (imcbf_app_rx_protocol_t)IMCBF_APP_RX_PROTOCOLS);
    assert_int_equal(c.rx_protocol, IMCBF_APP_RX_SBUS);
    assert_int_equal(c.output_decimation, 2U);
    imcbf_app_default_config(NULL, IMCBF_APP_RX_SBUS);
    assert_int_equal(imcbf_app_validate_config(NULL), IMCBF_ERR_NULL_POINTER);
    struct { const char *what; void (*edit)(imcbf_app_config_t *); } bad[] = {
        {"protocol", NULL}, {"dup", NULL}, {"ch16", NULL}, {"super", NULL}, {"rate", NULL},
        {"dec0", NULL}, {"dec17", NULL}, {"rx_to", NULL}, {"nav_to", NULL}, {"origin", NULL},
        {"loss<=stale", NULL}, {"loss>10s", NULL}, {"action", NULL}, {"recover", NULL}, {"ground", NULL},
        {"ins", NULL}};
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
        case 10: c.nav_loss_us = c.nav_stale_us; break;
        case 11: c.nav_loss_us = 10000001; break;
        case 12: c.nav_loss_action = (imcbf_app_nav_loss_action_t)2; break;
        case 13: c.nav_recover_us = 10000001; break;
        case 14: c.ground_allowance_m = (imcbf_real_t)-0.1; break;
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
    /* the timing against the filter's settings: stale timeout at least two control periods,
     * the loss time within the certified plan's horizon (1.8 s by default) */
    c.ch_pitch = 1;
    const char *why = NULL;
    struct { uint32_t *field; uint32_t bad, limit; const char *name; } timing[2] = {
        {&c.nav_stale_us, 4999U, 5000U, "nav_stale_us"}, {&c.nav_loss_us, 1800001U, 1800000U, "nav_loss_us"}};
    for (size_t i = 0; i < 2; i++) {
        /* valid alone, refused with the filter's settings and named; the limit itself accepted */
        *timing[i].field = timing[i].bad;
        assert_int_equal(imcbf_app_validate_config(&c), IMCBF_OK);
        assert_int_equal(imcbf_app_init(&fresh, &c, &fcfg, plan, TEST_PLAN_LEN, NULL), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
        assert_int_equal(imcbf_app_check_config(&c, &fcfg, &why), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
        assert_non_null(strstr(why, timing[i].name));
        *timing[i].field = timing[i].limit;
        assert_int_equal(imcbf_app_check_config(&c, &fcfg, &why), IMCBF_OK);
    }
    site_config(&c, IMCBF_APP_RX_SBUS);
    /* the sensor confirmation: 0 or 1 only */
    assert_int_equal(imcbf_app_set_sensor_ready(NULL, 1U), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_app_set_sensor_ready(&fresh, 1U), IMCBF_ERR_NOT_INITIALISED);
    /* init without callbacks works and steps silently */
    assert_int_equal(imcbf_app_init(&fresh, &c, &fcfg, plan, TEST_PLAN_LEN, NULL), IMCBF_OK);
    assert_int_equal(imcbf_app_poll(&fresh, 0), IMCBF_OK);
    imcbf_app_counters_t k;
    imcbf_app_counters(&fresh, &k);
    assert_int_equal(k.stale_steps, 1U);
    assert_int_equal(imcbf_app_set_sensor_ready(&fresh, 2U), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    assert_int_equal(imcbf_app_set_sensor_ready(&fresh, 1U), IMCBF_OK);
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
        const imcbf_app_io_t io = {on_frame, on_tel, counter, &cap, on_error, NULL};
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
    const imcbf_app_io_t io = {on_frame, NULL, NULL, &cap, NULL, NULL};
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
    assert_int_equal(imcbf_app_vn_command(IMCBF_APP_VN_READ_ASYNC, 921600U, buf, sizeof buf), 14U);
    assert_memory_equal(buf, "$VNRRG,06*", 10);
    assert_int_equal(imcbf_app_vn_command(IMCBF_APP_VN_READ_BINARY, 921600U, buf, sizeof buf), 14U);
    assert_memory_equal(buf, "$VNRRG,75*", 10);
    assert_int_equal(imcbf_app_vn_command(IMCBF_APP_VN_READ_BAUD, 921600U, buf, sizeof buf), 14U);
    assert_memory_equal(buf, "$VNRRG,05*", 10);
    assert_int_equal(imcbf_app_vn_command(IMCBF_APP_VN_ALL_COMMANDS, 921600U, buf, sizeof buf), 0U);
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
    send_nav(&x, 6500); /* SBUS frames keep 4 ms between their starts */
    assert_int_equal(cap.tel.status, IMCBF_STATUS_PASSIVE);
    assert_int_not_equal(cap.tel.flags & IMCBF_APP_FLAG_ENFORCING, 0U);
    assert_memory_equal(cap.last, sent, IMCBF_SBUS_FRAME_LEN);
    /* toward the wall at 25 m/s, 4 m away, pilot pushing on: the output is the filter's */
    toward_wall_state(&x);
    sticks(&f, 0.6, 0.0, 5.0, 0.0, 1, 1);
    send_rx(&f, 3000);
    for (uint32_t k = 0; k < 4; k++) send_nav(&x, 11000 + 4000 * k);
    assert_true(cap.tel.status == IMCBF_STATUS_BACKUP || cap.tel.status == IMCBF_STATUS_BLENDED);
    decode_last(&out);
    imcbf_rc_frame_t expect = f;
    assert_int_equal(imcbf_app_input_to_channels(&acfg, &cap.tel.applied, &expect), IMCBF_OK);
    for (int c = 0; c < 16; c++) assert_int_equal(out.channels[c], expect.channels[c]);
    assert_true(out.channels[1] < f.channels[1]); /* less nose-down than the pilot */
    assert_int_equal(cap.tel.step_ticks, 7U);     /* the counter is read around the step */
    assert_int_equal(cap.tel.flags & IMCBF_APP_FLAG_DEADLINE_MISS, 0U); /* no budget: no check */
    assert_int_equal(cap.tel.link_lq, IMCBF_APP_LINK_NONE);            /* SBUS: no link statistics */
}

/** The step budget: a step longer than step_budget_ticks is flagged and counted, one within it
 *  is not. */
static void test_deadline_miss(void **state)
{
    (void)state;
    imcbf_quad_state_t x;
    hover_state(&x);
    for (uint32_t budget = 6U; budget <= 7U; budget++) {
        memset(&cap, 0, sizeof cap);
        site_config(&acfg, IMCBF_APP_RX_SBUS);
        acfg.step_budget_ticks = budget; /* the fake counter gives 7 ticks a step */
        imcbf_default_config(&fcfg);
        const imcbf_app_io_t io = {on_frame, on_tel, counter, &cap, NULL, NULL};
        assert_int_equal(imcbf_app_init(&app, &acfg, &fcfg, plan, TEST_PLAN_LEN, &io), IMCBF_OK);
        for (uint32_t k = 0; k < 3; k++) send_nav(&x, 1000 + 2500 * k);
        imcbf_app_counters_t c;
        imcbf_app_counters(&app, &c);
        assert_int_equal(cap.tel.step_ticks, 7U);
        assert_int_equal(c.deadline_misses, budget < 7U ? 3U : 0U);
        assert_int_equal((cap.tel.flags & IMCBF_APP_FLAG_DEADLINE_MISS) != 0U, budget < 7U);
    }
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
        send_nav(&x, 6500);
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
    send_nav(&x, 5001 + acfg.rx_timeout_us); /* the next frame, IMCBF_APP_SBUS_SPACING_US later */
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

/** Row 5: no navigation since start: the frame passes, but arming is refused (arm channel low)
 *  and stays refused after navigation arrives, until the pilot turns the arm switch off. */
static void test_row_no_nav_yet(void **state)
{
    (void)state;
    setup_app(IMCBF_APP_RX_SBUS, 1);
    imcbf_rc_frame_t f, out;
    sticks(&f, 0.1, 0.0, 0.0, 0.0, 1, 1);
    send_rx(&f, 1000);
    for (uint32_t t = 1500; t < 40000; t += 500) assert_int_equal(imcbf_app_poll(&app, t), IMCBF_OK);
    assert_true(cap.frames > 5U);
    decode_last(&out);
    assert_int_equal(out.channels[acfg.ch_arm], IMCBF_APP_DISARMED_VALUE);
    for (uint32_t c = 0; c < 16; c++) {
        if (c != acfg.ch_arm) assert_int_equal(out.channels[c], f.channels[c]);
    }
    assert_int_equal(cap.tel.flags & IMCBF_APP_FLAG_ENFORCING, 0U);
    assert_int_not_equal(cap.tel.flags & IMCBF_APP_FLAG_ARM_REFUSED, 0U);
    assert_int_equal(cap.tel.arm_refusal, IMCBF_APP_REFUSE_NO_NAV);
    assert_int_not_equal(cap.tel.flags & IMCBF_APP_FLAG_NAV_STALE, 0U);
    assert_int_equal(cap.tels, cap.stale_tels);
    /* navigation arrives: the refusal stands (no arm edge the pilot did not make) */
    imcbf_quad_state_t x;
    hover_state(&x);
    send_nav(&x, 40100);
    decode_last(&out);
    assert_int_equal(out.channels[acfg.ch_arm], IMCBF_APP_DISARMED_VALUE);
    assert_int_equal(cap.tel.flags & IMCBF_APP_FLAG_ENFORCING, 0U);
    /* the pilot disarms and arms again: arming passes, the filter enforces */
    sticks(&f, 0.1, 0.0, 0.0, 0.0, 0, 1);
    send_rx(&f, 41000);
    send_nav(&x, 42600);
    assert_int_equal(cap.tel.arm_refusal, 0U);
    sticks(&f, 0.1, 0.0, 0.0, 0.0, 1, 1);
    send_rx(&f, 43000);
    send_nav(&x, 47100);
    decode_last(&out);
    assert_int_equal(out.channels[acfg.ch_arm], f.channels[acfg.ch_arm]);
    assert_int_not_equal(cap.tel.flags & IMCBF_APP_FLAG_ENFORCING, 0U);
    assert_int_equal(cap.tel.flags & IMCBF_APP_FLAG_ARM_REFUSED, 0U);
    imcbf_app_counters_t k;
    imcbf_app_counters(&app, &k);
    assert_int_equal(k.arm_refusals, 1U);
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
        const imcbf_app_io_t io = {on_frame, on_tel, counter, &cap, NULL, NULL};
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
    /* stale after nav_stale_us: the steps of the periods since the last packet catch up */
    assert_int_equal(imcbf_app_poll(&app, 1000 + acfg.nav_stale_us - 1), IMCBF_OK);
    assert_int_equal(cap.stale_tels, 0U);
    assert_int_equal(imcbf_app_poll(&app, 1000 + acfg.nav_stale_us + 1), IMCBF_OK);
    assert_int_equal(cap.stale_tels, (acfg.nav_stale_us + 1U) / 2500U);
    /* a NaN velocity on the wire (correct CRC): the decoder drops the packet, so no step runs on
     * it and the app stays defined (the filter never sees a non-finite measurement) */
    const uint32_t tels_before = cap.tels;
    n = nav_bytes_nan_velocity(&x, 0x0006, b);
    assert_int_equal(imcbf_app_nav_bytes(&app, b, n, 1000 + acfg.nav_stale_us + 100), IMCBF_OK);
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
    /* the link statistics reach the telemetry: uplink LQ 97 %, RSSI of antenna 1 (active) -48 dBm */
    assert_int_equal(cap.tel.link_lq, 97U);
    assert_int_equal(cap.tel.link_rssi, 48U);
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
    const imcbf_app_io_t io = {NULL, NULL, NULL, &cap, NULL, NULL};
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

/* ------------------------------------------------------------------ closed loop: a drone flying the frames */

/** What the flight controller does with the frames: it flies the sticks of the last valid frame;
 *  on a frame with the failsafe flag, or with no frame for FC_RX_LOSS_US (CRSF), its own failsafe
 *  drops the drone (Betaflight's "drop": throttle 0, zero rates). The ground (z = 0, or the
 *  drone's start if lower) stops the drone. */
#define FC_RX_LOSS_US (100000U)

typedef struct {
    imcbf_quad_state_t x;     /* the drone */
    imcbf_quad_input_t u;     /* what the flight controller flies */
    uint32_t frames;          /* frames seen */
    uint32_t last_frame_us;   /* time of the last frame */
    int fc_failsafe;          /* the flight controller's failsafe is on */
    imcbf_rc_frame_t last;    /* last RC frame decoded */
    int have_last;
    double max_z;
    double ground_z;          /* height of the ground under the drone */
} drone_t;

static drone_t drone;
static uint32_t sim_now;

static void on_frame_drone(void *ctx, const uint8_t *b, uint32_t len)
{
    (void)ctx;
    on_frame(&cap, b, len);
    imcbf_rc_frame_t f;
    uint32_t got = 0;
    if (acfg.rx_protocol == IMCBF_APP_RX_CRSF) {
        if (len != IMCBF_CRSF_RC_FRAME_LEN) return;
        imcbf_crsf_decoder_t d;
        imcbf_crsf_decoder_init(&d);
        for (uint32_t i = 0; i < len; i++) {
            imcbf_crsf_link_statistics_t link;
            uint32_t kind = IMCBF_CRSF_READY_NONE;
            assert_int_equal(imcbf_crsf_push(&d, b[i], &f, &link, &kind), IMCBF_OK);
            got += (kind == IMCBF_CRSF_READY_RC) ? 1U : 0U;
        }
    } else {
        imcbf_sbus_decoder_t d;
        imcbf_sbus_decoder_init(&d);
        for (uint32_t i = 0; i < len; i++) {
            uint32_t r = 0;
            assert_int_equal(imcbf_sbus_push(&d, b[i], &f, &r), IMCBF_OK);
            got += r;
        }
    }
    assert_int_equal(got, 1U);
    drone.frames++;
    drone.last_frame_us = sim_now;
    drone.last = f;
    drone.have_last = 1;
    drone.fc_failsafe = (f.failsafe != 0U) ? 1 : 0;
    if (!drone.fc_failsafe) assert_int_equal(imcbf_app_channels_to_input(&acfg, &f, &drone.u), IMCBF_OK);
}

static void setup_drone(imcbf_app_rx_protocol_t proto, imcbf_app_nav_loss_action_t action, const imcbf_quad_state_t *x0)
{
    memset(&drone, 0, sizeof drone);
    setup_app_with(proto, 0U, action, on_frame_drone);
    drone.x = *x0;
    drone.max_z = (double)x0->p[2];
    drone.ground_z = fmin(0.0, (double)x0->p[2]);
    sim_now = 0;
}

/** One 2.5 ms period: the pilot's frame, the navigation packet (unless nav_on is 0), polls every
 *  500 us, then the drone flies what the flight controller makes of the frames (the ground at
 *  z = 0 stops it). */
static void drone_period(const imcbf_rc_frame_t *pilot, int nav_on)
{
    const uint32_t t0 = sim_now;
    sim_now = t0 + 100U;
    send_rx(pilot, sim_now);
    for (uint32_t k = 1; k <= 5; k++) {
        if ((k == 2U) && nav_on) {
            sim_now = t0 + 1000U;
            send_nav(&drone.x, sim_now);
        }
        sim_now = t0 + 500U * k;
        assert_int_equal(imcbf_app_poll(&app, sim_now), IMCBF_OK);
    }
    sim_now = t0 + 2500U;
    if ((acfg.rx_protocol == IMCBF_APP_RX_CRSF) && drone.have_last && (sim_now - drone.last_frame_us) > FC_RX_LOSS_US) {
        drone.fc_failsafe = 1;
    }
    imcbf_quad_input_t u = drone.u;
    if (drone.fc_failsafe || !drone.have_last) memset(&u, 0, sizeof u);
    double min_h = 1e30;
    uint32_t viol = 0;
    cl_plant_advance(&fcfg, &drone.x, &u, 0.0025, &min_h, &viol);
    if ((double)drone.x.p[2] < drone.ground_z) {
        drone.x.p[2] = (imcbf_real_t)drone.ground_z;
        for (int i = 0; i < 3; i++) drone.x.v[i] = (imcbf_real_t)0.0;
    }
    if ((double)drone.x.p[2] > drone.max_z) drone.max_z = (double)drone.x.p[2];
}

static int same_sticks(const imcbf_rc_frame_t *a, const imcbf_rc_frame_t *b)
{
    for (uint32_t c = 0; c < 16; c++) {
        if (a->channels[c] != b->channels[c]) return 0;
    }
    return 1;
}

/** Navigation lost while armed and flying, SBUS and CRSF, both loss actions: outages of 10 ms and
 *  100 ms are bridged by the certified plan and filtering resumes on the first packet; after
 *  nav_loss_us (0.5 s, within the plan's 1.8 s) the pilot or the flight controller's failsafe has
 *  control; an outage of 1 s recovers nav_recover_us after the packets return; an outage for good
 *  never holds the output. */
static void test_nav_loss_closed_loop(void **state)
{
    (void)state;
    static const uint32_t outage_ms[4] = {10, 100, 1000, 0xFFFFFFFFU};
    static const char *const proto_name[2] = {"SBUS", "CRSF"};
    static const char *const action_name[2] = {"FC failsafe", "pilot"};
    for (uint32_t pr = 0; pr < 2; pr++) {
        for (uint32_t ac = 0; ac < 2; ac++) {
            for (uint32_t o = 0; o < 4; o++) {
                imcbf_quad_state_t x0;
                cl_level_state(&x0, 0.0, 0.0, 20.0);
                setup_drone((imcbf_app_rx_protocol_t)pr, (imcbf_app_nav_loss_action_t)ac, &x0);
                imcbf_rc_frame_t pilot;
                /* near hover, a gentle pitch forward: the pilot's frame differs from the plan's */
                sticks(&pilot, 0.42, 0.0, 0.3, 0.0, 0, 1);
                for (uint32_t k = 0; k < 40; k++) drone_period(&pilot, 1); /* power-up, disarmed */
                sticks(&pilot, 0.42, 0.0, 0.3, 0.0, 1, 1);
                for (uint32_t k = 0; k < 200; k++) drone_period(&pilot, 1); /* 0.5 s flying, filtered */
                assert_int_not_equal(cap.tel.flags & IMCBF_APP_FLAG_ENFORCING, 0U);
                assert_int_equal(cap.tel.arm_refusal, 0U);
                const uint32_t t_lost = sim_now - 2500U + 1000U; /* the last packet */
                const uint32_t periods = (outage_ms[o] == 0xFFFFFFFFU) ? 4000U : outage_ms[o] * 2U / 5U;
                uint32_t handover_us = 0, pilot_frames = 0, failsafe_frames = 0;
                uint32_t frames_before = drone.frames;
                int handed = 0;
                for (uint32_t k = 0; k < periods; k++) {
                    const uint32_t n0 = drone.frames;
                    drone_period(&pilot, 0);
                    const int new_frame = drone.frames != n0;
                    const int lost = (cap.tel.flags & IMCBF_APP_FLAG_NAV_LOST) != 0U;
                    if (lost && !handed) {
                        if (pr == 1 && ac == 0) {
                            handed = !new_frame; /* CRSF failsafe: the output stops */
                        } else {
                            handed = new_frame && (ac == 0 ? drone.last.failsafe != 0U : same_sticks(&drone.last, &pilot));
                        }
                        /* the frame's time, or (CRSF failsafe) the first step that sent none */
                        if (handed) handover_us = ((pr == 1 && ac == 0) ? cap.tel.time_us : drone.last_frame_us) - t_lost;
                    }
                    if (new_frame) {
                        if (drone.last.failsafe) failsafe_frames++;
                        else if (lost && same_sticks(&drone.last, &pilot)) pilot_frames++;
                    }
                }
                imcbf_app_counters_t k;
                imcbf_app_counters(&app, &k);
                if (outage_ms[o] < 500U) {
                    /* bridged by the plan: no loss, no failsafe, never the pilot's raw push */
                    assert_int_equal(k.nav_losses, 0U);
                    assert_int_equal(failsafe_frames + pilot_frames, 0U);
                    assert_true(drone.frames > frames_before);
                    drone_period(&pilot, 1);
                    assert_int_not_equal(cap.tel.flags & IMCBF_APP_FLAG_ENFORCING, 0U);
                    assert_int_equal(cap.tel.flags & IMCBF_APP_FLAG_NAV_STALE, 0U);
                    continue;
                }
                assert_int_equal(k.nav_losses, 1U);
                assert_true(handed);
                /* within the loss time, one control period and one output frame */
                assert_true(handover_us > acfg.nav_loss_us && handover_us <= acfg.nav_loss_us + 3U * 2500U + 1000U);
                if (o == 2) {
                    printf("  %s, %s: navigation loss to the %s's control %.1f ms\n", proto_name[pr], action_name[ac],
                           ac == 0 ? "flight controller" : "pilot", handover_us / 1000.0);
                }
                if (pr == 1 && ac == 0) {
                    /* CRSF: nothing is sent after the handover, the FC's receiver loss fires */
                    assert_int_equal(failsafe_frames + pilot_frames, 0U);
                    assert_true(sim_now - drone.last_frame_us >= (periods * 2500U) - acfg.nav_loss_us - 10000U);
                    assert_true(drone.fc_failsafe);
                } else if (ac == 0) {
                    assert_true(failsafe_frames > 0U && pilot_frames == 0U);
                    assert_true(drone.fc_failsafe);
                } else {
                    assert_true(pilot_frames > 0U && failsafe_frames == 0U);
                    assert_true(same_sticks(&drone.last, &pilot));
                }
                if (o == 3) {
                    /* for good: 10 s later still the pilot's or the FC's, never a held output */
                    assert_int_not_equal(cap.tel.flags & IMCBF_APP_FLAG_NAV_LOST, 0U);
                    assert_int_equal(cap.tel.flags & IMCBF_APP_FLAG_ENFORCING, 0U);
                    continue;
                }
                /* navigation back after 1 s: the loss action goes on for nav_recover_us, then the
                 * filter acts again with a fresh plan and the output is the filter's again */
                const uint32_t t_back = sim_now + 1000U;
                uint32_t t_recovered = 0;
                for (uint32_t n = 0; n < 200 && t_recovered == 0; n++) {
                    drone_period(&pilot, 1);
                    if ((cap.tel.flags & IMCBF_APP_FLAG_NAV_LOST) == 0U) t_recovered = cap.tel.time_us;
                }
                assert_true(t_recovered >= t_back + acfg.nav_recover_us && t_recovered < t_back + acfg.nav_recover_us + 2500U);
                assert_int_not_equal(cap.tel.flags & IMCBF_APP_FLAG_ENFORCING, 0U);
                for (uint32_t n = 0; n < 4; n++) drone_period(&pilot, 1);
                assert_false(drone.last.failsafe);
                assert_true(sim_now - drone.last_frame_us <= 2500U * acfg.output_decimation);
            }
        }
    }
}

/** Arming refused (arm channel held low) in every failure case, with the drone in the loop: no
 *  navigation, navigation not in tracking mode, sensor setup not confirmed, outside the fence,
 *  below the floor by more than the ground allowance; a drone on the ground arms with the filter
 *  on, is never lifted with the throttle at minimum, and the filter takes over above the floor. */
static void test_arming_gate_closed_loop(void **state)
{
    (void)state;
    for (uint32_t pr = 0; pr < 2; pr++) {
        for (uint32_t c = 0; c < 6; c++) {
            imcbf_quad_state_t x0;
                    cl_level_state(&x0, 0.0, 0.0, 0.0); /* on the ground under the 0.5 m floor */
            if (c == 3) x0.p[0] = (imcbf_real_t)51.0;  /* 1 m past the +x wall, on the ground */
            if (c == 4) x0.p[2] = (imcbf_real_t)-0.2;  /* 0.7 m under the floor: in a pit */
            setup_drone((imcbf_app_rx_protocol_t)pr, IMCBF_APP_NAV_LOSS_FC_FAILSAFE, &x0);
            if (c == 2) assert_int_equal(imcbf_app_set_sensor_ready(&app, 0U), IMCBF_OK);
            imcbf_rc_frame_t pilot;
            sticks(&pilot, 0.0, 0.0, 0.0, 0.0, 0, 1);
            for (uint32_t k = 0; k < 40; k++) drone_period(&pilot, c != 0); /* power-up, disarmed */
            sticks(&pilot, 0.0, 0.0, 0.0, 0.0, 1, 1);
            const uint32_t expect[6] = {IMCBF_APP_REFUSE_NO_NAV, IMCBF_APP_REFUSE_NO_NAV, IMCBF_APP_REFUSE_SENSOR,
                                        IMCBF_APP_REFUSE_OUTSIDE_FENCE, IMCBF_APP_REFUSE_OUTSIDE_FENCE, 0U};
            for (uint32_t k = 0; k < 800; k++) { /* 2 s */
                if (c == 1) {
                    /* navigation in INS aligning mode (mode 1): not accepted */
                    uint8_t b[IMCBF_VN_MAX_PACKET];
                    const uint32_t n = nav_bytes(&drone.x, 0x0005, b);
                    send_rx(&pilot, sim_now + 100U);
                    assert_int_equal(imcbf_app_nav_bytes(&app, b, n, sim_now + 1000U), IMCBF_OK);
                    for (uint32_t j = 1; j <= 5; j++) assert_int_equal(imcbf_app_poll(&app, sim_now + 500U * j), IMCBF_OK);
                    sim_now += 2500U;
                } else {
                    drone_period(&pilot, c != 0);
                }
            }
            assert_true(drone.frames > 300U);
            assert_int_equal(cap.tel.arm_refusal, expect[c]);
            if (expect[c] != 0U) {
                assert_int_equal(drone.last.channels[acfg.ch_arm], IMCBF_APP_DISARMED_VALUE);
                assert_int_not_equal(cap.tel.flags & IMCBF_APP_FLAG_ARM_REFUSED, 0U);
                continue;
            }
            /* on the ground, armed with the filter on, throttle at minimum: the pilot's frame
             * passes and the drone stays on the ground */
            assert_int_equal(drone.last.channels[acfg.ch_arm], pilot.channels[acfg.ch_arm]);
            assert_true(same_sticks(&drone.last, &pilot));
            assert_int_not_equal(cap.tel.flags & IMCBF_APP_FLAG_GROUND, 0U);
            assert_int_equal(cap.tel.flags & IMCBF_APP_FLAG_ENFORCING, 0U);
            assert_true(drone.max_z == 0.0);
            /* the pilot takes off: the filter enforces from the floor up */
            sticks(&pilot, 0.55, 0.0, 0.0, 0.0, 1, 1);
            int enforced = 0;
            for (uint32_t k = 0; k < 800 && !enforced; k++) {
                drone_period(&pilot, 1);
                enforced = (cap.tel.flags & IMCBF_APP_FLAG_ENFORCING) != 0U;
            }
            assert_true(enforced);
            assert_true((double)drone.x.p[2] >= 0.5 && (double)drone.x.p[2] < 1.5);
        }
    }
}

/** SBUS output under late, bunched and catch-up steps: no two frames start closer than
 *  IMCBF_APP_SBUS_SPACING_US (a frame takes 3 ms on the wire), the output rate stays near the
 *  configured 200 Hz, and catch-up steps stamped before the last receiver frame never flag the
 *  receiver as lost. */
static uint32_t pace_now, pace_frames, pace_min_gap, pace_last, pace_failsafe;
static void on_frame_paced(void *ctx, const uint8_t *b, uint32_t len)
{
    on_frame(ctx, b, len);
    if (pace_frames > 0U && pace_now - pace_last < pace_min_gap) pace_min_gap = pace_now - pace_last;
    imcbf_rc_frame_t f;
    decode_last(&f);
    pace_failsafe += f.failsafe;
    pace_last = pace_now;
    pace_frames++;
}

static void test_sbus_pacing(void **state)
{
    (void)state;
    setup_app_with(IMCBF_APP_RX_SBUS, 0U, IMCBF_APP_NAV_LOSS_FC_FAILSAFE, on_frame_paced);
    pace_frames = 0;
    pace_min_gap = 0xFFFFFFFFU;
    pace_failsafe = 0;
    imcbf_quad_state_t x;
    hover_state(&x);
    imcbf_rc_frame_t f;
    sticks(&f, 0.4, 0.1, 0.0, 0.0, 1, 1);
    send_nav(&x, 9000); /* navigation first, then the pilot arms */
    uint64_t rng = 12345U;
    uint32_t next_rx = 0;
    const uint32_t periods = 4000; /* 10 s */
    for (uint32_t k = 0; k < periods; k++) {
        const uint32_t t = 10000U + 2500U * k;
        const uint32_t phase = k % 40U;
        uint32_t late = 0;
        uint32_t packets = 1;
        if (phase == 10U) late = 1000U;                         /* one packet 1 ms late */
        if (phase == 20U || phase == 21U) packets = 0;          /* held back ... */
        if (phase == 22U) packets = 3;                          /* ... and bunched with the third */
        if (phase == 30U) late = (uint32_t)(cl_uniform(&rng) * 2400.0);
        /* the main loop: receiver frames every 7 ms, polls every 500 us, the packets when they land */
        for (uint32_t sub = 0; sub < 5; sub++) {
            const uint32_t ts = t + 500U * sub;
            if (packets > 0U && t + late <= ts) {
                pace_now = t + late;
                for (uint32_t b = 0; b < packets; b++) send_nav(&x, t + late);
                packets = 0;
            }
            if (ts >= next_rx) {
                pace_now = ts;
                send_rx(&f, ts);
                next_rx = ts + 7000U;
            }
            if (phase == 35U && sub < 4U) continue; /* a 2 ms main-loop stall */
            pace_now = ts;
            assert_int_equal(imcbf_app_poll(&app, ts), IMCBF_OK);
        }
        if (packets > 0U) {
            pace_now = t + late;
            for (uint32_t b = 0; b < packets; b++) send_nav(&x, t + late);
        }
    }
    printf("  SBUS pacing: %u frames in %.1f s, smallest gap %.2f ms\n", pace_frames, periods * 0.0025, pace_min_gap / 1000.0);
    assert_true(pace_min_gap >= IMCBF_APP_SBUS_SPACING_US);
    assert_true(pace_frames >= (periods / 2U) * 8U / 10U); /* at least 80 % of the 200 Hz output */
    assert_int_equal(pace_failsafe, 0U);
    assert_int_equal(cap.tel.flags & IMCBF_APP_FLAG_RX_LOST, 0U);
    assert_int_not_equal(cap.tel.flags & IMCBF_APP_FLAG_ENFORCING, 0U);
}

/** Rising edges of the status LED over one 2 s cycle from t0, sampled every 2.5 ms, or 100 when
 *  it is on throughout; with x, a navigation packet of x every 2.5 ms keeps navigation fresh. */
static uint32_t led_pattern(uint32_t t0, const imcbf_quad_state_t *x)
{
    uint32_t edges = 0, on = 0, prev = imcbf_app_led(&app, t0 - 2500U);
    const uint32_t samples = IMCBF_APP_LED_CYCLE_US / 2500U;
    for (uint32_t k = 0; k < samples; k++) {
        const uint32_t t = t0 + 2500U * k;
        if (x != NULL) send_nav(x, t);
        const uint32_t v = imcbf_app_led(&app, t);
        assert_true(v <= 1U);
        edges += (v && !prev) ? 1U : 0U;
        on += v;
        prev = v;
    }
    return (on == samples) ? 100U : edges;
}

/** The status LED tells each state apart: configuration invalid, sensor not confirmed, no
 *  navigation, outside the fence, ready, armed, navigation lost. */
static void test_status_led(void **state)
{
    (void)state;
    imcbf_quad_state_t x;
    imcbf_rc_frame_t f;
    assert_int_equal(imcbf_app_led(NULL, 0), 0U);
    /* sensor not confirmed (and no navigation): 3 flashes */
    setup_app(IMCBF_APP_RX_SBUS, 0);
    assert_int_equal(imcbf_app_set_sensor_ready(&app, 0U), IMCBF_OK);
    assert_int_equal(led_pattern(4000000U, NULL), 3U);
    /* confirmed, no navigation: 1 flash */
    assert_int_equal(imcbf_app_set_sensor_ready(&app, 1U), IMCBF_OK);
    assert_int_equal(led_pattern(4000000U, NULL), 1U);
    /* navigation in the fence, disarmed: ready, the 1 Hz blink */
    hover_state(&x);
    sticks(&f, 0.4, 0.0, 0.0, 0.0, 0, 1);
    send_rx(&f, 5990000U);
    assert_int_equal(led_pattern(6000000U, &x), 2U);
    /* armed: on */
    sticks(&f, 0.4, 0.0, 0.0, 0.0, 1, 1);
    send_rx(&f, 8001000U);
    assert_int_equal(led_pattern(8002500U, &x), 100U);
    /* navigation lost while armed: 4 flashes */
    for (uint32_t t = 10003000U; t < 11000000U; t += 1000U) {
        if ((t % 50000U) == 0U) send_rx(&f, t);
        assert_int_equal(imcbf_app_poll(&app, t), IMCBF_OK);
    }
    assert_int_not_equal(cap.tel.flags & IMCBF_APP_FLAG_NAV_LOST, 0U);
    assert_int_equal(led_pattern(12000000U, NULL), 4U);
    /* outside the fence, disarmed: 2 flashes */
    setup_app(IMCBF_APP_RX_SBUS, 0);
    cl_level_state(&x, 60.0, 0.0, 20.0);
    assert_int_equal(led_pattern(2000000U, &x), 2U);
    /* and armed there: refused, the same 2 flashes */
    send_rx(&f, 4000100U);
    assert_int_equal(led_pattern(4002500U, &x), 2U);
    assert_int_equal(cap.tel.arm_refusal, IMCBF_APP_REFUSE_OUTSIDE_FENCE);
    /* configuration invalid: the 10 Hz blink */
    imcbf_app_config_t c;
    site_config(&c, IMCBF_APP_RX_SBUS);
    c.origin_lla[0] = IMCBF_APP_ORIGIN_UNSET;
    assert_int_equal(imcbf_app_init_prearm_failure(&app, &c, NULL, "origin_lla[0]", IMCBF_ERR_ARGUMENT_OUT_OF_RANGE),
                     IMCBF_OK);
    assert_int_equal(led_pattern(1000000U, NULL), 20U);
}


/* ------------------------------------------------------------------ telemetry toward the radio */

/** The CRSF flight mode frame: known bytes (CRC-8/DVB-S2 computed apart), accepted by the CRSF
 *  decoder (a valid frame of another type, no CRC error), and every bad input gives 0 with the
 *  buffer untouched. */
static void test_crsf_flight_mode(void **state)
{
    (void)state;
    static const uint8_t fence[10] = {0xC8, 0x08, 0x21, 0x46, 0x45, 0x4E, 0x43, 0x45, 0x00, 0xA6};
    uint8_t out[IMCBF_APP_CRSF_FLIGHT_MODE_FRAME_MAX + 4];
    memset(out, 0x5A, sizeof out);
    assert_int_equal(imcbf_app_crsf_flight_mode("FENCE", out, sizeof out), 10U);
    assert_memory_equal(out, fence, sizeof fence);
    assert_int_equal(out[10], 0x5A); /* nothing written past the frame */
    imcbf_crsf_decoder_t d;
    imcbf_crsf_decoder_init(&d);
    for (uint32_t i = 0; i < 10U; i++) {
        imcbf_rc_frame_t f;
        imcbf_crsf_link_statistics_t link;
        uint32_t kind = 99U;
        assert_int_equal(imcbf_crsf_push(&d, out[i], &f, &link, &kind), IMCBF_OK);
        assert_int_equal(kind, IMCBF_CRSF_READY_NONE);
    }
    assert_int_equal(d.other_frames, 1U);
    assert_int_equal(d.crc_errors, 0U);
    /* the longest text, in a buffer of exactly its frame's size */
    const char *longest = "NO ARM SENSOR12";
    assert_int_equal(strlen(longest), IMCBF_APP_CRSF_FLIGHT_MODE_MAX);
    assert_int_equal(imcbf_app_crsf_flight_mode(longest, out, IMCBF_APP_CRSF_FLIGHT_MODE_FRAME_MAX),
                     IMCBF_APP_CRSF_FLIGHT_MODE_FRAME_MAX);
    assert_int_equal(out[1], IMCBF_APP_CRSF_FLIGHT_MODE_MAX + 3U);
    assert_int_equal(out[IMCBF_APP_CRSF_FLIGHT_MODE_FRAME_MAX - 2U], 0U);
    assert_int_equal(out[IMCBF_APP_CRSF_FLIGHT_MODE_FRAME_MAX - 1U],
                     imcbf_crc8_dvb_s2(&out[2], IMCBF_APP_CRSF_FLIGHT_MODE_MAX + 2U));
    /* bad input: 0, out untouched */
    static const char *const bad[] = {"", "NO ARM SENSOR123", "TAB\there", "\x7F", "caf\xC3\xA9"};
    for (uint32_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        memset(out, 0x5A, sizeof out);
        assert_int_equal(imcbf_app_crsf_flight_mode(bad[k], out, sizeof out), 0U);
        for (uint32_t i = 0; i < sizeof out; i++) assert_int_equal(out[i], 0x5A);
    }
    assert_int_equal(imcbf_app_crsf_flight_mode("FENCE", out, 9U), 0U); /* one byte short */
    assert_int_equal(out[0], 0x5A);
    assert_int_equal(imcbf_app_crsf_flight_mode(NULL, out, sizeof out), 0U);
    assert_int_equal(imcbf_app_crsf_flight_mode("FENCE", NULL, sizeof out), 0U);
}

typedef struct {
    uint32_t frames;
    uint32_t bad;
    uint32_t last_us;
    char text[IMCBF_APP_CRSF_FLIGHT_MODE_MAX + 1];
} radio_capture_t;

static radio_capture_t radio;
static uint32_t radio_now;

/** The radio's side: every frame must be a flight mode frame with a good CRC; its text is kept. */
static void on_radio(void *ctx, const uint8_t *b, uint32_t len)
{
    (void)ctx;
    radio.frames++;
    radio.last_us = radio_now;
    if ((len < 6U) || (len > IMCBF_APP_CRSF_FLIGHT_MODE_FRAME_MAX) || (b[0] != 0xC8U) || (b[1] != len - 2U) ||
        (b[2] != IMCBF_APP_CRSF_TYPE_FLIGHT_MODE) || (b[len - 2U] != 0U) || (b[len - 1U] != imcbf_crc8_dvb_s2(&b[2], len - 3U))) {
        radio.bad++;
        return;
    }
    memcpy(radio.text, &b[3], len - 4U);
    radio.text[len - 4U] = '\0';
}

static void setup_radio(imcbf_app_rx_protocol_t proto)
{
    setup_app(proto, 0U);
    app.io.radio = on_radio;
    memset(&radio, 0, sizeof radio);
}

/** Receiver frames and navigation packets for `periods` periods of 2.5 ms from t0; nav 0 leaves
 *  navigation out. */
static void radio_fly(const imcbf_rc_frame_t *f, const imcbf_quad_state_t *x, uint32_t t0, uint32_t periods, int nav)
{
    for (uint32_t k = 0; k < periods; k++) {
        radio_now = t0 + 2500U * k;
        send_rx(f, radio_now);
        if (nav) send_nav(x, radio_now + 500U);
        assert_int_equal(imcbf_app_poll(&app, radio_now + 1000U), IMCBF_OK);
    }
}

/** What the pilot is told on the radio (CRSF), state by state, at most every 100 ms, right after
 *  a receiver frame; SBUS never sends toward the radio; a configuration error is told too. */
static void test_radio_telemetry(void **state)
{
    (void)state;
    imcbf_rc_frame_t f;
    imcbf_quad_state_t x;
    hover_state(&x);
    setup_radio(IMCBF_APP_RX_CRSF);
    assert_string_equal(imcbf_app_radio_text(&app, 0U), "WAIT NAV");
    sticks(&f, 0.3, 0.0, 0.0, 0.0, 0, 1);
    radio_fly(&f, &x, 1000U, 4U, 0);
    assert_int_equal(radio.frames, 1U); /* the first frame at once, then not before 100 ms */
    assert_string_equal(radio.text, "WAIT NAV");
    radio_fly(&f, &x, 20000U, 60U, 1);
    assert_string_equal(radio.text, "READY");
    /* 10 Hz: frames 100 ms apart, each after a receiver frame */
    const uint32_t before = radio.frames;
    radio_fly(&f, &x, 200000U, 400U, 1); /* 1 s */
    assert_int_equal(radio.frames - before, 10U);
    assert_int_equal(radio.bad, 0U);
    imcbf_app_counters_t c;
    imcbf_app_counters(&app, &c);
    assert_int_equal(c.radio_out, radio.frames);
    /* armed over the fence, the filter passing the pilot through */
    sticks(&f, 0.3, 0.0, 0.0, 0.0, 1, 1);
    radio_fly(&f, &x, 1300000U, 60U, 1);
    assert_string_equal(radio.text, "GUARD");
    sticks(&f, 0.3, 0.0, 0.0, 0.0, 1, 0);
    radio_fly(&f, &x, 1500000U, 60U, 1);
    assert_string_equal(radio.text, "NO FILTER");
    /* toward the wall, the pilot pushing on: the filter acts */
    toward_wall_state(&x);
    sticks(&f, 0.6, 0.0, 5.0, 0.0, 1, 1);
    radio_fly(&f, &x, 1700000U, 60U, 1);
    assert_true(cap.tel.status != IMCBF_STATUS_PASSIVE);
    assert_string_equal(radio.text, "FENCE");
    /* navigation stale, then lost (0.5 s) */
    radio_fly(&f, &x, 1900000U, 60U, 0);
    assert_string_equal(radio.text, "NAV STALE");
    radio_fly(&f, &x, 2100000U, 240U, 0);
    assert_string_equal(radio.text, "NAV LOST");
    /* the receiver flags failsafe */
    hover_state(&x);
    setup_radio(IMCBF_APP_RX_CRSF);
    sticks(&f, 0.3, 0.0, 0.0, 0.0, 0, 0);
    radio_fly(&f, &x, 1000U, 60U, 1);
    assert_string_equal(radio.text, "READY");
    assert_int_equal(imcbf_app_set_sensor_ready(&app, 0U), IMCBF_OK);
    radio_fly(&f, &x, 200000U, 60U, 1);
    assert_string_equal(radio.text, "WAIT SENSOR");
    sticks(&f, 0.3, 0.0, 0.0, 0.0, 1, 1);
    radio_fly(&f, &x, 400000U, 60U, 1);
    assert_string_equal(radio.text, "NO ARM SENSOR");
    assert_int_equal(imcbf_app_set_sensor_ready(&app, 1U), IMCBF_OK);
    radio_fly(&f, &x, 600000U, 60U, 1);
    assert_string_equal(radio.text, "NO ARM SENSOR"); /* the refusal stands until the switch is off */
    sticks(&f, 0.3, 0.0, 0.0, 0.0, 0, 1);
    radio_fly(&f, &x, 800000U, 60U, 1);
    assert_string_equal(radio.text, "READY");
    /* outside the fence: told before arming, and as the refusal */
    cl_level_state(&x, 60.0, 0.0, 20.0);
    radio_fly(&f, &x, 1000000U, 60U, 1);
    assert_string_equal(radio.text, "OUTSIDE");
    sticks(&f, 0.3, 0.0, 0.0, 0.0, 1, 1);
    radio_fly(&f, &x, 1200000U, 60U, 1);
    assert_string_equal(radio.text, "NO ARM FENCE");
    /* on the ground below the floor: arms, frames unchanged */
    sticks(&f, 0.0, 0.0, 0.0, 0.0, 0, 1);
    cl_level_state(&x, 0.0, 0.0, 0.0);
    radio_fly(&f, &x, 1400000U, 60U, 1);
    sticks(&f, 0.0, 0.0, 0.0, 0.0, 1, 1);
    radio_fly(&f, &x, 1600000U, 60U, 1);
    assert_string_equal(radio.text, "GROUND");
    /* the receiver lost: no RC frame, so no slot toward the radio (the radio shows its own
     * telemetry loss); the text says it for the wrapper's log */
    const uint32_t told = radio.frames;
    assert_int_equal(imcbf_app_poll(&app, 1900000U), IMCBF_OK);
    assert_string_equal(imcbf_app_radio_text(&app, 1900000U), "RX FAILSAFE");
    assert_int_equal(radio.frames, told);
    /* arming without navigation */
    setup_radio(IMCBF_APP_RX_CRSF);
    sticks(&f, 0.3, 0.0, 0.0, 0.0, 1, 1);
    radio_fly(&f, &x, 1000U, 60U, 0);
    assert_string_equal(radio.text, "NO ARM NAV");
    assert_int_equal(radio.bad, 0U);
    /* SBUS has no direction toward the radio */
    setup_radio(IMCBF_APP_RX_SBUS);
    radio_fly(&f, &x, 1000U, 400U, 1);
    assert_int_equal(radio.frames, 0U);
    /* the pre-arm failure state tells the pilot the configuration is wrong */
    site_config(&acfg, IMCBF_APP_RX_CRSF);
    acfg.origin_lla[0] = IMCBF_APP_ORIGIN_UNSET;
    const imcbf_app_io_t io = {on_frame, NULL, NULL, &cap, NULL, on_radio};
    assert_int_equal(imcbf_app_init_prearm_failure(&app, &acfg, &io, "origin_lla[0]", IMCBF_ERR_ARGUMENT_OUT_OF_RANGE),
                     IMCBF_OK);
    memset(&radio, 0, sizeof radio);
    radio_fly(&f, &x, 1000U, 10U, 0);
    assert_int_equal(radio.frames, 1U);
    assert_string_equal(radio.text, "CFG ERROR");
    assert_string_equal(imcbf_app_radio_text(NULL, 0U), "NO APP");
}

/* ------------------------------------------------------------------ the latency history */

typedef struct {
    uint32_t t_us[8192];
    imcbf_quad_input_t u[8192];
    uint32_t n;
} fc_log_t;

static fc_log_t fc_log;

/** The flight controller's side: the time and the decoded input of every RC frame. */
static void on_frame_logged(void *ctx, const uint8_t *b, uint32_t len)
{
    on_frame(ctx, b, len);
    if (fc_log.n < 8192U) {
        imcbf_rc_frame_t f;
        decode_sbus(b, len, &f);
        assert_int_equal(imcbf_app_channels_to_input(&acfg, &f, &fc_log.u[fc_log.n]), IMCBF_OK);
        fc_log.t_us[fc_log.n] = radio_now;
        fc_log.n++;
    }
}

static int same_input(const imcbf_quad_input_t *a, const imcbf_quad_input_t *b)
{
    return (a->throttle == b->throttle) && (a->rate[0] == b->rate[0]) && (a->rate[1] == b->rate[1]) &&
           (a->rate[2] == b->rate[2]);
}

/** Every entry of the app's latency history is a frame the flight controller received, at the
 *  time it went out; returns the entries checked. */
static uint32_t check_history(void)
{
    const imcbf_latency_t *h = &app.sent;
    for (uint32_t i = 0; i < h->count; i++) {
        const uint32_t idx = (h->head + IMCBF_LATENCY_CAPACITY - h->count + i) % IMCBF_LATENCY_CAPACITY;
        uint32_t found = 0;
        for (uint32_t j = fc_log.n; j > 0U && !found; j--) {
            found = (fc_log.t_us[j - 1U] == h->time_us[idx]) && same_input(&fc_log.u[j - 1U], &h->input[idx]);
        }
        assert_true(found);
    }
    return h->count;
}

/** The latency compensation predicts with what the flight controller received: SBUS sends every
 *  second step (and keeps 4 ms between frames), so half the filter's outputs never reach it;
 *  with the filter off the frames carry the pilot's sticks, not the filter's output; a failsafe
 *  of the flight controller's own clears the history, after which states are rejected until it
 *  covers the navigation delay again. */
static void test_history_records_sent(void **state)
{
    (void)state;
    memset(&cap, 0, sizeof cap);
    memset(&fc_log, 0, sizeof fc_log);
    site_config(&acfg, IMCBF_APP_RX_SBUS);
    acfg.nav_delay_s = (imcbf_real_t)0.025;
    imcbf_default_config(&fcfg); /* declares 25 +- 2.5 ms */
    const imcbf_app_io_t io = {on_frame_logged, on_tel, counter, &cap, NULL, NULL};
    assert_int_equal(imcbf_app_init(&app, &acfg, &fcfg, plan, TEST_PLAN_LEN, &io), IMCBF_OK);
    assert_int_equal(imcbf_app_set_sensor_ready(&app, 1U), IMCBF_OK);
    imcbf_rc_frame_t f;
    imcbf_quad_state_t x;
    toward_wall_state(&x);
    x.p[0] = (imcbf_real_t)40.0;
    /* the filter on and acting: its output differs from the sticks */
    sticks(&f, 0.6, 0.0, 5.0, 0.0, 1, 1);
    uint32_t differ = 0;
    for (uint32_t k = 0; k < 200U; k++) {
        radio_now = 1000U + 2500U * k;
        send_rx(&f, radio_now);
        send_nav(&x, radio_now);
        if (k == 5U) assert_int_equal(cap.tel.error, IMCBF_ERR_BUFFER_TOO_SMALL); /* 25 ms of history needed */
    }
    assert_int_equal(cap.tel.error, IMCBF_OK);
    assert_int_equal(cap.frames, 100U);                 /* every second step */
    assert_int_equal(check_history(), IMCBF_LATENCY_CAPACITY); /* full; the newest frame waits for a later time */
    /* the filter off near the wall: the pilot's sticks go out, the filter still computes */
    sticks(&f, 0.6, 0.0, 5.0, 0.0, 1, 0);
    imcbf_quad_input_t pilot_u;
    assert_int_equal(imcbf_app_channels_to_input(&acfg, &f, &pilot_u), IMCBF_OK);
    for (uint32_t k = 200U; k < 300U; k++) {
        radio_now = 1000U + 2500U * k;
        send_rx(&f, radio_now);
        send_nav(&x, radio_now);
        differ += same_input(&cap.tel.applied, &pilot_u) ? 0U : 1U;
    }
    assert_true(differ > 50U); /* the filter's outputs are not what was sent */
    assert_int_equal(check_history(), IMCBF_LATENCY_CAPACITY);
    const uint32_t newest = (app.sent.head + IMCBF_LATENCY_CAPACITY - 1U) % IMCBF_LATENCY_CAPACITY;
    assert_true(same_input(&app.sent.input[newest], &pilot_u));
    /* navigation lost (FC failsafe): the frames flag the flight controller's own failsafe, the
     * history is cleared */
    sticks(&f, 0.6, 0.0, 5.0, 0.0, 1, 1);
    uint32_t t = 1000U + 2500U * 300U;
    for (uint32_t k = 0; k < 240U; k++) {
        radio_now = t + 2500U * k;
        send_rx(&f, radio_now);
        assert_int_equal(imcbf_app_poll(&app, radio_now + 1000U), IMCBF_OK);
    }
    assert_int_not_equal(cap.tel.flags & IMCBF_APP_FLAG_NAV_LOST, 0U);
    assert_int_equal(app.sent.count, 0U);
    imcbf_app_counters_t c;
    imcbf_app_counters(&app, &c);
    assert_true(c.history_resets >= 1U);
    print_message("  history: %u frames for %u steps, %u filter outputs not sent as computed, %u resets\n",
                  fc_log.n, cap.tels, differ, c.history_resets);
}

/** The navigation packet's state as the app decodes it (the VectorNav's float fields). */
static void packet_state(const imcbf_quad_state_t *x, imcbf_quad_state_t *out)
{
    uint8_t b[IMCBF_VN_MAX_PACKET];
    const uint32_t n = nav_bytes(x, 0x0006, b);
    imcbf_vn_decoder_t d;
    imcbf_vn_common_t pkt;
    uint32_t got = 0;
    imcbf_vn_decoder_init(&d);
    for (uint32_t i = 0; i < n; i++) {
        uint32_t r = 0;
        assert_int_equal(imcbf_vn_push(&d, b[i], &pkt, &r), IMCBF_OK);
        got += r;
    }
    assert_int_equal(got, 1U);
    assert_int_equal(imcbf_app_nav_to_state(&acfg, &pkt, out), IMCBF_OK);
}

static double state_error(const imcbf_quad_state_t *a, const imcbf_quad_state_t *b, double *dv, double *dq)
{
    double dp = 0.0;
    *dv = 0.0;
    *dq = 0.0;
    for (int i = 0; i < 3; i++) {
        dp = fmax(dp, fabs((double)a->p[i] - (double)b->p[i]));
        *dv = fmax(*dv, fabs((double)a->v[i] - (double)b->v[i]));
    }
    for (int i = 0; i < 4; i++) *dq = fmax(*dq, fabs((double)a->q[i] - (double)b->q[i]));
    return dp;
}

/** The prediction the filter steps on, against a drone that flies the frames: 25 ms of
 *  navigation latency, SBUS every second step, the filter switch off near the wall (the frames
 *  carry the pilot's sticks, the filter computes a brake). Predicted with the app's history of
 *  the frames sent, the state at the step is the drone's to integration error; predicted with
 *  the filter's own outputs (what the library's history holds) it is off by the brake. */
static void test_history_prediction_closed_loop(void **state)
{
    (void)state;
    memset(&cap, 0, sizeof cap);
    memset(&fc_log, 0, sizeof fc_log);
    site_config(&acfg, IMCBF_APP_RX_SBUS);
    acfg.nav_delay_s = (imcbf_real_t)0.025;
    imcbf_default_config(&fcfg);
    const imcbf_app_io_t io = {on_frame_logged, on_tel, counter, &cap, NULL, NULL};
    assert_int_equal(imcbf_app_init(&app, &acfg, &fcfg, plan, TEST_PLAN_LEN, &io), IMCBF_OK);
    assert_int_equal(imcbf_app_set_sensor_ready(&app, 1U), IMCBF_OK);
    imcbf_latency_t own; /* the filter's outputs, as the library's history records them */
    assert_int_equal(imcbf_latency_init(&own, acfg.nav_delay_s, (imcbf_real_t)0.0), IMCBF_OK);
    imcbf_quad_state_t past[11];
    imcbf_quad_state_t x;
    toward_wall_state(&x);
    x.p[0] = (imcbf_real_t)30.0;
    for (int i = 0; i < 11; i++) past[i] = x;
    imcbf_rc_frame_t f;
    sticks(&f, 0.45, 0.3, 2.0, 0.0, 1, 0); /* armed, the filter off: the sticks go out */
    double app_dp = 0.0, app_dv = 0.0, app_dq = 0.0, own_dp = 0.0, own_dv = 0.0, own_dq = 0.0;
    imcbf_quad_input_t u = {(imcbf_real_t)0.0, {(imcbf_real_t)0.0, (imcbf_real_t)0.0, (imcbf_real_t)0.0}};
    for (uint32_t k = 0; k < 120U; k++) {
        const uint32_t t0 = 10000U + 2500U * k;
        radio_now = t0;
        send_rx(&f, t0);
        imcbf_quad_state_t meas;
        packet_state(&past[10], &meas); /* the drone 25 ms ago */
        const uint32_t frames_before = fc_log.n;
        send_nav(&past[10], t0);
        if (k >= 20U) {
            /* what the app stepped on: its history up to t0 (the frame sent at t0 holds from t0) */
            imcbf_quad_state_t pa, po;
            double dv, dq;
            assert_int_equal(imcbf_latency_predict(&app.sent, &fcfg.model, &meas, t0, &pa), IMCBF_OK);
            assert_int_equal(imcbf_latency_predict(&own, &fcfg.model, &meas, t0, &po), IMCBF_OK);
            app_dp = fmax(app_dp, state_error(&pa, &x, &dv, &dq));
            app_dv = fmax(app_dv, dv);
            app_dq = fmax(app_dq, dq);
            own_dp = fmax(own_dp, state_error(&po, &x, &dv, &dq));
            own_dv = fmax(own_dv, dv);
            own_dq = fmax(own_dq, dq);
        }
        assert_int_equal(imcbf_latency_push(&own, t0, &cap.tel.applied), IMCBF_OK);
        if (fc_log.n != frames_before) u = fc_log.u[fc_log.n - 1U];
        /* the drone flies the last frame for the period */
        for (int i = 10; i > 0; i--) past[i] = past[i - 1];
        double min_h = 1e30;
        uint32_t viol = 0;
        cl_plant_advance(&fcfg, &x, &u, 0.0025, &min_h, &viol);
        past[0] = x;
    }
    print_message("  prediction over 25 ms vs the drone: frames sent %.2e m, %.2e m/s, %.2e (quaternion); "
                  "the filter's outputs %.2e m, %.2e m/s, %.2e\n", app_dp, app_dv, app_dq, own_dp, own_dv, own_dq);
    assert_true(app_dp < 1e-3 && app_dv < 1e-2 && app_dq < 1e-3);
    assert_true(own_dq > 10.0 * app_dq && own_dv > 10.0 * app_dv);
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
        cmocka_unit_test(test_nav_loss_closed_loop),
        cmocka_unit_test(test_arming_gate_closed_loop),
        cmocka_unit_test(test_sbus_pacing),
        cmocka_unit_test(test_deadline_miss),
        cmocka_unit_test(test_status_led),
        cmocka_unit_test(test_crsf_flight_mode),
        cmocka_unit_test(test_radio_telemetry),
        cmocka_unit_test(test_history_records_sent),
        cmocka_unit_test(test_history_prediction_closed_loop),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
