/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file imcbf_app.c
 * @brief Portable application core (see imcbf_app.h for the failsafe table and the frames).
 */
#include "imcbf_app.h"

#include <string.h>
#include "imcbf_math.h"

#define APP_MAGIC (0x41505031UL)
#define APP_STICK_CENTRE IMCBF_REAL(992.0)
#define APP_STICK_HALF_SPAN IMCBF_REAL(800.0)
#define APP_THROTTLE_LOW IMCBF_REAL(172.0)
#define APP_THROTTLE_SPAN IMCBF_REAL(1639.0)
#define APP_DEG_PER_RAD IMCBF_REAL(57.295779513082320876798)
#define APP_IDLE_GAP_US (1000U)
/* time differences at or above this are a time before the reference (modulo 2^32) */
#define APP_HALF_RANGE_US (0x80000000UL)

/* ------------------------------------------------------------------ the receiver protocols */

/** Everything that differs between the receiver protocols (the output to the flight controller
 *  uses the receiver's protocol): one row per protocol, so that decoding, encoding and the
 *  failsafe behaviour are read from one description instead of being tested where they act. */
typedef struct {
    uint32_t default_decimation; /* one output frame every this many steps (imcbf_app_default_config) */
    uint32_t frame_spacing_us;   /* least time between the starts of two output frames, us; 0: none */
    uint32_t frame_len;          /* bytes of an output RC frame */
    uint32_t failsafe_silent;    /* 1: the RC frame has no failsafe flag, so a failsafe stops the output
                                    and the flight controller's receiver-loss failsafe fires; 0: frames
                                    go on with the failsafe and frame-lost flags set */
    imcbf_error_t (*encode)(const imcbf_rc_frame_t *frame, uint8_t *out); /* output RC frame */
    uint32_t (*push)(imcbf_app_t *app, uint8_t byte, uint32_t now_us, imcbf_rc_frame_t *frame); /* 1: an RC frame completed */
    void (*idle)(imcbf_app_t *app);       /* an idle line (a gap of more than APP_IDLE_GAP_US) */
    void (*byte_error)(imcbf_app_t *app); /* a byte with a parity, framing or noise error */
    uint32_t (*radio)(const imcbf_app_t *app, uint32_t now_us, uint8_t *out, uint32_t cap); /* telemetry
                                    frame toward the radio, its length; 0: none */
} app_protocol_t;

static imcbf_error_t sbus_encode(const imcbf_rc_frame_t *frame, uint8_t *out);
static uint32_t sbus_push(imcbf_app_t *app, uint8_t byte, uint32_t now_us, imcbf_rc_frame_t *frame);
static void sbus_idle(imcbf_app_t *app);
static void sbus_byte_error(imcbf_app_t *app);
static uint32_t sbus_radio(const imcbf_app_t *app, uint32_t now_us, uint8_t *out, uint32_t cap);
static imcbf_error_t crsf_encode(const imcbf_rc_frame_t *frame, uint8_t *out);
static uint32_t crsf_push(imcbf_app_t *app, uint8_t byte, uint32_t now_us, imcbf_rc_frame_t *frame);
static void crsf_idle(imcbf_app_t *app);
static void crsf_byte_error(imcbf_app_t *app);
static uint32_t crsf_radio(const imcbf_app_t *app, uint32_t now_us, uint8_t *out, uint32_t cap);

/** 1 for a protocol of the table. */
static uint32_t app_protocol_known(imcbf_app_rx_protocol_t protocol)
{
    return ((uint32_t)protocol < IMCBF_APP_RX_PROTOCOLS) ? 1U : 0U;
}

/** The row of a configuration's protocol (validated by the callers; an unknown value reads SBUS's). */
static const app_protocol_t *app_protocol(const imcbf_app_config_t *cfg)
{
    /* the rows, indexed by imcbf_app_rx_protocol_t */
    static const app_protocol_t app_protocols[IMCBF_APP_RX_PROTOCOLS] = {
        /* SBUS: a frame takes 3 ms on the wire, so every second step, and IMCBF_APP_SBUS_SPACING_US
         * between starts (Betaflight's parser starts a new frame only 3 ms after the last start);
         * failsafe and frame-lost flags in the frame; no checksum, so a byte error drops the rest
         * of the frame up to the idle gap; no telemetry direction toward the radio */
        {2U, IMCBF_APP_SBUS_SPACING_US, IMCBF_SBUS_FRAME_LEN, 0U, sbus_encode, sbus_push, sbus_idle, sbus_byte_error,
         sbus_radio},
        /* CRSF: a frame every step, at once (it carries its length and a CRC); no failsafe flag, so
         * a failsafe stops the output (as ExpressLRS does); a byte error restarts the decoder;
         * flight mode frames toward the radio */
        {1U, 0U, IMCBF_CRSF_RC_FRAME_LEN, 1U, crsf_encode, crsf_push, crsf_idle, crsf_byte_error, crsf_radio}};
    const uint32_t k = (app_protocol_known(cfg->rx_protocol) != 0U) ? (uint32_t)cfg->rx_protocol : 0U;
    return &app_protocols[k];
}

void imcbf_app_default_config(imcbf_app_config_t *cfg, imcbf_app_rx_protocol_t protocol)
{
    if (cfg != NULL) {
        uint32_t i;
        (void)memset(cfg, 0, sizeof(*cfg));
        cfg->rx_protocol = (app_protocol_known(protocol) != 0U) ? protocol : IMCBF_APP_RX_SBUS;
        cfg->ch_roll = 0U;
        cfg->ch_pitch = 1U;
        cfg->ch_throttle = 2U;
        cfg->ch_yaw = 3U;
        cfg->ch_arm = 4U;
        cfg->ch_filter = 5U;
        cfg->switch_threshold = 1400U;
        for (i = 0U; i < 3U; i++) {
            cfg->rates[i].rc_rate = IMCBF_REAL(1.0);
            cfg->rates[i].super_rate = IMCBF_REAL(0.7);
        }
        cfg->rx_timeout_us = 100000U;
        cfg->nav_stale_us = IMCBF_APP_NAV_STALE_DEFAULT_US;
        cfg->nav_loss_us = IMCBF_APP_NAV_LOSS_DEFAULT_US;
        cfg->nav_loss_action = IMCBF_APP_NAV_LOSS_FC_FAILSAFE;
        cfg->nav_recover_us = IMCBF_APP_NAV_RECOVER_DEFAULT_US;
        cfg->ground_allowance_m = IMCBF_APP_GROUND_ALLOWANCE_DEFAULT_M;
        cfg->nav_delay_s = IMCBF_REAL(0.0);
        cfg->output_decimation = app_protocol(cfg)->default_decimation;
        cfg->ins_mode_mask = 0x04U;
        cfg->origin_lla[0] = IMCBF_APP_ORIGIN_UNSET;
        cfg->origin_lla[1] = IMCBF_APP_ORIGIN_UNSET;
        cfg->origin_lla[2] = IMCBF_APP_ORIGIN_UNSET;
    }
}

static uint32_t app_in_range(imcbf_real_t v, imcbf_real_t lo, imcbf_real_t hi)
{
    return ((imcbf_is_finite(v) != 0U) && (v >= lo) && (v <= hi)) ? 1U : 0U;
}

static uint32_t finite_d(double v)
{
    /* |v| <= DBL_MAX is false for NaN and infinities */
    return ((v >= -1.0e300) && (v <= 1.0e300)) ? 1U : 0U;
}

