/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file gen_stream.c
 * @brief Host generator of the recorded receiver (SBUS) + VectorNav byte stream replayed by the
 *        QEMU target and the host replay (format in fw_replay.h).
 *
 * Closed loop on the library's own model (testkit/closedloop.c): a pilot pushes toward the +x wall
 * of the default fence at 30 m/s; the application core runs in the loop exactly as the replay
 * will run it (fw_replay_record), and the plant follows the frames it sends to the "flight
 * controller" (decoded back through the same rate curve; the plant's rate lag is the flight
 * controller's rate loop). Adversarial moments, by time:
 * - 0.20-0.50 s: filter switch off (pass-through);
 * - 1.00-1.20 s: corrupted bytes (broken SBUS footers, VectorNav payload bit flips, garbage);
 * - about 2.5 s on: the drone is held on the fence by the filter (h_I near 0);
 * - 4.50-5.00 s: receiver failsafe flag (channels held), 5.00-5.40 s: no receiver frames
 *   (receiver timeout), 5.40-5.45 s: frame-lost flag;
 * - 6.00-6.10 s: navigation dropout (100 ms, much more than the 3 ms stale limit);
 * - 6.50-6.52 s: navigation packets with INS mode 1 (aligning), rejected.
 *
 * Usage: gen_stream <out.bin> [duration_s]   (default 7 s). Prints a summary.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "closedloop.h"
#include "fw_replay.h"
#include "imcbf_vn_encode.h"

static const double origin[3] = {47.3977, 8.5456, 400.0};

typedef struct {
    FILE *f;
    imcbf_sbus_decoder_t fc;  /* the flight controller's decoder of our output */
    imcbf_rc_frame_t fc_frame;
    uint32_t fc_have;
    const imcbf_app_config_t *acfg;
    double min_h_i;
    uint32_t steps;
} gen_t;

static void put_u32(uint8_t *b, uint32_t v)
{
    for (int i = 0; i < 4; i++) b[i] = (uint8_t)(v >> (8 * i));
}

static void put_f64(uint8_t *b, double d)
{
    uint64_t v;
    memcpy(&v, &d, 8);
    for (int i = 0; i < 8; i++) b[i] = (uint8_t)(v >> (8 * i));
}

static void on_frame(void *ctx, const uint8_t *bytes, uint32_t len)
{
    gen_t *g = (gen_t *)ctx;
    for (uint32_t i = 0; i < len; i++) {
        uint32_t ready = 0;
        imcbf_rc_frame_t f;
        imcbf_sbus_push(&g->fc, bytes[i], &f, &ready);
        if (ready) {
            g->fc_frame = f;
            g->fc_have = 1;
        }
    }
}

static void on_telemetry(void *ctx, const imcbf_app_telemetry_t *t)
{
    gen_t *g = (gen_t *)ctx;
    g->steps++;
    if ((t->flags & IMCBF_APP_FLAG_NAV_STALE) == 0 && (double)t->h_implicit < g->min_h_i) g->min_h_i = (double)t->h_implicit;
}

static void emit(gen_t *g, fw_replay_t *r, uint32_t t_us, uint8_t port, const uint8_t *b, uint32_t len)
{
    uint8_t h[FW_STREAM_RECORD_HEADER_LEN];
    put_u32(h, t_us);
    h[4] = port;
    h[5] = (uint8_t)(len & 0xFF);
    h[6] = (uint8_t)(len >> 8);
    fwrite(h, 1, sizeof h, g->f);
    fwrite(b, 1, len, g->f);
    if (fw_replay_record(r, t_us, port, b, len) != 0) {
        fprintf(stderr, "gen_stream: record rejected at %u us\n", t_us);
        exit(1);
    }
}

/** VectorNav packet of the plant state (the app's frames, inverted). */
static uint32_t vn_packet(const imcbf_app_config_t *acfg, const imcbf_quad_state_t *x, uint64_t t_ns, uint16_t ins,
                          uint8_t *out)
{
    imcbf_vn_common_t p;
    uint32_t n = 0;
    imcbf_app_state_to_nav(acfg, x, t_ns, ins, &p);
    if (imcbf_vn_encode_common(&p, out, IMCBF_VN_MAX_PACKET, &n) != IMCBF_OK) {
        fprintf(stderr, "gen_stream: VectorNav encode failed\n");
        exit(1);
    }
    return n;
}

