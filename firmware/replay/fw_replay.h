/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file fw_replay.h
 * @brief Replay of a recorded receiver + navigation byte stream through the application core,
 *        shared by the host replay, the QEMU image and the stream generator (portable C, no
 *        libc I/O: the caller passes read and write callbacks).
 *
 * Stream format (all integers little-endian):
 * - header, 32 bytes: the magic "IMCBFS01", then the origin of the world frame as three IEEE-754
 *   doubles: latitude deg, longitude deg, altitude m;
 * - records until the end of the file, each: uint32 time_us, uint8 port (0 receiver UART,
 *   1 navigation UART), uint16 length (1..FW_STREAM_MAX_PAYLOAD), then length bytes as they
 *   arrived on that UART at time_us. Times never decrease.
 *
 * Replay: before each record the app is polled every FW_REPLAY_POLL_US from the previous
 * record's time (as a firmware main loop would), then at the record's time; then the bytes are
 * fed to the port's UART input.
 *
 * Output lines (text, one per event, every number in hexadecimal so the host and the target
 * print bit-identical lines without printf):
 * - `F <bytes>`: a frame to the flight controller, as sent;
 * - `T <time_us> <step> <status> <error> <flags> <h_I bits> <lambda bits> <ticks> <arm_refusal>
 *   <link_lq> <link_rssi>`: telemetry of a step, h_I and lambda as the 16 hex digits of their
 *   IEEE-754 double (the real type widened), flags in 3 digits, the IMCBF_APP_REFUSE_* bits of a
 *   standing arming refusal in 1, the CRSF uplink link quality (%, ff before the first link
 *   statistics frame) and RSSI (-dBm) in 2 each;
 * - `S <rx_frames> <rx_flagged> <nav_packets> <nav_rejected> <stale_steps> <frames_out>`: the
 *   app's counters at the end.
 */
#ifndef FW_REPLAY_H
#define FW_REPLAY_H

#include "imcbf_app.h"

#ifdef __cplusplus
extern "C" {
#endif

/** @brief Magic at the start of a stream. */
#define FW_STREAM_MAGIC "IMCBFS01"
/** @brief Header length, bytes. */
#define FW_STREAM_HEADER_LEN (32U)
/** @brief Record header length (time, port, length), bytes. */
#define FW_STREAM_RECORD_HEADER_LEN (7U)
/** @brief Largest record payload, bytes. */
#define FW_STREAM_MAX_PAYLOAD (512U)
/** @brief Port of the receiver UART. */
#define FW_PORT_RX (0U)
/** @brief Port of the navigation UART. */
#define FW_PORT_NAV (1U)
/** @brief Main-loop poll period of the replay, us. */
#define FW_REPLAY_POLL_US (500U)
/** @brief Largest gap between records that the replay polls through, us (longer gaps: one poll). */
#define FW_REPLAY_MAX_GAP_US (10000000U)

/**
 * @brief Read callback: up to n bytes into buf.
 * @return bytes read (fewer than n only at the end of the stream), or < 0 on error.
 */
typedef int32_t (*fw_read_fn)(void *ctx, uint8_t *buf, uint32_t n);
/** @brief Write callback: len bytes of text. */
typedef void (*fw_write_fn)(void *ctx, const char *text, uint32_t len);

/** @brief Replay clock state. */
typedef struct {
    imcbf_app_t *app;   /**< Initialised application. */
    uint32_t prev_us;   /**< Time of the previous record. */
    uint32_t have_prev; /**< 1 after the first record. */
} fw_replay_t;

/**
 * @brief The configuration the replay and the generator use: the documented defaults of the
 *        app (SBUS) and of the filter, with the world origin of the stream.
 * @param[in] origin_lla latitude deg, longitude deg, altitude m.
 * @param[out] app_cfg application configuration.
 * @param[out] filter_cfg filter configuration.
 */
void fw_replay_config(const double origin_lla[3], imcbf_app_config_t *app_cfg, imcbf_config_t *filter_cfg);

/**
 * @brief Apply one record: poll through the gap since the previous record, then feed the bytes.
 * @param[in,out] r replay state.
 * @param[in] time_us record time.
 * @param[in] port FW_PORT_RX or FW_PORT_NAV.
 * @param[in] bytes payload.
 * @param[in] len payload length.
 * @return 0, or -1 for an unknown port or a time going backwards.
 */
int32_t fw_replay_record(fw_replay_t *r, uint32_t time_us, uint32_t port, const uint8_t *bytes, uint32_t len);

/**
 * @brief Replay a whole stream and write the output lines.
 * @param[in] rd read callback and its context.
 * @param[in] rctx context of rd.
 * @param[in] wr write callback.
 * @param[in] wctx context of wr.
 * @param[in] counter step timing counter (NULL: ticks are 0).
 * @param[out] app caller-owned application state.
 * @param[out] plan caller-owned plan buffer, IMCBF_PLAN_BUFFER_LEN(IMCBF_MAX_STEPS, IMCBF_QUAD_INPUTS) reals.
 * @return 0 on success; -1 bad header, -2 bad record, -3 read error, -4 init failed.
 */
int32_t fw_replay_run(fw_read_fn rd, void *rctx, fw_write_fn wr, void *wctx, imcbf_app_counter_fn counter,
                      imcbf_app_t *app, imcbf_real_t *plan);

/** @brief Longest output line, characters (a CRSF frame line). */
#define FW_LINE_MAX (128U)

/**
 * @brief Format the `T` line of a step's telemetry (format above; used by the replay and by the
 *        Teensy image's telemetry UART).
 * @param[in] t telemetry.
 * @param[out] buf at least FW_LINE_MAX characters; not NUL-terminated.
 * @return characters written.
 */
uint32_t fw_format_telemetry(const imcbf_app_telemetry_t *t, char *buf);

/**
 * @brief Little-endian double from 8 bytes (the stream's encoding).
 * @param[in] b 8 bytes.
 * @return the value.
 */
double fw_get_f64(const uint8_t *b);

#ifdef __cplusplus
}
#endif

#endif /* FW_REPLAY_H */