/** The first invalid field of the receiver protocol and channel map, NULL if they are valid. */
static const char *app_channels_problem(const imcbf_app_config_t *cfg)
{
    const char *field = NULL;
    uint32_t ok = 1U;
    uint32_t i;
    const uint8_t sticks[4] = {cfg->ch_roll, cfg->ch_pitch, cfg->ch_throttle, cfg->ch_yaw};
    if (app_protocol_known(cfg->rx_protocol) == 0U) {
        field = "rx_protocol";
    }
    for (i = 0U; i < 4U; i++) {
        uint32_t j;
        ok &= (sticks[i] < IMCBF_RC_CHANNELS) ? 1U : 0U;
        for (j = i + 1U; j < 4U; j++) {
            ok &= (sticks[i] != sticks[j]) ? 1U : 0U;
        }
    }
    if ((field == NULL) && (ok == 0U)) {
        field = "ch_roll, ch_pitch, ch_throttle, ch_yaw (distinct, below 16)";
    }
    if ((field == NULL) && ((cfg->ch_arm >= IMCBF_RC_CHANNELS) || (cfg->ch_filter >= IMCBF_RC_CHANNELS))) {
        field = "ch_arm, ch_filter (below 16)";
    }
    if ((field == NULL) && (cfg->switch_threshold > IMCBF_RC_VALUE_MAX)) {
        field = "switch_threshold";
    }
    return field;
}

/** The first invalid field of an application configuration, NULL if it is valid. */
static const char *app_problem(const imcbf_app_config_t *cfg)
{
    static const char *const rc_rate[3] = {"rates[0].rc_rate", "rates[1].rc_rate", "rates[2].rc_rate"};
    static const char *const super_rate[3] = {"rates[0].super_rate", "rates[1].super_rate", "rates[2].super_rate"};
    const char *field = app_channels_problem(cfg);
    uint32_t i;
    for (i = 0U; i < 3U; i++) {
        if ((field == NULL) && (app_in_range(cfg->rates[i].rc_rate, IMCBF_REAL(0.01), IMCBF_REAL(2.55)) == 0U)) {
            field = rc_rate[i];
        }
        if ((field == NULL) && (app_in_range(cfg->rates[i].super_rate, IMCBF_REAL(0.0), IMCBF_REAL(0.95)) == 0U)) {
            field = super_rate[i];
        }
    }
    if ((field == NULL) && ((cfg->rx_timeout_us < 1000U) || (cfg->rx_timeout_us > 10000000U))) {
        field = "rx_timeout_us";
    }
    if ((field == NULL) && ((cfg->nav_stale_us < 1000U) || (cfg->nav_stale_us > 10000000U))) {
        field = "nav_stale_us";
    }
    if ((field == NULL) && ((cfg->nav_loss_us <= cfg->nav_stale_us) || (cfg->nav_loss_us > 10000000U))) {
        field = "nav_loss_us (longer than nav_stale_us, at most 10 s)";
    }
    if ((field == NULL) && (cfg->nav_loss_action != IMCBF_APP_NAV_LOSS_FC_FAILSAFE) &&
        (cfg->nav_loss_action != IMCBF_APP_NAV_LOSS_PILOT)) {
        field = "nav_loss_action";
    }
    if ((field == NULL) && (cfg->nav_recover_us > 10000000U)) {
        field = "nav_recover_us";
    }
    if ((field == NULL) && (app_in_range(cfg->ground_allowance_m, IMCBF_REAL(0.0), IMCBF_REAL(10.0)) == 0U)) {
        field = "ground_allowance_m";
    }
    if ((field == NULL) && (app_in_range(cfg->nav_delay_s, IMCBF_REAL(0.0), IMCBF_LATENCY_MAX_DELAY_S) == 0U)) {
        field = "nav_delay_s";
    }
    if ((field == NULL) && ((cfg->output_decimation < 1U) || (cfg->output_decimation > 16U))) {
        field = "output_decimation";
    }
    if ((field == NULL) && ((cfg->ins_mode_mask & 0x0FU) == 0U)) {
        field = "ins_mode_mask";
    }
    if ((field == NULL) && ((finite_d(cfg->origin_lla[0]) == 0U) || (cfg->origin_lla[0] < -89.0) || (cfg->origin_lla[0] > 89.0))) {
        field = "origin_lla[0] (latitude, deg: not set or outside [-89, 89])";
    }
    if ((field == NULL) && ((finite_d(cfg->origin_lla[1]) == 0U) || (cfg->origin_lla[1] < -180.0) || (cfg->origin_lla[1] > 180.0))) {
        field = "origin_lla[1] (longitude, deg: not set or outside [-180, 180])";
    }
    if ((field == NULL) &&
        ((finite_d(cfg->origin_lla[2]) == 0U) || (cfg->origin_lla[2] < -1000.0) || (cfg->origin_lla[2] > 10000.0))) {
        field = "origin_lla[2] (height above the WGS-84 ellipsoid, m: not set or outside [-1000, 10000])";
    }
    return field;
}

/** Horizon of the certified plan of filter settings, us (settings validated first by the caller;
 *  a horizon beyond 10 s, the longest nav_loss_us, is capped there). */
static uint32_t horizon_us(const imcbf_settings_t *st)
{
    const uint32_t coarse = st->steps - st->fine_steps; /* fine_steps <= steps (validated) */
    const imcbf_real_t fine = (imcbf_real_t)st->fine_steps * st->fine_step_dt;
    const imcbf_real_t rest = (imcbf_real_t)coarse * st->step_dt;
    const imcbf_real_t us = imcbf_clamp((fine + rest) * IMCBF_REAL(1.0e6), IMCBF_REAL(0.0), IMCBF_REAL(1.0e7)) + IMCBF_REAL(0.5);
    return (uint32_t)us;
}

/** The first field of a valid application configuration that does not fit valid filter
 *  settings, NULL if none. */
static const char *app_timing_problem(const imcbf_app_config_t *cfg, const imcbf_settings_t *st)
{
    const char *field = NULL;
    /* control_period is validated (positive, at most 1 s): the conversion is in range */
    const imcbf_real_t period_real = (st->control_period * IMCBF_REAL(1.0e6)) + IMCBF_REAL(0.5);
    const uint32_t period_us = (uint32_t)period_real;
    if (cfg->nav_stale_us < (2U * period_us)) {
        field = "nav_stale_us (at least two control periods)";
    } else if (cfg->nav_loss_us > horizon_us(st)) {
        field = "nav_loss_us (at most the certified plan's horizon)";
    } else {
        /* fits */
    }
    return field;
}

imcbf_error_t imcbf_app_validate_config(const imcbf_app_config_t *cfg)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if (cfg != NULL) {
        err = (app_problem(cfg) == NULL) ? IMCBF_OK : IMCBF_ERR_ARGUMENT_OUT_OF_RANGE;
    }
    return err;
}

/** 1 when the packets' age is inside the latency the filter was configured for (the filter
 *  rejects an older state, imcbf_filter_step_timed). */
static uint32_t app_delay_declared(const imcbf_app_config_t *cfg, const imcbf_config_t *filter_cfg)
{
    return (cfg->nav_delay_s <= (filter_cfg->settings.latency_s + filter_cfg->settings.latency_uncertainty_s)) ? 1U : 0U;
}

imcbf_error_t imcbf_app_check_config(const imcbf_app_config_t *cfg, const imcbf_config_t *filter_cfg, const char **field)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    const char *bad = "configuration";
    if ((cfg != NULL) && (filter_cfg != NULL)) {
        bad = app_problem(cfg);
        err = (bad == NULL) ? IMCBF_OK : IMCBF_ERR_ARGUMENT_OUT_OF_RANGE;
        if (err == IMCBF_OK) {
            /* the library's validation names the failed field: "settings.steps: ..." (kept in a
             * buffer of this file: the check runs once, at boot) */
            static char library_field[96];
            imcbf_validation_t report;
            err = imcbf_validate_config(filter_cfg, &report);
            if (err != IMCBF_OK) {
                (void)imcbf_validation_message(&report, library_field, (uint32_t)sizeof(library_field));
                bad = library_field;
            } else if (app_delay_declared(cfg, filter_cfg) == 0U) {
                err = IMCBF_ERR_ARGUMENT_OUT_OF_RANGE;
                bad = "nav_delay_s (above the filter's settings.latency_s + settings.latency_uncertainty_s)";
            } else {
                bad = app_timing_problem(cfg, &filter_cfg->settings);
                err = (bad == NULL) ? IMCBF_OK : IMCBF_ERR_ARGUMENT_OUT_OF_RANGE;
            }
        }
    }
    if (field != NULL) {
        *field = bad;
    }
    return err;
}