static int in_window(double t, double a, double b) { return t >= a - 1e-9 && t < b - 1e-9; }

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: gen_stream <out.bin> [duration_s]\n");
        return 2;
    }
    const double duration = (argc > 2) ? atof(argv[2]) : 7.0;
    if (!(duration > 0.0 && duration <= 60.0)) {
        fprintf(stderr, "gen_stream: duration must be in (0, 60] s\n");
        return 2;
    }
    static imcbf_app_t app;
    static imcbf_real_t plan[IMCBF_PLAN_BUFFER_LEN(IMCBF_MAX_STEPS, IMCBF_QUAD_INPUTS)];
    imcbf_app_config_t acfg;
    imcbf_config_t fcfg;
    fw_replay_config(origin, &acfg, &fcfg);
    gen_t g;
    memset(&g, 0, sizeof g);
    g.acfg = &acfg;
    g.min_h_i = 1e30;
    imcbf_sbus_decoder_init(&g.fc);
    imcbf_app_io_t io = {on_frame, on_telemetry, NULL, &g, NULL, NULL};
    if (imcbf_app_init(&app, &acfg, &fcfg, plan, sizeof plan / sizeof plan[0], &io) != IMCBF_OK) {
        fprintf(stderr, "gen_stream: app init failed\n");
        return 1;
    }
    imcbf_app_set_sensor_ready(&app, 1U); /* as the replay: the recorded sensor was brought up */
    g.f = fopen(argv[1], "wb");
    if (!g.f) {
        perror(argv[1]);
        return 1;
    }
    uint8_t hdr[FW_STREAM_HEADER_LEN];
    memcpy(hdr, FW_STREAM_MAGIC, 8);
    for (int i = 0; i < 3; i++) put_f64(&hdr[8 + 8 * i], origin[i]);
    fwrite(hdr, 1, sizeof hdr, g.f);

    fw_replay_t r = {&app, 0, 0};
    imcbf_quad_state_t x;
    cl_level_state(&x, 0.0, 0.0, 10.0);
    cl_pilot_t pilot;
    memset(&pilot, 0, sizeof pilot);
    pilot.kind = CL_PILOT_VELOCITY;
    pilot.v_target[0] = (imcbf_real_t)30.0;
    pilot.tilt_max = (imcbf_real_t)1.0;
    uint64_t rng = 0x9E3779B97F4A7C15ULL;
    imcbf_rc_frame_t rx;
    memset(&rx, 0, sizeof rx);
    for (int c = 0; c < 16; c++) rx.channels[c] = 992;
    const uint32_t period_us = 2500;
    const uint32_t steps = (uint32_t)(duration / 0.0025 + 0.5);
    double min_h = 1e30, top_speed = 0.0;
    uint32_t violations = 0, corrupted = 0;
    imcbf_quad_input_t u_plant = {0};
    const double hover = 0.315;
    u_plant.throttle = (imcbf_real_t)hover;
    for (uint32_t k = 0; k < steps; k++) {
        const uint32_t t_us = 1000000u + k * period_us; /* start at 1 s: the counter is arbitrary */
        const double t = k * 0.0025;
        uint8_t b[IMCBF_VN_MAX_PACKET + 8];
        /* navigation packet of the state at t */
        if (!in_window(t, 6.0, 6.1)) {
            const uint16_t ins = in_window(t, 6.5, 6.52) ? 0x0005 : 0x0006; /* mode | GNSS fix */
            uint32_t n = vn_packet(&acfg, &x, (uint64_t)t_us * 1000ull, ins, b);
            if (in_window(t, 1.0, 1.2) && (k % 4 == 0)) {
                b[5 + (k / 4) % (n - 8)] ^= (uint8_t)(1u << (k % 8)); /* payload bit flip: CRC error */
                corrupted++;
            }
            emit(&g, &r, t_us, FW_PORT_NAV, b, n);
        }
        /* receiver: an SBUS frame every 7.5 ms, 1.2 ms after the navigation packet */
        if (k % 3 == 0) {
            imcbf_quad_input_t u;
            cl_pilot_input(&pilot, &fcfg.model, &x, &u);
            const int failsafe = in_window(t, 4.5, 5.0);
            const int silent = in_window(t, 5.0, 5.4);
            const int lost = in_window(t, 5.4, 5.45);
            if (!failsafe) {
                /* the receiver holds the last channels in failsafe */
                imcbf_app_input_to_channels(&acfg, &u, &rx);
                rx.channels[acfg.ch_arm] = 1811;
                rx.channels[acfg.ch_filter] = in_window(t, 0.2, 0.5) ? 172 : 1811;
            }
            rx.failsafe = (uint8_t)failsafe;
            rx.frame_lost = (uint8_t)(failsafe || lost);
            if (!silent) {
                imcbf_sbus_encode(&rx, b);
                if (in_window(t, 1.0, 1.2) && (k % 2 == 0)) {
                    b[24] = 0xA5; /* broken footer */
                    corrupted++;
                }
                emit(&g, &r, t_us + 1200u, FW_PORT_RX, b, IMCBF_SBUS_FRAME_LEN);
            }
            if (in_window(t, 1.0, 1.2)) {
                uint8_t junk[7];
                for (int i = 0; i < 7; i++) junk[i] = (uint8_t)(cl_uniform(&rng) * 256.0);
                junk[0] = (k % 2) ? 0x0F : 0xFA; /* false frame starts on either UART */
                emit(&g, &r, t_us + 1900u, (uint8_t)(k % 2), junk, sizeof junk);
                corrupted++;
            }
        }
        /* the flight controller follows the latest frame it decoded */
        if (g.fc_have) imcbf_app_channels_to_input(&acfg, &g.fc_frame, &u_plant);
        cl_plant_advance(&fcfg, &x, &u_plant, 0.0025, &min_h, &violations);
        const double sp = sqrt((double)(x.v[0] * x.v[0] + x.v[1] * x.v[1] + x.v[2] * x.v[2]));
        if (sp > top_speed) top_speed = sp;
    }
    fclose(g.f);
    imcbf_app_counters_t c;
    imcbf_app_counters(&app, &c);
    printf("gen_stream: %u control periods (%.2f s), %u filter steps, %u nav packets, %u rejected, %u stale steps, "
           "%u rx frames (%u flagged), %u corrupted records\n",
           steps, duration, g.steps, c.nav_packets, c.nav_rejected, c.stale_steps, c.rx_frames, c.rx_flagged, corrupted);
    printf("gen_stream: plant top speed %.1f m/s, min h %.3f m, %u substeps with h < 0, min h_I %.3f m, final x = %.2f m\n",
           top_speed, min_h, violations, g.min_h_i, (double)x.p[0]);
    return 0;
}
