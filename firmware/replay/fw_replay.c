/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file fw_replay.c
 * @brief Replay of a recorded stream through the application core (see fw_replay.h).
 */
#include "fw_replay.h"
#include "imcbf/imcbf_airframe.h"

#include <string.h>

/** Text line buffer: the longest line is a frame (2 + 26 * 2 + 1 characters). */
#define LINE_MAX FW_LINE_MAX

typedef struct {
    fw_write_fn wr;
    void *wctx;
} out_ctx_t;

typedef struct {
    char buf[LINE_MAX];
    uint32_t len;
} line_t;

static void put_char(line_t *l, char c)
{
    if (l->len < LINE_MAX) {
        l->buf[l->len] = c;
        l->len++;
    }
}

static void put_hex(line_t *l, uint64_t v, uint32_t digits)
{
    static const char hex[] = "0123456789abcdef";
    uint32_t i;
    for (i = digits; i > 0U; i--) {
        const uint32_t shift = 4U * (i - 1U);
        put_char(l, hex[(uint32_t)((v >> shift) & 0xFU)]);
    }
}

static void put_field(line_t *l, uint64_t v, uint32_t digits)
{
    put_char(l, ' ');
    put_hex(l, v, digits);
}

static uint64_t real_bits(imcbf_real_t x)
{
    const double d = (double)x;
    uint64_t b;
    /* cppcheck-suppress misra-c2012-21.15 ; MISRA.md D6: IEEE-754 bits of a real */
    (void)memcpy(&b, &d, sizeof(b));
    return b;
}

double fw_get_f64(const uint8_t *b)
{
    uint64_t v = 0U;
    double d;
    uint32_t i;
    for (i = 0U; i < 8U; i++) {
        const uint32_t shift = 8U * i;
        v |= (uint64_t)b[i] << shift;
    }
    /* cppcheck-suppress misra-c2012-21.15 ; MISRA.md D6: IEEE-754 bits of a real */
    (void)memcpy(&d, &v, sizeof(d));
    return d;
}

static void on_frame(void *ctx, const uint8_t *bytes, uint32_t len)
{
    /* cppcheck-suppress misra-c2012-11.5 ; MISRA.md D2: the app's callback context is the out_ctx_t set in fw_replay_run */
    const out_ctx_t *o = (const out_ctx_t *)ctx;
    line_t l;
    uint32_t i;
    l.len = 0U;
    put_char(&l, 'F');
    put_char(&l, ' ');
    for (i = 0U; i < len; i++) {
        put_hex(&l, bytes[i], 2U);
    }
    put_char(&l, '\n');
    o->wr(o->wctx, l.buf, l.len);
}

uint32_t fw_format_telemetry(const imcbf_app_telemetry_t *t, char *buf)
{
    line_t l;
    l.len = 0U;
    put_char(&l, 'T');
    put_field(&l, t->time_us, 8U);
    put_field(&l, t->step, 8U);
    put_field(&l, t->status, 1U);
    put_field(&l, t->error, 2U);
    put_field(&l, t->flags, 3U);
    put_field(&l, real_bits(t->h_implicit), 16U);
    put_field(&l, real_bits(t->lambda), 16U);
    put_field(&l, t->step_ticks, 8U);
    put_field(&l, t->arm_refusal, 1U);
    put_field(&l, t->link_lq, 2U);
    put_field(&l, t->link_rssi, 2U);
    put_char(&l, '\n');
    (void)memcpy(buf, l.buf, l.len);
    return l.len;
}

static void on_telemetry(void *ctx, const imcbf_app_telemetry_t *t)
{
    /* cppcheck-suppress misra-c2012-11.5 ; MISRA.md D2: the app's callback context is the out_ctx_t set in fw_replay_run */
    const out_ctx_t *o = (const out_ctx_t *)ctx;
    char buf[LINE_MAX];
    const uint32_t n = fw_format_telemetry(t, buf);
    o->wr(o->wctx, buf, n);
}

void fw_replay_config(const double origin_lla[3], imcbf_app_config_t *app_cfg, imcbf_config_t *filter_cfg)
{
    imcbf_app_default_config(app_cfg, IMCBF_APP_RX_SBUS);
    app_cfg->origin_lla[0] = origin_lla[0];
    app_cfg->origin_lla[1] = origin_lla[1];
    app_cfg->origin_lla[2] = origin_lla[2];
    {
        /* the robust layer of the default airframe, as the Teensy image flies it: the filter
         * configuration and the latency compensation derived by imcbf_airframe_config */
        imcbf_airframe_t af;
        imcbf_default_airframe(&af);
        if (imcbf_airframe_config(&af, filter_cfg, &app_cfg->nav_delay_s) != IMCBF_OK) {
            imcbf_exact_model_config(filter_cfg);
            app_cfg->nav_delay_s = IMCBF_REAL(0.0);
        }
    }
}