/* ------------------------------------------------------------------ sticks and rates */

static imcbf_real_t stick_to_rate(const imcbf_app_axis_rates_t *r, uint16_t value)
{
    const imcbf_real_t x =
        imcbf_clamp(((imcbf_real_t)value - APP_STICK_CENTRE) / APP_STICK_HALF_SPAN, IMCBF_REAL(-1.0), IMCBF_REAL(1.0));
    /* super_rate <= 0.95 (validated): the denominator is >= 0.05 */
    const imcbf_real_t deg = (IMCBF_REAL(200.0) * r->rc_rate * x) / (IMCBF_REAL(1.0) - (r->super_rate * IMCBF_FABS(x)));
    return deg / APP_DEG_PER_RAD;
}

static uint16_t round_channel(imcbf_real_t v)
{
    /* v is clamped to [0, 2047] first, so the conversion is in range */
    const imcbf_real_t c = imcbf_clamp(v, IMCBF_REAL(0.0), (imcbf_real_t)IMCBF_RC_VALUE_MAX);
    return (uint16_t)(c + IMCBF_REAL(0.5));
}

static uint16_t rate_to_stick(const imcbf_app_axis_rates_t *r, imcbf_real_t rate_rad)
{
    const imcbf_real_t deg = (imcbf_is_finite(rate_rad) != 0U) ? (rate_rad * APP_DEG_PER_RAD) : IMCBF_REAL(0.0);
    /* rc_rate >= 0.01 (validated): the denominator is >= 2 */
    const imcbf_real_t x = imcbf_clamp(deg / ((IMCBF_REAL(200.0) * r->rc_rate) + (r->super_rate * IMCBF_FABS(deg))),
                                       IMCBF_REAL(-1.0), IMCBF_REAL(1.0));
    return round_channel(APP_STICK_CENTRE + (APP_STICK_HALF_SPAN * x));
}

imcbf_error_t imcbf_app_channels_to_input(const imcbf_app_config_t *cfg, const imcbf_rc_frame_t *frame,
                                          imcbf_quad_input_t *u)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if ((cfg != NULL) && (frame != NULL) && (u != NULL) && (imcbf_app_validate_config(cfg) == IMCBF_OK)) {
        const imcbf_real_t t = ((imcbf_real_t)frame->channels[cfg->ch_throttle] - APP_THROTTLE_LOW) / APP_THROTTLE_SPAN;
        u->throttle = imcbf_clamp(t, IMCBF_REAL(0.0), IMCBF_REAL(1.0));
        u->rate[0] = stick_to_rate(&cfg->rates[0], frame->channels[cfg->ch_roll]);
        u->rate[1] = stick_to_rate(&cfg->rates[1], frame->channels[cfg->ch_pitch]);
        u->rate[2] = -stick_to_rate(&cfg->rates[2], frame->channels[cfg->ch_yaw]);
        err = IMCBF_OK;
    } else if ((cfg != NULL) && (frame != NULL) && (u != NULL)) {
        err = IMCBF_ERR_ARGUMENT_OUT_OF_RANGE;
    } else {
        /* NULL argument */
    }
    return err;
}

imcbf_error_t imcbf_app_input_to_channels(const imcbf_app_config_t *cfg, const imcbf_quad_input_t *u,
                                          imcbf_rc_frame_t *frame)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if ((cfg != NULL) && (frame != NULL) && (u != NULL) && (imcbf_app_validate_config(cfg) == IMCBF_OK)) {
        const imcbf_real_t t = (imcbf_is_finite(u->throttle) != 0U) ? u->throttle : IMCBF_REAL(0.0);
        const imcbf_real_t tc = imcbf_clamp(t, IMCBF_REAL(0.0), IMCBF_REAL(1.0));
        const imcbf_real_t yaw = (imcbf_is_finite(u->rate[2]) != 0U) ? -u->rate[2] : IMCBF_REAL(0.0);
        frame->channels[cfg->ch_throttle] = round_channel(APP_THROTTLE_LOW + (APP_THROTTLE_SPAN * tc));
        frame->channels[cfg->ch_roll] = rate_to_stick(&cfg->rates[0], u->rate[0]);
        frame->channels[cfg->ch_pitch] = rate_to_stick(&cfg->rates[1], u->rate[1]);
        frame->channels[cfg->ch_yaw] = rate_to_stick(&cfg->rates[2], yaw);
        err = IMCBF_OK;
    } else if ((cfg != NULL) && (frame != NULL) && (u != NULL)) {
        err = IMCBF_ERR_ARGUMENT_OUT_OF_RANGE;
    } else {
        /* NULL argument */
    }
    return err;
}

/* ------------------------------------------------------------------ navigation */

imcbf_error_t imcbf_app_nav_to_state(const imcbf_app_config_t *cfg, const imcbf_vn_common_t *nav,
                                     imcbf_quad_state_t *x)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if ((cfg != NULL) && (nav != NULL) && (x != NULL)) {
        const uint32_t need = ((uint32_t)1U << (uint32_t)IMCBF_VN_QUATERNION) | ((uint32_t)1U << (uint32_t)IMCBF_VN_ANGULAR_RATE) |
                              ((uint32_t)1U << (uint32_t)IMCBF_VN_POSITION) | ((uint32_t)1U << (uint32_t)IMCBF_VN_VELOCITY);
        const uint32_t has_status = (((uint32_t)nav->present & ((uint32_t)1U << (uint32_t)IMCBF_VN_INS_STATUS)) != 0U) ? 1U : 0U;
        const uint32_t mode = (uint32_t)nav->ins_status & 0x3U;
        const uint32_t mode_ok = (has_status != 0U) ? ((((uint32_t)cfg->ins_mode_mask >> mode) & 1U))
                                                    : ((((uint32_t)cfg->ins_mode_mask & 0x0FU) == 0x0FU) ? 1U : 0U);
        err = IMCBF_ERR_ARGUMENT_OUT_OF_RANGE;
        if ((((uint32_t)nav->present & need) == need) && (mode_ok != 0U)) {
            const double rad = 3.14159265358979323846 / 180.0;
            const double north = (nav->position_lla[0] - cfg->origin_lla[0]) * rad * IMCBF_APP_EARTH_RADIUS_M;
            const double east = (nav->position_lla[1] - cfg->origin_lla[1]) * rad * IMCBF_APP_EARTH_RADIUS_M *
                                cos(cfg->origin_lla[0] * rad);
            x->p[0] = (imcbf_real_t)north;
            x->p[1] = (imcbf_real_t)(-east);
            x->p[2] = (imcbf_real_t)(nav->position_lla[2] - cfg->origin_lla[2]);
            /* body FRD -> FLU and NED -> NWU: conjugation by a half turn about x */
            x->q[0] = nav->quaternion[0];
            x->q[1] = nav->quaternion[1];
            x->q[2] = -nav->quaternion[2];
            x->q[3] = -nav->quaternion[3];
            x->v[0] = nav->velocity_ned[0];
            x->v[1] = -nav->velocity_ned[1];
            x->v[2] = -nav->velocity_ned[2];
            x->w[0] = nav->angular_rate[0];
            x->w[1] = -nav->angular_rate[1];
            x->w[2] = -nav->angular_rate[2];
            err = IMCBF_OK;
        }
    }
    return err;
}

