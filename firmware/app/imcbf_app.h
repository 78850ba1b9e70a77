/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file imcbf_app.h
 * @brief Portable application core of the imcbf firmware (no hardware access): receiver
 *        input (SBUS or CRSF), VectorNav navigation input, arming and filter switches, the
 *        Betaflight rate curve and its inverse, the filter step triggered by navigation
 *        packets, the failsafe table, output frames to the flight controller and telemetry.
 *
 * The wrappers (firmware/teensy41, firmware/qemu-m7, the host replay) own every buffer, feed
 * received bytes with a time stamp in microseconds, call imcbf_app_poll() often (at least every
 * millisecond) and send what the output callbacks give them.
 *
 * Frames and units:
 * - World frame W of the filter: North-West-Up (z up), origin at imcbf_app_config_t::origin_lla,
 *   flat-earth tangent plane (radius IMCBF_APP_EARTH_RADIUS_M); the fence is given in W, m.
 * - Body frame B of the filter: forward-left-up. VectorNav reports body-to-NED attitude and
 *   rates in its forward-right-down frame; both are turned by 180 deg about the x axis:
 *   q_W = [qw, qx, -qy, -qz], w_B = [p, -q, -r], v_W = [vn, -ve, -vd].
 * - Sticks: an 11-bit channel value v; rates use x = (v - 992) / 800 in [-1, 1], throttle
 *   t = (v - 172) / 1639 in [0, 1] (the model's a_T is fitted to this SBUS scale).
 * - Betaflight "betaflight" rates without expo, per axis: rate = 200 R x / (1 - s |x|) deg/s,
 *   inverse x = rate / (200 R + s |rate|). Roll stick right = +w_x, pitch stick up (nose down)
 *   = +w_y (B is forward-left-up), yaw stick right (nose right) = -w_z.
 *
 * Latency compensation: each navigation packet's state is predicted over its age (nav_delay_s)
 * with the inputs the flight controller received, decoded from the frames the app sent at the
 * times they went out (the app's own history, imcbf_latency.h), then filtered by
 * imcbf_filter_step. A frame that carries the app's navigation-loss failsafe flags, or an output
 * that stops (CRSF), leaves the flight controller's own failsafe in charge: the history is cleared
 * and packets are refused (the certified plan is followed) until it covers the age again.
 *
 * Telemetry toward the radio: with CRSF, a flight mode frame (imcbf_app_crsf_flight_mode, text of
 * imcbf_app_radio_text) through imcbf_app_io_t::radio right after a receiver RC frame, at most
 * every IMCBF_APP_RADIO_PERIOD_US; SBUS has no such direction.
 *
 * Failsafe table (each row is a test in firmware/app/test/test_app.c):
 * | condition | pilot input to the filter | arm / filter switch | output channels | output flags |
 * |---|---|---|---|---|
 * | valid frame, no flag | sticks | from the frame | filtered if armed and on, else the frame unchanged | the frame's |
 * | SBUS frame with only the frame-lost flag (one radio packet missed) | the sticks of the last frame without flags (a repeat of the last valid data, as Betaflight treats it) | latched | as above, from the last frame without flags | frame lost set |
 * | frame with the failsafe flag (or frame-lost before any frame without flags) | neutral: throttle 0, zero rates | latched from the last frame without flags | as above | the frame's, unchanged |
 * | a receiver byte with a parity, framing or noise error (imcbf_app_rx_error) | - | - | the frame in progress is dropped (SBUS: every byte up to the next idle gap; SBUS has no checksum, parity is its only check) | - |
 * | no valid frame for rx_timeout_us (after a first one), SBUS | neutral | latched | as above, from the last frame | the last frame's, with frame lost and failsafe set |
 * | no valid frame for rx_timeout_us (after a first one), CRSF | neutral | latched | nothing is sent: a CRSF RC frame has no failsafe flag, so the output stops (as ExpressLRS does) and the flight controller's own receiver-loss failsafe fires | - |
 * | CRSF link statistics frame (type 0x14, CRC and length checked) while RC frames arrive | - | - | forwarded at once, byte for byte, so that the flight controller sees RSSI and link quality | - |
 * | CRSF link statistics frame after rx_timeout_us without a valid RC frame, or before the first one | - | - | not forwarded (counted): the flight controller's own receiver-loss failsafe fires | - |
 * | CRSF link statistics frame with a bad CRC or length, or cut short | - | - | dropped, counted by the decoder (crc_errors, length_errors) | - |
 * | no valid frame since start | (no output) | disarmed | nothing is sent | - |
 * | no valid navigation packet since start | as above | as above | the frame unchanged (no state, no plan: the filter cannot act); an arm switch turned on is refused (row below) | as above |
 * | navigation stale for more than nav_stale_us (and at most nav_loss_us) | as above | as above | the app steps the filter itself every control period with no state: the library follows its last certified plan (status REJECTED_HOLD or REJECTED_TRACK) | as above |
 * | navigation stale for more than nav_loss_us while armed and on: navigation lost (flag NAV_LOST) | sticks | as above | nav_loss_action PILOT: the frame unchanged (the pilot flies); FC_FAILSAFE, SBUS: the frame with failsafe and frame lost set; FC_FAILSAFE, CRSF: nothing is sent (the flight controller's receiver-loss failsafe fires) | as described |
 * | navigation back after a loss | sticks | as above | the loss action goes on until valid packets have arrived for nav_recover_us without a stale step; then the filter starts afresh (no plan kept from before the loss) and enforces again | the frame's |
 * | arm switch turned on with no fresh navigation in INS tracking mode, with the drone outside the fence by more than ground_allowance_m, or before imcbf_app_set_sensor_ready (flag ARM_REFUSED, reasons in telemetry arm_refusal) | as above | the arm channel is sent as IMCBF_APP_DISARMED_VALUE until the pilot's arm switch is seen off (a refusal is never lifted by itself: the flight controller must not see an arm edge the pilot did not make) | the frame unchanged otherwise | the frame's |
 * | drone on the ground: below the fence by at most ground_allowance_m straight down (h(p) < 0 <= h(p + ground_allowance_m e_z)), flag GROUND | sticks | as above | the frame unchanged: the band between the ground and the fence floor is the pilot's for take-off and landing, the filter acts from the floor up (it never lifts a drone that sits on the ground) | the frame's |
 * | navigation packet with a bad CRC, missing fields or an INS mode not accepted | - | - | packet dropped, counted; it does not refresh the navigation time | - |
 * | corrupted receiver bytes | - | - | the decoder resynchronises; frames with a bad CRC or framing are dropped | - |
 */
#ifndef IMCBF_APP_H
#define IMCBF_APP_H

#include "imcbf/imcbf_filter.h"
#include "imcbf/imcbf_latency.h"
#include "imcbf/imcbf_protocol.h"

#ifdef __cplusplus
extern "C" {
#endif

/** @brief Earth radius of the flat-earth conversion from latitude/longitude, m (WGS-84 a). */
#define IMCBF_APP_EARTH_RADIUS_M (6378137.0)
/** @brief Largest output frame, bytes (CRSF RC channels; SBUS is 25). */
#define IMCBF_APP_MAX_FRAME (26U)
/** @brief Default navigation-stale timeout, us: two 2.5 ms periods of the VN-200 at 400 Hz and a
 *         margin (one late packet is not a stale step; at least two control periods, checked at init). */
#define IMCBF_APP_NAV_STALE_DEFAULT_US (6000U)
/** @brief Default navigation-loss time, us (0.5 s; at most the certified plan's horizon, checked at init). */
#define IMCBF_APP_NAV_LOSS_DEFAULT_US (500000U)
/** @brief Default time of valid navigation before the filter acts again after a loss, us. */
#define IMCBF_APP_NAV_RECOVER_DEFAULT_US (200000U)
/** @brief Default ground allowance, m: the default fence floor (0.5 m above the origin, the
 *         ground) and 0.1 m of navigation error. */
#define IMCBF_APP_GROUND_ALLOWANCE_DEFAULT_M IMCBF_REAL(0.6)
/** @brief Value of an origin coordinate that is not set (imcbf_app_default_config): the
 *         configuration is then invalid, so that an image cannot run about a built-in site. */
#define IMCBF_APP_ORIGIN_UNSET (1.0e6)
/** @brief Arm channel value sent to the flight controller in the pre-arm failure state (the
 *         lowest stick value, below any switch threshold). */
#define IMCBF_APP_DISARMED_VALUE (172U)
/** @brief Period of the configuration error report in the pre-arm failure state, us. */
#define IMCBF_APP_ERROR_PERIOD_US (1000000U)
/** @brief Least time between the starts of two SBUS output frames, us: a frame takes 3 ms on the
 *         wire (25 bytes of 12 bits at 100000 baud) and Betaflight's SBUS parser starts a new
 *         frame only 3 ms after the last start; 1 ms more leaves an idle gap. */
#define IMCBF_APP_SBUS_SPACING_US (4000U)
/** @brief Steps the app runs at most in one imcbf_app_poll() while navigation is stale. */
#define IMCBF_APP_MAX_CATCHUP (8U)
/** @brief Number of receiver protocols (imcbf_app_rx_protocol_t values 0..IMCBF_APP_RX_PROTOCOLS - 1). */
#define IMCBF_APP_RX_PROTOCOLS (2U)
/** @brief CRSF frame type of a flight mode text (telemetry toward the radio, shown as the flight
 *         mode on its screen, as for Betaflight's "ACRO" or "!FS!"). */
#define IMCBF_APP_CRSF_TYPE_FLIGHT_MODE (0x21U)
/** @brief Longest flight mode text, characters, without the terminating NUL the frame carries. */
#define IMCBF_APP_CRSF_FLIGHT_MODE_MAX (15U)
/** @brief Largest CRSF flight mode frame, bytes: address, length, type, the text with its NUL, CRC. */
#define IMCBF_APP_CRSF_FLIGHT_MODE_FRAME_MAX (IMCBF_APP_CRSF_FLIGHT_MODE_MAX + 5U)
/** @brief Least time between two telemetry frames toward the radio, us (10 Hz: the radio link's
 *         telemetry share is a few hundred bytes a second, and the text changes slowly). */
#define IMCBF_APP_RADIO_PERIOD_US (100000U)

/** @brief Receiver protocol; the output to the flight controller uses the same one. */
typedef enum {
    IMCBF_APP_RX_SBUS = 0, /**< SBUS 100000 baud 8E2 inverted, in and out. */
    IMCBF_APP_RX_CRSF = 1  /**< CRSF 420000 baud 8N1, RC channels frames in and out, link statistics forwarded. */
} imcbf_app_rx_protocol_t;

/** @brief What the app does when navigation is lost (stale for more than nav_loss_us) while armed
 *         with the filter on. */
typedef enum {
    IMCBF_APP_NAV_LOSS_FC_FAILSAFE = 0, /**< The flight controller's own failsafe: SBUS frames carry the
                                             failsafe and frame-lost flags; CRSF output stops. */
    IMCBF_APP_NAV_LOSS_PILOT = 1        /**< Control back to the pilot: the frames pass unchanged. */
} imcbf_app_nav_loss_action_t;

/** @brief Betaflight rates of one axis (the "betaflight" rates type, expo 0). */
typedef struct {
    imcbf_real_t rc_rate;    /**< R, 1 (Betaflight shows 100 R), in [0.01, 2.55]. Default 1.0. */
    imcbf_real_t super_rate; /**< s, 1 (Betaflight shows 100 s), in [0, 0.95]. Default 0.7 (the paper's code). */
} imcbf_app_axis_rates_t;

/** @brief Application configuration (immutable after init). */
typedef struct {
    imcbf_app_rx_protocol_t rx_protocol; /**< Receiver and output protocol. Default SBUS. */
    uint8_t ch_roll;       /**< Channel index (0-based) of roll. Default 0 (AETR). */
    uint8_t ch_pitch;      /**< Channel index of pitch. Default 1. */
    uint8_t ch_throttle;   /**< Channel index of throttle. Default 2. */
    uint8_t ch_yaw;        /**< Channel index of yaw. Default 3. */
    uint8_t ch_arm;        /**< Channel index of the arm switch. Default 4 (AUX1). */
    uint8_t ch_filter;     /**< Channel index of the filter on/off switch. Default 5 (AUX2). */
    uint16_t switch_threshold; /**< A switch is on when its value is >= this (11-bit). Default 1400 (about 1755 us). */
    imcbf_app_axis_rates_t rates[3]; /**< Roll, pitch, yaw rates. */
    uint32_t rx_timeout_us;  /**< No valid receiver frame for longer: receiver lost, us. Default 100000. */
    uint32_t nav_stale_us;   /**< No valid navigation packet for longer: navigation stale, us; at least two
                                  control periods. Default IMCBF_APP_NAV_STALE_DEFAULT_US (6000). */
    uint32_t nav_loss_us;    /**< Navigation stale for longer: navigation lost, the loss action starts, us;
                                  longer than nav_stale_us, at most the certified plan's horizon (the
                                  filter settings' T). Default IMCBF_APP_NAV_LOSS_DEFAULT_US (500000). */
    imcbf_app_nav_loss_action_t nav_loss_action; /**< Action on navigation loss. Default FC_FAILSAFE. */
    uint32_t nav_recover_us; /**< After a loss, valid navigation for this long before the filter acts
                                  again, us, in [0, 10 s]. Default IMCBF_APP_NAV_RECOVER_DEFAULT_US (200000). */
    imcbf_real_t ground_allowance_m; /**< How far straight below the fence (the floor) the drone may be
                                  and still count as on the ground, m, in [0, 10]: arming is allowed
                                  there and the frames pass unchanged. Set it to the height of the
                                  fence floor above the ground plus the navigation error. Default
                                  IMCBF_APP_GROUND_ALLOWANCE_DEFAULT_M (0.6). */
    imcbf_real_t nav_delay_s; /**< Age of a navigation packet on arrival (the airframe's nominal latency,
                                   imcbf_airframe_config): the filter predicts each state forward by it
                                   with the inputs it sent (imcbf_filter_step_timed), s,
                                   in [0, IMCBF_LATENCY_MAX_DELAY_S]. Default 0 (no compensation). */
    uint32_t output_decimation; /**< One output frame every this many filter steps, 1..16.
                                     Default 2 for SBUS (a frame takes 3 ms on the wire), 1 for CRSF.
                                     SBUS frames keep IMCBF_APP_SBUS_SPACING_US between their starts
                                     in any case (a frame due earlier goes with the next step). */
    uint32_t step_budget_ticks; /**< Longest filter step in the wrapper's counter units (imcbf_app_io_t::counter:
                                     Teensy CPU cycles, QEMU instructions); a longer step sets the
                                     telemetry flag DEADLINE_MISS and counts in deadline_misses; 0 = no
                                     check. Default 0 (the wrapper knows its counter). */
    uint8_t ins_mode_mask;   /**< Bit m set: VectorNav INS mode m (status bits 0..1) accepted.
                                  Default 0x04: mode 2 (tracking) only. */
    double origin_lla[3];    /**< Origin of W: latitude deg in [-89, 89], longitude deg in [-180, 180], altitude m
                                  above the WGS-84 ellipsoid (what the VN-200 reports in its LLA position; not
                                  above sea level), in [-1000, 10000]. Default IMCBF_APP_ORIGIN_UNSET: not set,
                                  the configuration is invalid until the site is given. */
} imcbf_app_config_t;

/** @brief Telemetry flag: armed (switch or latched). */
#define IMCBF_APP_FLAG_ARMED (1U)
/** @brief Telemetry flag: filter switch on (or latched). */
#define IMCBF_APP_FLAG_FILTER_ON (2U)
/** @brief Telemetry flag: the output channels come from the filter. */
#define IMCBF_APP_FLAG_ENFORCING (4U)
/** @brief Telemetry flag: the last receiver frame had the failsafe flag. */
#define IMCBF_APP_FLAG_RX_FAILSAFE (8U)
/** @brief Telemetry flag: no valid receiver frame for rx_timeout_us. */
#define IMCBF_APP_FLAG_RX_LOST (16U)
/** @brief Telemetry flag: step run without navigation (stale or never received). */
#define IMCBF_APP_FLAG_NAV_STALE (32U)
/** @brief Telemetry flag: the last receiver frame had only the frame-lost flag (SBUS); the sticks
 *         of the last frame without flags are used. */
#define IMCBF_APP_FLAG_RX_FRAME_LOST (64U)
/** @brief Telemetry flag: arming refused (the arm channel is sent low until the switch is off). */
#define IMCBF_APP_FLAG_ARM_REFUSED (128U)
/** @brief Telemetry flag: navigation lost (stale for more than nav_loss_us; until recovered). */
#define IMCBF_APP_FLAG_NAV_LOST (256U)
/** @brief Telemetry flag: the drone is on the ground (below the fence within ground_allowance_m). */
#define IMCBF_APP_FLAG_GROUND (512U)
/** @brief Telemetry flag: the step took longer than step_budget_ticks. */
#define IMCBF_APP_FLAG_DEADLINE_MISS (1024U)
/** @brief Telemetry link_lq when no CRSF link statistics frame has arrived. */
#define IMCBF_APP_LINK_NONE (255U)

/** @brief Arming refusal reason: no fresh navigation in INS tracking mode (or navigation lost). */
#define IMCBF_APP_REFUSE_NO_NAV (1U)
/** @brief Arming refusal reason: outside the fence by more than the ground allowance. */
#define IMCBF_APP_REFUSE_OUTSIDE_FENCE (2U)
/** @brief Arming refusal reason: the sensor setup is not confirmed (imcbf_app_set_sensor_ready). */
#define IMCBF_APP_REFUSE_SENSOR (4U)

/** @brief Telemetry of one filter step. */
typedef struct {
    uint32_t time_us;       /**< Time of the step, us (the wrapper's clock). */
    uint32_t step;          /**< Step counter since init. */
    imcbf_real_t h_implicit; /**< h_I of the step, units of h (m in the distance form). */
    imcbf_real_t lambda;    /**< Blending factor lambda, 1. */
    uint32_t status;        /**< imcbf_status_t of the step. */
    uint32_t error;         /**< imcbf_error_t returned by imcbf_filter_step. */
    uint32_t flags;         /**< IMCBF_APP_FLAG_* bits. */
    uint32_t step_ticks;    /**< Duration of imcbf_filter_step in the wrapper's counter units
                                 (Teensy: CPU cycles; QEMU: instructions; 0 without a counter). */
    imcbf_quad_input_t applied; /**< The filter's output of the step (throttle 1, rates rad/s in B); the
                                     frame sent carries it only while enforcing (imcbf_app.h, latency
                                     compensation). */
    uint32_t arm_refusal;   /**< IMCBF_APP_REFUSE_* bits of the standing arming refusal, 0 if none. */
    uint32_t link_lq;       /**< Uplink link quality of the last CRSF link statistics frame, %;
                                 IMCBF_APP_LINK_NONE before the first one (and with SBUS). */
    uint32_t link_rssi;     /**< Its uplink RSSI of the active antenna, -dBm (a value 70 is -70 dBm); 0 before the first. */
} imcbf_app_telemetry_t;

/** @brief Counters of everything the app received and dropped. */
typedef struct {
    uint32_t rx_frames;     /**< Valid receiver frames. */
    uint32_t rx_flagged;    /**< Of which with the failsafe or frame-lost flag. */
    uint32_t rx_errors;     /**< Receiver bytes with a parity, framing or noise error (imcbf_app_rx_error). */
    uint32_t nav_packets;   /**< Valid navigation packets accepted. */
    uint32_t nav_rejected;  /**< Decoded packets rejected (missing fields, INS mode). */
    uint32_t stale_steps;   /**< Steps run without navigation. */
    uint32_t frames_out;    /**< Output RC frames sent. */
    uint32_t link_out;      /**< CRSF link statistics frames forwarded. */
    uint32_t link_held;     /**< CRSF link statistics frames not forwarded (receiver lost, or no RC frame yet). */
    uint32_t arm_refusals;  /**< Arming attempts refused. */
    uint32_t nav_losses;    /**< Navigation losses (stale for more than nav_loss_us). */
    uint32_t deadline_misses; /**< Steps longer than step_budget_ticks. */
    uint32_t radio_out;     /**< Telemetry frames sent toward the radio (imcbf_app_io_t::radio). */
    uint32_t history_resets; /**< Times the latency compensation's history of the inputs the flight
                                  controller received was cleared (its own failsafe decided them). */
} imcbf_app_counters_t;

/**
 * @brief Output of a frame to the flight controller.
 * @param ctx the wrapper's context (imcbf_app_io_t::ctx).
 * @param bytes the frame, valid during the call: an encoded RC frame (SBUS 25 or CRSF 26 bytes)
 *        or a CRSF link statistics frame as received (IMCBF_CRSF_LINK_STATISTICS_FRAME_LEN bytes).
 * @param len number of bytes.
 */
typedef void (*imcbf_app_frame_fn)(void *ctx, const uint8_t *bytes, uint32_t len);
/**
 * @brief Telemetry of a step.
 * @param ctx the wrapper's context.
 * @param tel telemetry, valid during the call.
 */
typedef void (*imcbf_app_telemetry_fn)(void *ctx, const imcbf_app_telemetry_t *tel);
/**
 * @brief Free-running 32-bit counter of the wrapper (cycles or instructions); differences are
 *        taken modulo 2^32.
 * @return the counter.
 */
typedef uint32_t (*imcbf_app_counter_fn)(void);

/**
 * @brief Configuration error report of the pre-arm failure state (imcbf_app_init_prearm_failure),
 *        once every IMCBF_APP_ERROR_PERIOD_US.
 * @param ctx the wrapper's context.
 * @param field the configuration field found invalid (a string constant, e.g. "origin_lla[0]").
 * @param reason the error of the validation (imcbf_error_message gives its text).
 */
typedef void (*imcbf_app_error_fn)(void *ctx, const char *field, imcbf_error_t reason);

/** @brief The wrapper's callbacks (any may be NULL). */
typedef struct {
    imcbf_app_frame_fn frame;         /**< Frame to the flight controller. */
    imcbf_app_telemetry_fn telemetry; /**< Telemetry after every step. */
    imcbf_app_counter_fn counter;     /**< Step timing counter. */
    void *ctx;                        /**< Passed to frame, telemetry and error. */
    imcbf_app_error_fn error;         /**< Configuration error report (pre-arm failure state). */
    imcbf_app_frame_fn radio;         /**< Telemetry frame toward the receiver, for the radio's screen
                                           (CRSF flight mode frames, imcbf_app_radio_text; SBUS has no
                                           such direction and never calls it). */
} imcbf_app_io_t;

/** @brief Application state (caller-allocated; members private). */
typedef struct {
    imcbf_app_config_t cfg;       /**< Private: validated configuration. */
    imcbf_app_io_t io;            /**< Private: callbacks. */
    imcbf_filter_t filter;        /**< Private: the safety filter. */
    imcbf_sbus_decoder_t sbus;    /**< Private. */
    imcbf_crsf_decoder_t crsf;    /**< Private. */
    imcbf_vn_decoder_t vn;        /**< Private. */
    imcbf_rc_frame_t rx;          /**< Private: last receiver frame in use (a frame-lost frame is the last frame without flags, marked frame lost). */
    imcbf_rc_frame_t rx_clean;    /**< Private: last receiver frame without flags. */
    uint32_t rx_clean_have;       /**< Private: 1 after the first frame without flags. */
    uint32_t rx_discard;          /**< Private: 1 from a receiver byte error to the next idle gap (SBUS). */
    imcbf_app_counters_t count;   /**< Counters (read with imcbf_app_counters). */
    uint32_t rx_have;             /**< Private: 1 after the first valid receiver frame. */
    uint32_t rx_time_us;          /**< Private: time of the last valid receiver frame. */
    uint32_t rx_byte_time_us;     /**< Private: time of the last receiver byte (idle detection). */
    uint32_t rx_bytes_seen;       /**< Private: 1 after the first receiver byte. */
    uint32_t armed;               /**< Private: latched arm switch. */
    uint32_t filter_on;           /**< Private: latched filter switch. */
    uint32_t nav_have;            /**< Private: 1 after the first valid navigation packet. */
    uint32_t nav_time_us;         /**< Private: time of the last valid navigation packet. */
    uint32_t step_time_us;        /**< Private: time of the last step. */
    uint32_t stepped;             /**< Private: 1 after the first step. */
    uint32_t steps;               /**< Private: steps run. */
    uint32_t period_us;           /**< Private: control period of the filter, us. */
    uint32_t prearm_failure;      /**< Private: 1 in the pre-arm failure state. */
    const char *error_field;      /**< Private: the invalid field reported in that state. */
    imcbf_error_t error_reason;   /**< Private: its validation error. */
    uint32_t error_time_us;       /**< Private: time of the last report. */
    uint32_t error_reported;      /**< Private: 1 after the first report. */
    imcbf_fence_t fence;          /**< Private: the filter's fence (arming and ground checks). */
    uint32_t sensor_ready;        /**< Private: 1 after imcbf_app_set_sensor_ready(app, 1). */
    uint32_t nav_mode;            /**< Private: INS mode of the last accepted packet. */
    uint32_t arm_allowed;         /**< Private: 1 while the pilot's arming passed the checks. */
    uint32_t arm_refusal;         /**< Private: IMCBF_APP_REFUSE_* bits while arming is refused. */
    uint32_t ground;              /**< Private: 1 while the last navigation state is on the ground. */
    uint32_t outside;             /**< Private: 1 while it is outside the fence and not on the ground. */
    uint32_t nav_lost;            /**< Private: 1 from a navigation loss to its recovery. */
    uint32_t nav_recovering;      /**< Private: 1 while navigation is back after a loss. */
    uint32_t nav_recover_time_us; /**< Private: time of the first packet back. */
    uint32_t link_lq;             /**< Private: last uplink LQ, %, or IMCBF_APP_LINK_NONE. */
    uint32_t link_rssi;           /**< Private: last uplink RSSI of the active antenna, -dBm. */
    uint32_t wire_us;             /**< Private: time of the call running the step (frames go out then). */
    uint32_t frame_wire_us;       /**< Private: when the last output frame went out. */
    uint32_t frame_sent;          /**< Private: 1 after the first output frame. */
    uint32_t frame_due;           /**< Private: 1 while an output frame waits for its spacing. */
    imcbf_latency_t sent;         /**< Private: the inputs the flight controller received (decoded from the
                                       frames sent) with the times they went out: the history of the
                                       latency compensation. */
    imcbf_quad_model_t model;     /**< Private: the filter's model, for the compensation. */
    imcbf_quad_input_t sent_next; /**< Private: the newest input sent, not yet in the history (a frame sent
                                       at the same time replaces it). */
    uint32_t sent_next_us;        /**< Private: its time, us. */
    uint32_t sent_next_have;      /**< Private: 1 while sent_next waits. */
    uint32_t last_status;         /**< Private: imcbf_status_t of the last step. */
    uint32_t last_enforcing;      /**< Private: 1 when the last step's output came from the filter. */
    uint32_t last_rx_failsafe;    /**< Private: 1 when the last step had the receiver lost or flagged failsafe. */
    uint32_t radio_time_us;       /**< Private: when the last telemetry frame toward the radio went out. */
    uint32_t radio_have;          /**< Private: 1 after the first. */
    uint32_t magic;               /**< Private: set by init. */
} imcbf_app_t;

/**
 * @brief Fill a configuration with the documented defaults for a receiver protocol.
 * @param[out] cfg written in full; ignored if NULL.
 * @param[in] protocol receiver protocol (unknown values give SBUS).
 */
void imcbf_app_default_config(imcbf_app_config_t *cfg, imcbf_app_rx_protocol_t protocol);

/**
 * @brief Check a configuration: known protocol, channel indices below 16 and distinct for the
 *        four sticks, rates in range, timeouts in 1 ms..10 s, nav_loss_us longer than
 *        nav_stale_us, a known loss action, nav_recover_us and ground_allowance_m in range,
 *        decimation 1..16, the origin set and in range. The checks against the filter's
 *        settings (nav_stale_us at least two control periods, nav_loss_us at most the plan's
 *        horizon) are made by imcbf_app_check_config and imcbf_app_init.
 * @param[in] cfg configuration.
 * @return IMCBF_OK, IMCBF_ERR_NULL_POINTER or IMCBF_ERR_ARGUMENT_OUT_OF_RANGE.
 */
imcbf_error_t imcbf_app_validate_config(const imcbf_app_config_t *cfg);

/**
 * @brief The whole configuration of an image, checked in one place: the application
 *        configuration field by field, its timing against the filter's settings, then the filter's fence (imcbf_fence_validate), model
 *        (imcbf_quad_validate_model), settings (imcbf_validate_settings) and the rest
 *        (imcbf_validate_config), then nav_delay_s against the filter's declared latency
 *        (at most settings.latency_s + settings.latency_uncertainty_s: the filter rejects an
 *        older state).
 * @param[in] cfg application configuration.
 * @param[in] filter_cfg filter configuration.
 * @param[out] field the first invalid field ("origin_lla[0]", "fence", ...), NULL when valid;
 *             may be NULL.
 * @return IMCBF_OK, IMCBF_ERR_NULL_POINTER, IMCBF_ERR_ARGUMENT_OUT_OF_RANGE (application field)
 *         or the library's validation error.
 */
imcbf_error_t imcbf_app_check_config(const imcbf_app_config_t *cfg, const imcbf_config_t *filter_cfg, const char **field);

/**
 * @brief Start the pre-arm failure state after an invalid configuration (as ArduPilot's
 *        pre-arm checks): every receiver frame is forwarded at once with the arm channel set to
 *        IMCBF_APP_DISARMED_VALUE (the rest of the frame unchanged), no filter step runs,
 *        navigation bytes are ignored, and imcbf_app_poll() reports field and reason through
 *        io->error every IMCBF_APP_ERROR_PERIOD_US. The receiver protocol and channel map of cfg
 *        are used when they are valid, the defaults otherwise.
 * @param[out] app instance.
 * @param[in] cfg the (invalid) application configuration.
 * @param[in] io callbacks (copied); may be NULL.
 * @param[in] field the invalid field (from imcbf_app_check_config), kept; NULL gives "configuration".
 * @param[in] reason its validation error.
 * @return IMCBF_OK or IMCBF_ERR_NULL_POINTER.
 */
imcbf_error_t imcbf_app_init_prearm_failure(imcbf_app_t *app, const imcbf_app_config_t *cfg, const imcbf_app_io_t *io,
                                            const char *field, imcbf_error_t reason);

/**
 * @brief Initialise the app and its filter.
 * @param[out] app instance.
 * @param[in] cfg application configuration (copied).
 * @param[in] filter_cfg filter configuration (copied by imcbf_filter_init).
 * @param[in] plan_buffer caller-owned plan storage for the filter, kept.
 * @param[in] plan_buffer_len length in reals (see imcbf_filter_init).
 * @param[in] io callbacks (copied); may be NULL for none.
 * @return IMCBF_OK, IMCBF_ERR_NULL_POINTER, IMCBF_ERR_ARGUMENT_OUT_OF_RANGE (an invalid cfg, or
 *         cfg->nav_delay_s above the filter's declared latency bound) or an error of
 *         imcbf_filter_init.
 */
imcbf_error_t imcbf_app_init(imcbf_app_t *app, const imcbf_app_config_t *cfg, const imcbf_config_t *filter_cfg,
                             imcbf_real_t *plan_buffer, uint32_t plan_buffer_len, const imcbf_app_io_t *io);

/**
 * @brief Whether the sensor setup is confirmed (the wrapper's bring-up read back the sensor's
 *        configuration). Until it is, arming is refused (IMCBF_APP_REFUSE_SENSOR); 0 withdraws it.
 * @param[in,out] app initialised instance.
 * @param[in] ready 1 confirmed, 0 not.
 * @return IMCBF_OK, IMCBF_ERR_NULL_POINTER, IMCBF_ERR_NOT_INITIALISED or
 *         IMCBF_ERR_ARGUMENT_OUT_OF_RANGE (ready not 0 or 1; nothing changed).
 */
imcbf_error_t imcbf_app_set_sensor_ready(imcbf_app_t *app, uint32_t ready);

/**
 * @brief Feed bytes received from the receiver UART. A gap of more than 1 ms since the previous
 *        byte is an idle line (the partial SBUS frame is dropped). With CRSF, a link statistics
 *        frame is forwarded through io->frame as soon as it completes, unless the receiver is
 *        lost (no valid RC frame for rx_timeout_us, or none yet); in the pre-arm failure state
 *        it is always forwarded, as the RC frames are.
 * @param[in,out] app initialised instance.
 * @param[in] bytes received bytes.
 * @param[in] len number of bytes.
 * @param[in] now_us time of reception, us (wraps modulo 2^32).
 * @return IMCBF_OK, IMCBF_ERR_NULL_POINTER or IMCBF_ERR_NOT_INITIALISED.
 */
imcbf_error_t imcbf_app_rx_bytes(imcbf_app_t *app, const uint8_t *bytes, uint32_t len, uint32_t now_us);

/**
 * @brief Report a receiver byte received with a parity, framing or noise error (in stream order,
 *        after the bytes before it were fed with imcbf_app_rx_bytes; the byte itself is not fed).
 *        The frame in progress is dropped; with SBUS every byte up to the next idle gap too.
 * @param[in,out] app initialised instance.
 * @param[in] now_us time of reception, us.
 * @return IMCBF_OK, IMCBF_ERR_NULL_POINTER or IMCBF_ERR_NOT_INITIALISED.
 */
imcbf_error_t imcbf_app_rx_error(imcbf_app_t *app, uint32_t now_us);

/**
 * @brief Feed bytes from the navigation UART; every valid packet runs one filter step (the
 *        400 Hz step is triggered by the VN-200's output), which may emit a frame and telemetry.
 * @param[in,out] app initialised instance.
 * @param[in] bytes received bytes.
 * @param[in] len number of bytes.
 * @param[in] now_us time of reception, us.
 * @return IMCBF_OK, IMCBF_ERR_NULL_POINTER or IMCBF_ERR_NOT_INITIALISED.
 */
imcbf_error_t imcbf_app_nav_bytes(imcbf_app_t *app, const uint8_t *bytes, uint32_t len, uint32_t now_us);

/**
 * @brief Time-driven part of the failsafe table: receiver timeout, and while navigation is
 *        stale, one filter step per control period (at most IMCBF_APP_MAX_CATCHUP per call).
 * @param[in,out] app initialised instance.
 * @param[in] now_us current time, us.
 * @return IMCBF_OK, IMCBF_ERR_NULL_POINTER or IMCBF_ERR_NOT_INITIALISED.
 */
imcbf_error_t imcbf_app_poll(imcbf_app_t *app, uint32_t now_us);

/**
 * @brief Counters of the app.
 * @param[in] app instance.
 * @param[out] out copy of the counters (zeros if app is NULL).
 */
void imcbf_app_counters(const imcbf_app_t *app, imcbf_app_counters_t *out);

/**
 * @brief Pilot input from receiver channels: the stick scales and the forward rate curve.
 * @param[in] cfg validated configuration.
 * @param[in] frame receiver channels.
 * @param[out] u throttle 1 and desired body rates rad/s in B.
 * @return IMCBF_OK or IMCBF_ERR_NULL_POINTER.
 */
imcbf_error_t imcbf_app_channels_to_input(const imcbf_app_config_t *cfg, const imcbf_rc_frame_t *frame,
                                          imcbf_quad_input_t *u);

/**
 * @brief Stick channels for an input: the inverse rate curve and the stick scales, rounded to
 *        the nearest value; sticks saturate at full deflection. Other channels are untouched.
 * @param[in] cfg validated configuration.
 * @param[in] u input (non-finite entries give the centre stick, or throttle 0).
 * @param[in,out] frame the four stick channels are written.
 * @return IMCBF_OK or IMCBF_ERR_NULL_POINTER.
 */
imcbf_error_t imcbf_app_input_to_channels(const imcbf_app_config_t *cfg, const imcbf_quad_input_t *u,
                                          imcbf_rc_frame_t *frame);

/**
 * @brief Filter state from a VectorNav common-group packet (frames as documented above).
 * @param[in] cfg validated configuration.
 * @param[in] nav packet; needs quaternion, angular rate, position and velocity, and INS status
 *            if cfg->ins_mode_mask is not 0xF.
 * @param[out] x state in W and B.
 * @return IMCBF_OK, IMCBF_ERR_NULL_POINTER or IMCBF_ERR_ARGUMENT_OUT_OF_RANGE (field missing,
 *         INS mode not accepted; x untouched).
 */
imcbf_error_t imcbf_app_nav_to_state(const imcbf_app_config_t *cfg, const imcbf_vn_common_t *nav,
                                     imcbf_quad_state_t *x);

/**
 * @brief The inverse of imcbf_app_nav_to_state, for tests and simulated sensors: a VectorNav
 *        common-group packet (time, quaternion, angular rate, position, velocity, INS status)
 *        that describes a state.
 * @param[in] cfg validated configuration (origin).
 * @param[in] x state in W and B.
 * @param[in] time_ns sensor time, ns.
 * @param[in] ins_status INS status word (bits 0..1: mode).
 * @param[out] nav packet.
 * @return IMCBF_OK or IMCBF_ERR_NULL_POINTER.
 */
imcbf_error_t imcbf_app_state_to_nav(const imcbf_app_config_t *cfg, const imcbf_quad_state_t *x, uint64_t time_ns,
                                     uint16_t ins_status, imcbf_vn_common_t *nav);

/**
 * @brief Encode a CRSF flight mode frame (type 0x21) with a text, as Betaflight sends its flight
 *        mode toward the receiver: [0xC8][length][0x21][text][0][CRC-8/DVB-S2 over type, text and
 *        NUL], length = characters + 3. ExpressLRS relays it to the radio, which shows the text
 *        as the flight mode.
 * @param[in] text 1..IMCBF_APP_CRSF_FLIGHT_MODE_MAX printable ASCII characters (0x20..0x7E),
 *            NUL-terminated.
 * @param[out] out the frame.
 * @param[in] cap size of out, bytes (IMCBF_APP_CRSF_FLIGHT_MODE_FRAME_MAX is enough).
 * @return the frame's length, bytes; 0 (out untouched) for a NULL argument, an empty or longer
 *         text, a character outside 0x20..0x7E or cap too small.
 */
uint32_t imcbf_app_crsf_flight_mode(const char *text, uint8_t *out, uint32_t cap);

/**
 * @brief What the pilot is told on the radio's screen (the CRSF flight mode text the app sends
 *        after a receiver RC frame, every IMCBF_APP_RADIO_PERIOD_US), first match:
 *        - "CFG ERROR": pre-arm failure, the configuration is invalid (no filter runs);
 *        - "NAV LOST": navigation lost while armed with the filter on (the loss action runs);
 *        - "RX FAILSAFE": the receiver is lost or flags failsafe (a CRSF receiver then sends no RC
 *          frame, so this text reaches the radio only while frames still come);
 *        - "NO ARM SENSOR", "NO ARM NAV", "NO ARM FENCE": arming refused, the first reason in
 *          this order (the arm channel is held low);
 *        - armed (arming passed its checks): "NO FILTER", the filter switch is off; "NAV STALE",
 *          navigation stale (the certified plan is followed); "GROUND", on the ground below the
 *          fence floor (the frames pass unchanged); "FENCE", the filter changes the pilot's
 *          sticks (status other than PASSIVE); "GUARD", the filter passes the pilot through;
 *        - "WAIT SENSOR", "WAIT NAV", "OUTSIDE": disarmed, arming would be refused now;
 *        - "READY": disarmed, ready to arm.
 * @param[in] app instance.
 * @param[in] now_us current time, us.
 * @return a string constant; "NO APP" for NULL or an instance not initialised.
 */
const char *imcbf_app_radio_text(const imcbf_app_t *app, uint32_t now_us);

/** @brief Cycle of the LED patterns of imcbf_app_led, us. */
#define IMCBF_APP_LED_CYCLE_US (2000000U)
/** @brief Length of one LED flash (and of the pause after it), us. */
#define IMCBF_APP_LED_FLASH_US (150000U)
/** @brief Half period of the fast blink of the pre-arm failure state, us (10 Hz). */
#define IMCBF_APP_LED_FAST_US (50000U)

/**
 * @brief The status LED at now_us (the wrapper drives an LED with it every main-loop pass), so
 *        that the pilot sees why the drone will not arm without a telemetry reader:
 *        - fast blink (10 Hz): pre-arm failure, the configuration is invalid;
 *        - 3 flashes every 2 s: the sensor setup is not confirmed (bring-up running or failed);
 *        - 1 flash: no fresh navigation in INS tracking mode;
 *        - 2 flashes: outside the fence (and not on the ground below it);
 *        - 4 flashes: navigation lost while armed with the filter on (the loss action runs);
 *        - on: armed (arming passed its checks);
 *        - slow blink (1 Hz): disarmed and ready to arm.
 *        A standing arming refusal shows its reason; disarmed, the LED shows what would refuse
 *        arming now.
 * @param[in] app instance (NULL or not initialised: off).
 * @param[in] now_us current time, us.
 * @return 1 LED on, 0 off.
 */
uint32_t imcbf_app_led(const imcbf_app_t *app, uint32_t now_us);

/** @brief Number of VN-200 configuration commands (imcbf_app_vn_command 0..2, the writes). */
#define IMCBF_APP_VN_COMMANDS (3U)
/** @brief imcbf_app_vn_command index of the read of register 6 (asynchronous output). */
#define IMCBF_APP_VN_READ_ASYNC (3U)
/** @brief imcbf_app_vn_command index of the read of register 75 (binary output 1). */
#define IMCBF_APP_VN_READ_BINARY (4U)
/** @brief imcbf_app_vn_command index of the read of register 5 (serial port 1 baud). */
#define IMCBF_APP_VN_READ_BAUD (5U)
/** @brief Number of VN-200 commands, writes and reads (imcbf_app_vn_command). */
#define IMCBF_APP_VN_ALL_COMMANDS (6U)
/** @brief Buffer size that holds any VN-200 configuration command, bytes. */
#define IMCBF_APP_VN_COMMAND_MAX (40U)

/**
 * @brief ASCII command k of the VN-200 configuration the app needs, with its checksum and CR LF:
 *        0 "$VNWRG,06,0" (asynchronous ASCII output off, register 6); 1 "$VNWRG,75,1,2,01,10F1"
 *        (binary output 1, register 75: serial port 1, rate divisor 2 of the 800 Hz IMU rate =
 *        400 Hz, common group with TimeStartup, Quaternion, AngularRate, Position, Velocity and
 *        InsStatus); 2 "$VNWRG,05,<baud>" (serial port 1 baud, register 5). The checksum "*cs" is
 *        the XOR of the bytes between '$' and '*' in two upper-case hex digits; 3 "$VNRRG,06",
 *        4 "$VNRRG,75", 5 "$VNRRG,05" read the three registers back (the sensor replies with the
 *        write's text, "VNRRG" for "VNWRG"). Nothing is written to the sensor's non-volatile
 *        memory: the bring-up (imcbf_vn_setup.h) sends the commands at every boot.
 * @param[in] k command index, 0..IMCBF_APP_VN_ALL_COMMANDS - 1.
 * @param[in] baud baud rate of command 2 (1..99999999).
 * @param[out] buf the command (not NUL-terminated).
 * @param[in] cap size of buf (IMCBF_APP_VN_COMMAND_MAX is enough).
 * @return the command's length in bytes; 0 for k out of range, a bad baud, buf NULL or cap too small.
 */
uint32_t imcbf_app_vn_command(uint32_t k, uint32_t baud, char *buf, uint32_t cap);

#ifdef __cplusplus
}
#endif

#endif /* IMCBF_APP_H */