int32_t fw_replay_record(fw_replay_t *r, uint32_t time_us, uint32_t port, const uint8_t *bytes, uint32_t len)
{
    int32_t rc = 0;
    if ((r->have_prev != 0U) && ((time_us - r->prev_us) > FW_REPLAY_MAX_GAP_US)) {
        rc = -1; /* backwards in time (wraps to a huge gap) or an implausible gap */
    } else {
        if ((r->have_prev != 0U) && (time_us != r->prev_us)) {
            /* polls strictly between the records: at most FW_REPLAY_MAX_GAP_US / FW_REPLAY_POLL_US */
            const uint32_t polls = ((time_us - r->prev_us) - 1U) / FW_REPLAY_POLL_US;
            uint32_t n;
            for (n = 1U; n <= polls; n++) {
                (void)imcbf_app_poll(r->app, r->prev_us + (n * FW_REPLAY_POLL_US));
            }
        }
        (void)imcbf_app_poll(r->app, time_us);
        if (port == FW_PORT_RX) {
            (void)imcbf_app_rx_bytes(r->app, bytes, len, time_us);
        } else if (port == FW_PORT_NAV) {
            (void)imcbf_app_nav_bytes(r->app, bytes, len, time_us);
        } else {
            rc = -1;
        }
        r->prev_us = time_us;
        r->have_prev = 1U;
    }
    return rc;
}

int32_t fw_replay_run(fw_read_fn rd, void *rctx, fw_write_fn wr, void *wctx, imcbf_app_counter_fn counter,
                      imcbf_app_t *app, imcbf_real_t *plan)
{
    uint8_t hdr[FW_STREAM_HEADER_LEN];
    uint8_t payload[FW_STREAM_MAX_PAYLOAD];
    int32_t rc = 0;
    out_ctx_t o;
    o.wr = wr;
    o.wctx = wctx;
    static const char magic[] = FW_STREAM_MAGIC;
    uint32_t magic_ok = 0U;
    if (rd(rctx, hdr, FW_STREAM_HEADER_LEN) == (int32_t)FW_STREAM_HEADER_LEN) {
        uint32_t i;
        magic_ok = 1U;
        for (i = 0U; i < 8U; i++) {
            magic_ok &= (hdr[i] == (uint8_t)magic[i]) ? 1U : 0U;
        }
    }
    if (magic_ok == 0U) {
        rc = -1;
    } else {
        const double origin[3] = {fw_get_f64(&hdr[8]), fw_get_f64(&hdr[16]), fw_get_f64(&hdr[24])};
        imcbf_app_config_t acfg;
        imcbf_config_t fcfg;
        imcbf_app_io_t io;
        io.frame = on_frame;
        io.telemetry = on_telemetry;
        io.counter = counter;
        io.ctx = &o;
        io.error = NULL;
        io.radio = NULL;
        fw_replay_config(origin, &acfg, &fcfg);
        if (imcbf_app_init(app, &acfg, &fcfg, plan, IMCBF_PLAN_BUFFER_LEN(IMCBF_MAX_STEPS, IMCBF_QUAD_INPUTS), &io) !=
            IMCBF_OK) {
            rc = -4;
        } else {
            /* the recorded sensor was brought up (its stream carries the configured output) */
            (void)imcbf_app_set_sensor_ready(app, 1U);
        }
    }
    if (rc == 0) {
        fw_replay_t r;
        uint32_t done = 0U;
        r.app = app;
        r.prev_us = 0U;
        r.have_prev = 0U;
        /* one record per iteration; the stream ends at end of file (bounded by its size) */
        while ((done == 0U) && (rc == 0)) {
            uint8_t rh[FW_STREAM_RECORD_HEADER_LEN];
            const int32_t n = rd(rctx, rh, FW_STREAM_RECORD_HEADER_LEN);
            if (n == 0) {
                done = 1U;
            } else if (n < 0) {
                rc = -3;
            } else if (n != (int32_t)FW_STREAM_RECORD_HEADER_LEN) {
                rc = -2;
            } else {
                const uint32_t t = (uint32_t)rh[0] | ((uint32_t)rh[1] << 8U) | ((uint32_t)rh[2] << 16U) |
                                   ((uint32_t)rh[3] << 24U);
                const uint32_t len = (uint32_t)rh[5] | ((uint32_t)rh[6] << 8U);
                if ((len == 0U) || (len > FW_STREAM_MAX_PAYLOAD)) {
                    rc = -2;
                } else if (rd(rctx, payload, len) != (int32_t)len) {
                    rc = -2;
                } else if (fw_replay_record(&r, t, rh[4], payload, len) != 0) {
                    rc = -2;
                } else {
                    /* record applied */
                }
            }
        }
    }
    if (rc == 0) {
        imcbf_app_counters_t c;
        line_t l;
        imcbf_app_counters(app, &c);
        l.len = 0U;
        put_char(&l, 'S');
        put_field(&l, c.rx_frames, 8U);
        put_field(&l, c.rx_flagged, 8U);
        put_field(&l, c.nav_packets, 8U);
        put_field(&l, c.nav_rejected, 8U);
        put_field(&l, c.stale_steps, 8U);
        put_field(&l, c.frames_out, 8U);
        put_char(&l, '\n');
        wr(wctx, l.buf, l.len);
    }
    return rc;
}