imcbf_error_t imcbf_app_state_to_nav(const imcbf_app_config_t *cfg, const imcbf_quad_state_t *x, uint64_t time_ns,
                                     uint16_t ins_status, imcbf_vn_common_t *nav)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if ((cfg != NULL) && (x != NULL) && (nav != NULL)) {
        const double rad = 3.14159265358979323846 / 180.0;
        (void)memset(nav, 0, sizeof(*nav));
        const uint32_t fields = ((uint32_t)1U << (uint32_t)IMCBF_VN_TIME_STARTUP) | ((uint32_t)1U << (uint32_t)IMCBF_VN_QUATERNION) |
                                ((uint32_t)1U << (uint32_t)IMCBF_VN_ANGULAR_RATE) | ((uint32_t)1U << (uint32_t)IMCBF_VN_POSITION) |
                                ((uint32_t)1U << (uint32_t)IMCBF_VN_VELOCITY) | ((uint32_t)1U << (uint32_t)IMCBF_VN_INS_STATUS);
        nav->present = (uint16_t)fields;
        nav->time_startup_ns = time_ns;
        nav->quaternion[0] = x->q[0];
        nav->quaternion[1] = x->q[1];
        nav->quaternion[2] = -x->q[2];
        nav->quaternion[3] = -x->q[3];
        nav->angular_rate[0] = x->w[0];
        nav->angular_rate[1] = -x->w[1];
        nav->angular_rate[2] = -x->w[2];
        nav->velocity_ned[0] = x->v[0];
        nav->velocity_ned[1] = -x->v[1];
        nav->velocity_ned[2] = -x->v[2];
        nav->position_lla[0] = cfg->origin_lla[0] + ((double)x->p[0] / (IMCBF_APP_EARTH_RADIUS_M * rad));
        nav->position_lla[1] = cfg->origin_lla[1] + ((-(double)x->p[1]) /
                                                     (IMCBF_APP_EARTH_RADIUS_M * rad * cos(cfg->origin_lla[0] * rad)));
        nav->position_lla[2] = cfg->origin_lla[2] + (double)x->p[2];
        nav->ins_status = ins_status;
        err = IMCBF_OK;
    }
    return err;
}

/* ------------------------------------------------------------------ VN-200 configuration */

/** Append text at buf[*n], up to cap; *ok cleared when it does not fit. */
static void put_text(char *buf, uint32_t cap, uint32_t *n, const char *text, uint32_t *ok)
{
    uint32_t i;
    for (i = 0U; (i < IMCBF_APP_VN_COMMAND_MAX) && (text[i] != '\0'); i++) {
        if (*n < cap) {
            buf[*n] = text[i];
            (*n)++;
        } else {
            *ok = 0U;
        }
    }
}

uint32_t imcbf_app_vn_command(uint32_t k, uint32_t baud, char *buf, uint32_t cap)
{
    static const char *const body[IMCBF_APP_VN_ALL_COMMANDS] = {"VNWRG,06,0", "VNWRG,75,1,2,01,10F1", "VNWRG,05,",
                                                                 "VNRRG,06",   "VNRRG,75",             "VNRRG,05"};
    static const char hex[] = "0123456789ABCDEF";
    uint32_t n = 0U;
    uint32_t ok = ((buf != NULL) && (k < IMCBF_APP_VN_ALL_COMMANDS) && (baud >= 1U) && (baud <= 99999999U)) ? 1U : 0U;
    if (ok != 0U) {
        uint32_t i;
        uint8_t cs = 0U;
        put_text(buf, cap, &n, "$", &ok);
        put_text(buf, cap, &n, body[k], &ok);
        if (k == 2U) {
            char digits[8];
            uint32_t nd = 0U;
            uint32_t v = baud;
            /* at most 8 digits: baud <= 99999999 */
            for (i = 0U; (i < 8U) && ((v != 0U) || (nd == 0U)); i++) {
                digits[nd] = hex[v % 10U]; /* the first ten are the decimal digits */
                nd++;
                v /= 10U;
            }
            for (i = 0U; i < nd; i++) {
                if (n < cap) {
                    buf[n] = digits[nd - 1U - i];
                    n++;
                } else {
                    ok = 0U;
                }
            }
        }
        for (i = 1U; (i < n) && (i < cap); i++) {
            cs ^= (uint8_t)buf[i];
        }
        {
            const char tail[6] = {'*', hex[(uint32_t)cs >> 4U], hex[(uint32_t)cs & 0x0FU], '\r', '\n', '\0'};
            put_text(buf, cap, &n, tail, &ok);
        }
    }
    return (ok != 0U) ? n : 0U;
}

/* ------------------------------------------------------------------ the step */

static uint32_t app_ready(const imcbf_app_t *app)
{
    return ((app != NULL) && (app->magic == APP_MAGIC)) ? 1U : 0U;
}

static uint32_t rx_lost(const imcbf_app_t *app, uint32_t now_us)
{
    return ((app->rx_have != 0U) && ((now_us - app->rx_time_us) > app->cfg.rx_timeout_us)) ? 1U : 0U;
}

static uint32_t rx_flagged(const imcbf_rc_frame_t *f)
{
    return ((f->failsafe != 0U) || (f->frame_lost != 0U)) ? 1U : 0U;
}

/** 1 when the frame in use is a frame-lost repeat of the last frame without flags. */
static uint32_t rx_repeat(const imcbf_app_t *app)
{
    return ((app->rx.failsafe == 0U) && (app->rx.frame_lost != 0U) && (app->rx_clean_have != 0U)) ? 1U : 0U;
}

static uint32_t nav_stale(const imcbf_app_t *app, uint32_t now_us)
{
    return ((app->nav_have == 0U) || ((now_us - app->nav_time_us) > app->cfg.nav_stale_us)) ? 1U : 0U;
}

static void send_frame(imcbf_app_t *app, const imcbf_rc_frame_t *f)
{
    uint8_t buf[IMCBF_APP_MAX_FRAME];
    const app_protocol_t *pr = app_protocol(&app->cfg);
    /* channels come from a decoded frame or round_channel, so the encoding succeeds */
    const imcbf_error_t e = pr->encode(f, buf);
    if ((e == IMCBF_OK) && (app->io.frame != NULL)) {
        app->io.frame(app->io.ctx, buf, pr->frame_len);
        app->count.frames_out++;
    }
}

/** A CRSF link statistics frame: forwarded unchanged unless the receiver is lost (or not there
 *  yet), so that after the timeout the flight controller hears nothing and fails safe. */
static void forward_link(imcbf_app_t *app, const imcbf_crsf_link_statistics_t *link, uint32_t now_us)
{
    const uint32_t live = ((app->rx_have != 0U) && (rx_lost(app, now_us) == 0U)) ? 1U : 0U;
    if ((app->prearm_failure == 0U) && (live == 0U)) {
        app->count.link_held++;
    } else if (app->io.frame != NULL) {
        app->io.frame(app->io.ctx, link->frame, IMCBF_CRSF_LINK_STATISTICS_FRAME_LEN);
        app->count.link_out++;
    } else {
        /* no output callback */
    }
}

/* the rows of app_protocols */

static imcbf_error_t sbus_encode(const imcbf_rc_frame_t *frame, uint8_t *out)
{
    return imcbf_sbus_encode(frame, out);
}

static uint32_t sbus_push(imcbf_app_t *app, uint8_t byte, uint32_t now_us, imcbf_rc_frame_t *frame)
{
    uint32_t ready = 0U;
    (void)now_us;
    if (app->rx_discard == 0U) {
        (void)imcbf_sbus_push(&app->sbus, byte, frame, &ready);
    } else {
        /* after a byte error the rest of the frame is dropped up to the idle gap */
    }
    return ready;
}

static void sbus_idle(imcbf_app_t *app)
{
    imcbf_sbus_idle(&app->sbus);
    app->rx_discard = 0U;
}

static void sbus_byte_error(imcbf_app_t *app)
{
    /* SBUS has no checksum, parity is its only check: the frame is dropped up to the idle gap */
    imcbf_sbus_idle(&app->sbus);
    app->rx_discard = 1U;
}

static uint32_t sbus_radio(const imcbf_app_t *app, uint32_t now_us, uint8_t *out, uint32_t cap)
{
    /* SBUS carries nothing toward the radio: the LED and the arm channel tell the pilot */
    (void)app;
    (void)now_us;
    (void)out;
    (void)cap;
    return 0U;
}

static imcbf_error_t crsf_encode(const imcbf_rc_frame_t *frame, uint8_t *out)
{
    return imcbf_crsf_encode_rc(frame, out);
}

static uint32_t crsf_push(imcbf_app_t *app, uint8_t byte, uint32_t now_us, imcbf_rc_frame_t *frame)
{
    imcbf_crsf_link_statistics_t link;
    uint32_t kind = IMCBF_CRSF_READY_NONE;
    (void)imcbf_crsf_push(&app->crsf, byte, frame, &link, &kind);
    if (kind == IMCBF_CRSF_READY_LINK_STATISTICS) {
        app->link_lq = (uint32_t)link.uplink_lq;
        if (link.active_antenna != 0U) {
            app->link_rssi = (uint32_t)link.uplink_rssi_ant2;
        } else {
            app->link_rssi = (uint32_t)link.uplink_rssi_ant1;
        }
        forward_link(app, &link, now_us);
    }
    return (kind == IMCBF_CRSF_READY_RC) ? 1U : 0U;
}

static void crsf_idle(imcbf_app_t *app)
{
    /* frames carry their length and a CRC: an idle line needs no resynchronisation */
    (void)app;
}

static void crsf_byte_error(imcbf_app_t *app)
{
    /* frames carry a CRC: restarting the decoder drops the frame in progress */
    imcbf_crsf_decoder_init(&app->crsf);
}

static uint32_t crsf_radio(const imcbf_app_t *app, uint32_t now_us, uint8_t *out, uint32_t cap)
{
    return imcbf_app_crsf_flight_mode(imcbf_app_radio_text(app, now_us), out, cap);
}

/** 1 when a position is on the ground: outside the fence, but inside it when raised by the
 *  ground allowance (below the floor, within the allowance). */
static uint32_t on_ground(const imcbf_app_t *app, const imcbf_real_t p[3])
{
    const imcbf_real_t raised[3] = {p[0], p[1], p[2] + app->cfg.ground_allowance_m};
    return ((imcbf_fence_h(&app->fence, p, NULL) < IMCBF_REAL(0.0)) &&
            (imcbf_fence_h(&app->fence, raised, NULL) >= IMCBF_REAL(0.0))) ? 1U : 0U;
}

/** The arming checks at a step (x the measured state, NULL when navigation is stale): a new
 *  arming is allowed or refused; a refusal stands until the pilot's arm switch is off. */
/** What would refuse arming now (IMCBF_APP_REFUSE_* bits); fresh is 1 when the navigation
 *  state in use is from a packet within nav_stale_us. */
static uint32_t arm_reasons(const imcbf_app_t *app, uint32_t fresh)
{
    uint32_t why = 0U;
    if ((fresh == 0U) || (app->nav_lost != 0U) || (app->nav_mode != 2U)) {
        why |= IMCBF_APP_REFUSE_NO_NAV;
    } else if (app->outside != 0U) {
        why |= IMCBF_APP_REFUSE_OUTSIDE_FENCE;
    } else {
        /* navigation and position fine */
    }
    if (app->sensor_ready == 0U) {
        why |= IMCBF_APP_REFUSE_SENSOR;
    }
    return why;
}

static void arm_update(imcbf_app_t *app, const imcbf_quad_state_t *x)
{
    if (x != NULL) {
        app->ground = on_ground(app, x->p);
        app->outside = ((imcbf_fence_h(&app->fence, x->p, NULL) < IMCBF_REAL(0.0)) && (app->ground == 0U)) ? 1U : 0U;
    }
    if (app->armed == 0U) {
        app->arm_allowed = 0U;
        app->arm_refusal = 0U;
    } else if ((app->arm_allowed == 0U) && (app->arm_refusal == 0U)) {
        const uint32_t why = arm_reasons(app, (x != NULL) ? 1U : 0U);
        if (why == 0U) {
            app->arm_allowed = 1U;
        } else {
            app->arm_refusal = why;
            app->count.arm_refusals++;
        }
    } else {
        /* the decision stands while the switch is on */
    }
}

/** Navigation loss at a step: stale for more than nav_loss_us starts the loss; a stale step
 *  interrupts a recovery. */
static void nav_loss_update(imcbf_app_t *app, uint32_t now_us, const imcbf_quad_state_t *x)
{
    if ((x == NULL) && (app->nav_have != 0U)) {
        app->nav_recovering = 0U;
        if ((app->nav_lost == 0U) && ((now_us - app->nav_time_us) > app->cfg.nav_loss_us)) {
            app->nav_lost = 1U;
            app->count.nav_losses++;
        }
    }
}

/** A valid navigation packet at now_us after a loss: the recovery time runs; at its end the
 *  filter starts afresh. */
static void nav_recover(imcbf_app_t *app, uint32_t now_us)
{
    if (app->nav_lost != 0U) {
        if (app->nav_recovering == 0U) {
            app->nav_recovering = 1U;
            app->nav_recover_time_us = now_us;
        }
        if ((now_us - app->nav_recover_time_us) >= app->cfg.nav_recover_us) {
            app->nav_lost = 0U;
            app->nav_recovering = 0U;
            (void)imcbf_filter_reset(&app->filter);
        }
    }
}

/** 1 when an output frame may go out now (wire_us): frames start at least the protocol's spacing
 *  apart, so that late or bunched steps never send them back to back (a frame that is due earlier
 *  waits for the next step). */
static uint32_t frame_spaced(const imcbf_app_t *app)
{
    return ((app->frame_sent == 0U) || ((app->wire_us - app->frame_wire_us) >= app_protocol(&app->cfg)->frame_spacing_us))
               ? 1U : 0U;
}

/* ------------------------------------------------------------------ what the flight controller received */

/** Clear the history of the inputs the flight controller received: what it flies now is its own
 *  failsafe's choice, so no prediction may use the inputs before (states are rejected until the
 *  history covers the navigation delay again). */
static void sent_clear(imcbf_app_t *app)
{
    if ((app->sent.count != 0U) || (app->sent_next_have != 0U)) {
        app->count.history_resets++;
    }
    /* nav_delay_s was validated at init: in [0, IMCBF_LATENCY_MAX_DELAY_S] */
    (void)imcbf_latency_init(&app->sent, app->cfg.nav_delay_s, IMCBF_REAL(0.0));
    app->sent_next_have = 0U;
}

/** The newest input sent enters the history once time has moved past it; until then a frame sent
 *  at the same time (or stamped earlier) replaces it: the flight controller flies the last frame
 *  it got. */
static void sent_flush(imcbf_app_t *app, uint32_t now_us)
{
    const uint32_t since = now_us - app->sent_next_us;
    if ((app->sent_next_have != 0U) && (since != 0U) && (since < APP_HALF_RANGE_US)) {
        /* strictly after every entry pushed before, and finite: the push succeeds */
        (void)imcbf_latency_push(&app->sent, app->sent_next_us, &app->sent_next);
        app->sent_next_have = 0U;
    }
}

/** A frame went out at app->wire_us: from then on the flight controller flies its channels (the
 *  rate curve is Betaflight's, so decoding them gives the input it tracks). */
static void sent_record(imcbf_app_t *app, const imcbf_rc_frame_t *f)
{
    imcbf_quad_input_t u;
    (void)imcbf_app_channels_to_input(&app->cfg, f, &u);
    sent_flush(app, app->wire_us);
    if (app->sent_next_have == 0U) {
        app->sent_next_us = app->wire_us;
    }
    app->sent_next = u;
    app->sent_next_have = 1U;
}

/** One filter step at now_us; x is NULL when navigation is stale. */
static void run_step(imcbf_app_t *app, uint32_t now_us, const imcbf_quad_state_t *x)
{
    imcbf_quad_state_t xs;
    imcbf_quad_input_t pilot;
    imcbf_quad_input_t out;
    imcbf_diagnostics_t diag;
    imcbf_app_telemetry_t tel;
    uint32_t t0 = 0U;
    uint32_t t1 = 0U;
    /* the receiver's age at the time the step runs: a catch-up step's grid time may be older
     * than the last receiver frame */
    const uint32_t lost = rx_lost(app, app->wire_us);
    const uint32_t repeat = (app->rx_have != 0U) ? rx_repeat(app) : 0U;
    const uint32_t flagged = ((app->rx_have != 0U) && (repeat == 0U)) ? rx_flagged(&app->rx) : 0U;
    /* a protocol without a failsafe flag stops the output after the receiver timeout */
    const uint32_t no_flag = app_protocol(&app->cfg)->failsafe_silent;
    uint32_t silent = ((lost != 0U) && (no_flag != 0U)) ? 1U : 0U;
    const uint32_t sticks_valid = ((app->rx_have != 0U) && (lost == 0U) && (flagged == 0U)) ? 1U : 0U;
    const uint32_t stale = (x == NULL) ? 1U : 0U;
    uint32_t armed_on;
    uint32_t enforcing;
    uint32_t nav_failsafe;
    uint32_t sent = 0U;
    imcbf_error_t err;
    imcbf_error_t pred_err = IMCBF_OK;

    nav_loss_update(app, now_us, x);
    arm_update(app, x);
    armed_on = ((app->rx_have != 0U) && (app->arm_allowed != 0U) && (app->filter_on != 0U)) ? 1U : 0U;
    /* no enforcing before the first valid navigation packet (no state, no plan), after a loss
     * until the recovery, or on the ground (the filter acts from the fence floor up) */
    enforcing = ((armed_on != 0U) && (app->nav_have != 0U) && (app->nav_lost == 0U) && (app->ground == 0U)) ? 1U : 0U;
    nav_failsafe = ((armed_on != 0U) && (app->nav_lost != 0U) &&
                    (app->cfg.nav_loss_action == IMCBF_APP_NAV_LOSS_FC_FAILSAFE)) ? 1U : 0U;
    if ((nav_failsafe != 0U) && (no_flag != 0U)) {
        silent = 1U; /* the flight controller's receiver-loss failsafe */
    }

    if (sticks_valid != 0U) {
        (void)imcbf_app_channels_to_input(&app->cfg, &app->rx, &pilot);
    } else {
        /* neutral pilot: throttle 0, zero rates (the paper's radio-loss free fall) */
        (void)memset(&pilot, 0, sizeof(pilot));
    }
    if (app->io.counter != NULL) {
        t0 = app->io.counter();
    }
    if (x != NULL) {
        /* the packet's state predicted over its age with the inputs the flight controller
         * received, decoded from the frames sent (the filter's own outputs are not what it got
         * when a frame passed unchanged, was held for the spacing or decimation, or a failsafe
         * decided) */
        sent_flush(app, now_us);
        pred_err = imcbf_latency_predict(&app->sent, &app->model, x, now_us, &xs);
    }
    if ((x == NULL) || (pred_err != IMCBF_OK)) {
        /* no navigation, or a history that does not cover the packet's age (after init or a
         * failsafe): a zero quaternion is outside the domain, the filter follows its plan (or
         * holds its last output, the hover input after init) */
        (void)memset(&xs, 0, sizeof(xs));
    }
    err = imcbf_filter_step(&app->filter, &xs, &pilot, &out, &diag);
    if (pred_err != IMCBF_OK) {
        err = pred_err; /* the first cause */
    }
    if (app->io.counter != NULL) {
        t1 = app->io.counter();
    }

    if ((app->steps % app->cfg.output_decimation) == 0U) {
        app->frame_due = 1U;
    }
    if ((app->rx_have != 0U) && (silent == 0U) && (app->frame_due != 0U) && (frame_spaced(app) != 0U)) {
        imcbf_rc_frame_t f;
        f = app->rx;
        if ((lost != 0U) || (nav_failsafe != 0U)) {
            f.frame_lost = 1U;
            f.failsafe = 1U;
        }
        if (app->arm_refusal != 0U) {
            f.channels[app->cfg.ch_arm] = (uint16_t)IMCBF_APP_DISARMED_VALUE;
        }
        if (enforcing != 0U) {
            const uint32_t raw = ((sticks_valid != 0U) && (diag.status == (imcbf_status_t)IMCBF_STATUS_PASSIVE) &&
                                  (diag.pilot_clamped == 0U)) ? 1U : 0U;
            if (raw == 0U) {
                (void)imcbf_app_input_to_channels(&app->cfg, &out, &f);
            }
        }
        send_frame(app, &f);
        app->frame_due = 0U;
        app->frame_sent = 1U;
        app->frame_wire_us = app->wire_us;
        sent = 1U;
        if (nav_failsafe != 0U) {
            sent_clear(app); /* the flight controller's own failsafe decides what it flies */
        } else {
            /* flags of the receiver pass through: the flight controller is configured to fly the
             * channels it receives then (firmware/README.md), the only way the filter saves a
             * drone on radio loss */
            sent_record(app, &f);
        }
    }
    if ((sent == 0U) && (silent != 0U)) {
        sent_clear(app); /* the output stopped: the flight controller's receiver-loss failsafe */
    }

    tel.time_us = now_us;
    tel.step = app->steps;
    tel.h_implicit = diag.h_implicit;
    tel.lambda = diag.lambda;
    tel.status = (uint32_t)diag.status;
    tel.error = (uint32_t)err;
    /* every condition below is 0 or 1 */
    tel.flags = (app->armed * IMCBF_APP_FLAG_ARMED) | (app->filter_on * IMCBF_APP_FLAG_FILTER_ON) |
                (enforcing * IMCBF_APP_FLAG_ENFORCING) | (flagged * IMCBF_APP_FLAG_RX_FAILSAFE) |
                (lost * IMCBF_APP_FLAG_RX_LOST) | (stale * IMCBF_APP_FLAG_NAV_STALE) | (repeat * IMCBF_APP_FLAG_RX_FRAME_LOST) |
                (((app->arm_refusal != 0U) ? 1U : 0U) * IMCBF_APP_FLAG_ARM_REFUSED) |
                (app->nav_lost * IMCBF_APP_FLAG_NAV_LOST) | (app->ground * IMCBF_APP_FLAG_GROUND);
    tel.arm_refusal = app->arm_refusal;
    tel.step_ticks = t1 - t0;
    if ((app->cfg.step_budget_ticks != 0U) && (tel.step_ticks > app->cfg.step_budget_ticks)) {
        tel.flags |= IMCBF_APP_FLAG_DEADLINE_MISS;
        app->count.deadline_misses++;
    }
    tel.link_lq = app->link_lq;
    tel.link_rssi = app->link_rssi;
    tel.applied = out;
    if (app->io.telemetry != NULL) {
        app->io.telemetry(app->io.ctx, &tel);
    }
    if (x == NULL) {
        app->count.stale_steps++;
    }
    app->last_status = (uint32_t)diag.status;
    app->last_enforcing = enforcing;
    app->steps++;
    app->step_time_us = now_us;
    app->stepped = 1U;
}

/** The telemetry slot toward the radio: right after a receiver RC frame (a receiver on a
 *  half-duplex line listens then), at most every IMCBF_APP_RADIO_PERIOD_US. */
static void radio_slot(imcbf_app_t *app, uint32_t now_us)
{
    if ((app->io.radio != NULL) &&
        ((app->radio_have == 0U) || ((now_us - app->radio_time_us) >= IMCBF_APP_RADIO_PERIOD_US))) {
        uint8_t buf[IMCBF_APP_CRSF_FLIGHT_MODE_FRAME_MAX];
        const uint32_t n = app_protocol(&app->cfg)->radio(app, now_us, buf, (uint32_t)sizeof(buf));
        if (n != 0U) {
            app->io.radio(app->io.ctx, buf, n);
            app->count.radio_out++;
            app->radio_have = 1U;
            app->radio_time_us = now_us;
        }
    }
}

/* ------------------------------------------------------------------ API */

imcbf_error_t imcbf_app_init(imcbf_app_t *app, const imcbf_app_config_t *cfg, const imcbf_config_t *filter_cfg,
                             imcbf_real_t *plan_buffer, uint32_t plan_buffer_len, const imcbf_app_io_t *io)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if ((app != NULL) && (cfg != NULL) && (filter_cfg != NULL) && (plan_buffer != NULL)) {
        err = imcbf_app_validate_config(cfg);
        if ((err == IMCBF_OK) && (app_delay_declared(cfg, filter_cfg) == 0U)) {
            err = IMCBF_ERR_ARGUMENT_OUT_OF_RANGE;
        }
        if ((err == IMCBF_OK) && (imcbf_validate_settings(&filter_cfg->settings, NULL) == IMCBF_OK) &&
            (app_timing_problem(cfg, &filter_cfg->settings) != NULL)) {
            err = IMCBF_ERR_ARGUMENT_OUT_OF_RANGE;
        }
        if (err == IMCBF_OK) {
            (void)memset(app, 0, sizeof(*app));
            err = imcbf_filter_init(&app->filter, filter_cfg, plan_buffer, plan_buffer_len);
        }
        if (err == IMCBF_OK) {
            app->fence = filter_cfg->fence;
            app->cfg = *cfg;
            app->model = filter_cfg->model;
            /* nav_delay_s was validated: in [0, IMCBF_LATENCY_MAX_DELAY_S] */
            (void)imcbf_latency_init(&app->sent, cfg->nav_delay_s, IMCBF_REAL(0.0));
            /* control_period was validated by imcbf_filter_init (positive, at most 1 s) */
            const imcbf_real_t period_us = (filter_cfg->settings.control_period * IMCBF_REAL(1.0e6)) + IMCBF_REAL(0.5);
            app->period_us = (uint32_t)period_us;
            if (io != NULL) {
                app->io = *io;
            }
            imcbf_sbus_decoder_init(&app->sbus);
            imcbf_crsf_decoder_init(&app->crsf);
            imcbf_vn_decoder_init(&app->vn);
            app->link_lq = IMCBF_APP_LINK_NONE;
            app->magic = APP_MAGIC;
        }
    }
    return err;
}

imcbf_error_t imcbf_app_init_prearm_failure(imcbf_app_t *app, const imcbf_app_config_t *cfg, const imcbf_app_io_t *io,
                                            const char *field, imcbf_error_t reason)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if ((app != NULL) && (cfg != NULL)) {
        (void)memset(app, 0, sizeof(*app));
        if (app_channels_problem(cfg) == NULL) {
            imcbf_app_default_config(&app->cfg, cfg->rx_protocol);
            app->cfg.ch_roll = cfg->ch_roll;
            app->cfg.ch_pitch = cfg->ch_pitch;
            app->cfg.ch_throttle = cfg->ch_throttle;
            app->cfg.ch_yaw = cfg->ch_yaw;
            app->cfg.ch_arm = cfg->ch_arm;
            app->cfg.ch_filter = cfg->ch_filter;
            app->cfg.switch_threshold = cfg->switch_threshold;
        } else {
            imcbf_app_default_config(&app->cfg, IMCBF_APP_RX_SBUS);
        }
        if (io != NULL) {
            app->io = *io;
        }
        app->prearm_failure = 1U;
        app->error_field = (field != NULL) ? field : "configuration";
        app->error_reason = reason;
        imcbf_sbus_decoder_init(&app->sbus);
        imcbf_crsf_decoder_init(&app->crsf);
        imcbf_vn_decoder_init(&app->vn);
        app->magic = APP_MAGIC;
        err = IMCBF_OK;
    }
    return err;
}

imcbf_error_t imcbf_app_set_sensor_ready(imcbf_app_t *app, uint32_t ready)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if (app != NULL) {
        err = IMCBF_ERR_NOT_INITIALISED;
    }
    if ((app_ready(app) != 0U) && (ready > 1U)) {
        err = IMCBF_ERR_ARGUMENT_OUT_OF_RANGE;
    } else if (app_ready(app) != 0U) {
        app->sensor_ready = ready;
        err = IMCBF_OK;
    } else {
        /* not initialised: err says which */
    }
    return err;
}

imcbf_error_t imcbf_app_rx_bytes(imcbf_app_t *app, const uint8_t *bytes, uint32_t len, uint32_t now_us)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if ((app != NULL) && (bytes != NULL)) {
        err = IMCBF_ERR_NOT_INITIALISED;
    }
    if ((app_ready(app) != 0U) && (bytes != NULL)) {
        uint32_t i;
        const app_protocol_t *pr = app_protocol(&app->cfg);
        if ((app->rx_bytes_seen != 0U) && ((now_us - app->rx_byte_time_us) > APP_IDLE_GAP_US)) {
            pr->idle(app);
        }
        app->rx_bytes_seen = 1U;
        app->rx_byte_time_us = now_us;
        for (i = 0U; i < len; i++) {
            imcbf_rc_frame_t f;
            const uint32_t ready = pr->push(app, bytes[i], now_us, &f);
            if ((ready != 0U) && (app->prearm_failure != 0U)) {
                /* pre-arm failure: the frame passes at once with the arm channel disarmed */
                f.channels[app->cfg.ch_arm] = (uint16_t)IMCBF_APP_DISARMED_VALUE;
                app->count.rx_frames++;
                send_frame(app, &f);
                radio_slot(app, now_us);
            } else if (ready != 0U) {
                app->rx_have = 1U;
                app->rx_time_us = now_us;
                app->count.rx_frames++;
                if (rx_flagged(&f) != 0U) {
                    app->count.rx_flagged++;
                }
                if (rx_flagged(&f) == 0U) {
                    app->rx = f;
                    app->rx_clean = f;
                    app->rx_clean_have = 1U;
                    app->armed = (f.channels[app->cfg.ch_arm] >= app->cfg.switch_threshold) ? 1U : 0U;
                    app->filter_on = (f.channels[app->cfg.ch_filter] >= app->cfg.switch_threshold) ? 1U : 0U;
                } else if ((f.failsafe == 0U) && (app->rx_clean_have != 0U)) {
                    /* frame lost only: the receiver repeats the last valid data */
                    app->rx = app->rx_clean;
                    app->rx.frame_lost = 1U;
                } else {
                    app->rx = f;
                }
                radio_slot(app, now_us);
            } else {
                /* no frame completed by this byte */
            }
        }
        err = IMCBF_OK;
    }
    return err;
}

imcbf_error_t imcbf_app_rx_error(imcbf_app_t *app, uint32_t now_us)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if (app != NULL) {
        err = IMCBF_ERR_NOT_INITIALISED;
    }
    if (app_ready(app) != 0U) {
        app->count.rx_errors++;
        app_protocol(&app->cfg)->byte_error(app);
        app->rx_bytes_seen = 1U;
        app->rx_byte_time_us = now_us;
        err = IMCBF_OK;
    }
    return err;
}

imcbf_error_t imcbf_app_nav_bytes(imcbf_app_t *app, const uint8_t *bytes, uint32_t len, uint32_t now_us)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if ((app != NULL) && (bytes != NULL)) {
        err = IMCBF_ERR_NOT_INITIALISED;
    }
    if ((app_ready(app) != 0U) && (bytes != NULL) && (app->prearm_failure != 0U)) {
        err = IMCBF_OK; /* pre-arm failure: no filter, navigation ignored */
    } else if ((app_ready(app) != 0U) && (bytes != NULL)) {
        uint32_t i;
        for (i = 0U; i < len; i++) {
            imcbf_vn_common_t pkt;
            uint32_t ready = 0U;
            (void)imcbf_vn_push(&app->vn, bytes[i], &pkt, &ready);
            if (ready != 0U) {
                imcbf_quad_state_t x;
                if (imcbf_app_nav_to_state(&app->cfg, &pkt, &x) == IMCBF_OK) {
                    app->nav_have = 1U;
                    app->nav_time_us = now_us;
                    app->nav_mode = (uint32_t)pkt.ins_status & 0x3U;
                    app->count.nav_packets++;
                    nav_recover(app, now_us);
                    app->wire_us = now_us;
                    run_step(app, now_us, &x);
                } else {
                    app->count.nav_rejected++;
                }
            }
        }
        err = IMCBF_OK;
    } else {
        /* NULL bytes or not initialised: err says which */
    }
    return err;
}

imcbf_error_t imcbf_app_poll(imcbf_app_t *app, uint32_t now_us)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if (app != NULL) {
        err = IMCBF_ERR_NOT_INITIALISED;
    }
    if ((app_ready(app) != 0U) && (app->prearm_failure != 0U)) {
        if ((app->error_reported == 0U) || ((now_us - app->error_time_us) >= IMCBF_APP_ERROR_PERIOD_US)) {
            app->error_reported = 1U;
            app->error_time_us = now_us;
            if (app->io.error != NULL) {
                app->io.error(app->io.ctx, app->error_field, app->error_reason);
            }
        }
        err = IMCBF_OK;
    } else if (app_ready(app) != 0U) {
        const uint32_t period_us = app->period_us;
        app->wire_us = now_us; /* catch-up steps send their frames now */
        if (nav_stale(app, now_us) != 0U) {
            if (app->stepped == 0U) {
                run_step(app, now_us, NULL);
            } else {
                uint32_t n;
                for (n = 0U; (n < IMCBF_APP_MAX_CATCHUP) && ((now_us - app->step_time_us) >= period_us); n++) {
                    run_step(app, app->step_time_us + period_us, NULL);
                }
                if ((now_us - app->step_time_us) >= period_us) {
                    /* too far behind (the wrapper stalled): restart the grid now */
                    app->step_time_us = now_us;
                }
            }
        }
        err = IMCBF_OK;
    } else {
        /* not initialised: err says which */
    }
    return err;
}

void imcbf_app_counters(const imcbf_app_t *app, imcbf_app_counters_t *out)
{
    if (out != NULL) {
        if (app != NULL) {
            *out = app->count;
        } else {
            (void)memset(out, 0, sizeof(*out));
        }
    }
}

/** LED: n flashes (IMCBF_APP_LED_FLASH_US on, as long off) at the start of every
 *  IMCBF_APP_LED_CYCLE_US. */
static uint32_t led_flashes(uint32_t now_us, uint32_t n)
{
    const uint32_t t = now_us % IMCBF_APP_LED_CYCLE_US;
    const uint32_t k = t / (2U * IMCBF_APP_LED_FLASH_US);
    return ((k < n) && ((t % (2U * IMCBF_APP_LED_FLASH_US)) < IMCBF_APP_LED_FLASH_US)) ? 1U : 0U;
}

/** The flash count of a set of refusal reasons: the sensor first, then navigation, then the fence. */
static uint32_t led_code(uint32_t why)
{
    uint32_t n = 0U;
    if ((why & IMCBF_APP_REFUSE_SENSOR) != 0U) {
        n = 3U;
    } else if ((why & IMCBF_APP_REFUSE_NO_NAV) != 0U) {
        n = 1U;
    } else if ((why & IMCBF_APP_REFUSE_OUTSIDE_FENCE) != 0U) {
        n = 2U;
    } else {
        /* no reason */
    }
    return n;
}

uint32_t imcbf_app_led(const imcbf_app_t *app, uint32_t now_us)
{
    uint32_t on = 0U;
    if ((app_ready(app) != 0U) && (app->prearm_failure != 0U)) {
        on = (((now_us / IMCBF_APP_LED_FAST_US) % 2U) == 0U) ? 1U : 0U;
    } else if (app_ready(app) != 0U) {
        const uint32_t fresh = (nav_stale(app, now_us) == 0U) ? 1U : 0U;
        const uint32_t armed_on = ((app->arm_allowed != 0U) && (app->filter_on != 0U)) ? 1U : 0U;
        if ((armed_on != 0U) && (app->nav_lost != 0U)) {
            on = led_flashes(now_us, 4U);
        } else if (app->arm_refusal != 0U) {
            on = led_flashes(now_us, led_code(app->arm_refusal));
        } else if (app->arm_allowed != 0U) {
            on = 1U;
        } else if (arm_reasons(app, fresh) != 0U) {
            on = led_flashes(now_us, led_code(arm_reasons(app, fresh)));
        } else {
            /* ready to arm: slow blink */
            on = ((now_us % 1000000U) < 500000U) ? 1U : 0U;
        }
    } else {
        /* not initialised: off */
    }
    return on;
}

/* ------------------------------------------------------------------ what the pilot is told */

uint32_t imcbf_app_crsf_flight_mode(const char *text, uint8_t *out, uint32_t cap)
{
    uint32_t len = 0U;
    uint32_t n = 0U;
    uint32_t ok = ((text != NULL) && (out != NULL)) ? 1U : 0U;
    uint32_t end = 0U;
    uint32_t i;
    /* the text is read up to its NUL or one character past the longest */
    for (i = 0U; (ok != 0U) && (end == 0U) && (i <= IMCBF_APP_CRSF_FLIGHT_MODE_MAX); i++) {
        const uint8_t c = (uint8_t)text[i];
        if (c == 0U) {
            end = 1U;
        } else if ((c < 0x20U) || (c > 0x7EU)) {
            ok = 0U; /* the radio shows printable ASCII only */
        } else {
            n++;
        }
    }
    if ((ok != 0U) && (end != 0U) && (n >= 1U) && (cap >= (n + 5U))) {
        out[0] = (uint8_t)IMCBF_CRSF_ADDRESS_FLIGHT_CONTROLLER;
        out[1] = (uint8_t)(n + 3U); /* type, text, NUL and CRC */
        out[2] = (uint8_t)IMCBF_APP_CRSF_TYPE_FLIGHT_MODE;
        for (i = 0U; i < n; i++) {
            out[3U + i] = (uint8_t)text[i];
        }
        out[3U + n] = 0U;
        out[4U + n] = imcbf_crc8_dvb_s2(&out[2], n + 2U);
        len = n + 5U;
    }
    return len;
}

/** The text of a set of arming refusal reasons, the first in the LED's order: sensor, navigation, fence. */
static const char *refusal_text(uint32_t why, uint32_t standing)
{
    static const char *const refused[3] = {"NO ARM SENSOR", "NO ARM NAV", "NO ARM FENCE"};
    static const char *const waiting[3] = {"WAIT SENSOR", "WAIT NAV", "OUTSIDE"};
    const char *const *texts = (standing != 0U) ? refused : waiting;
    const char *text = texts[2];
    if ((why & IMCBF_APP_REFUSE_SENSOR) != 0U) {
        text = texts[0];
    } else if ((why & IMCBF_APP_REFUSE_NO_NAV) != 0U) {
        text = texts[1];
    } else {
        /* outside the fence */
    }
    return text;
}

/** The text of an armed drone whose arming passed its checks. */
static const char *armed_text(const imcbf_app_t *app, uint32_t fresh)
{
    const char *text = "GUARD";
    if (app->filter_on == 0U) {
        text = "NO FILTER";
    } else if (fresh == 0U) {
        text = "NAV STALE";
    } else if (app->ground != 0U) {
        text = "GROUND";
    } else if ((app->last_enforcing != 0U) && (app->last_status != (uint32_t)IMCBF_STATUS_PASSIVE)) {
        text = "FENCE";
    } else {
        /* the filter passes the pilot through */
    }
    return text;
}

const char *imcbf_app_radio_text(const imcbf_app_t *app, uint32_t now_us)
{
    const char *text = "NO APP";
    if ((app_ready(app) != 0U) && (app->prearm_failure != 0U)) {
        text = "CFG ERROR";
    } else if (app_ready(app) != 0U) {
        const uint32_t fresh = (nav_stale(app, now_us) == 0U) ? 1U : 0U;
        const uint32_t rx_fs = ((rx_lost(app, now_us) != 0U) || ((app->rx_have != 0U) && (app->rx.failsafe != 0U))) ? 1U : 0U;
        const uint32_t why = arm_reasons(app, fresh);
        if ((app->arm_allowed != 0U) && (app->filter_on != 0U) && (app->nav_lost != 0U)) {
            text = "NAV LOST";
        } else if (rx_fs != 0U) {
            text = "RX FAILSAFE";
        } else if (app->arm_refusal != 0U) {
            text = refusal_text(app->arm_refusal, 1U);
        } else if (app->arm_allowed != 0U) {
            text = armed_text(app, fresh);
        } else if (why != 0U) {
            text = refusal_text(why, 0U);
        } else {
            text = "READY";
        }
    } else {
        /* not initialised */
    }
    return text;
}
