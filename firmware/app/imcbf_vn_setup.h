/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file imcbf_vn_setup.h
 * @brief Bring-up of the VN-200 on its serial port 1 (portable, no hardware access): baud scan,
 *        configuration of the output the app decodes, read-back of the registers, retries, a
 *        bounded boot wait and a clear failure state. Driven by the wrapper's main loop, next to
 *        imcbf_app_poll(), so the receiver frames keep passing while the sensor comes up (arming
 *        stays refused until the wrapper reports READY with imcbf_app_set_sensor_ready).
 *
 * Sequence, each command with its checksum (imcbf_app_vn_command) and each reply checked (a line
 * "$...*cs" with a valid checksum; the fields after the head compared as numbers, so "01" and
 * "1" agree; "$VNERR" or another reply is a failed try):
 * 1. probe: "$VNRRG,05" at each baud of IMCBF_VN_SETUP_SCAN in turn (the target baud first),
 *    IMCBF_VN_SETUP_PROBE_US for a reply "$VNRRG,05,<baud>", over and over until the sensor
 *    answers or boot_wait_us has passed since init (then FAILED, IMCBF_VN_SETUP_SILENT);
 * 2. at the baud found: "$VNWRG,06,0" (ASCII output off) and "$VNWRG,75,1,2,01,10F1" (binary
 *    output), each acknowledged by its echo; then the read-back "$VNRRG,75" and "$VNRRG,06"
 *    must give those values;
 * 3. at another baud than the target: "$VNWRG,05,<target>" (acknowledged at the old baud, after
 *    which the sensor switches), then the UART moves to the target baud;
 * 4. at the target baud: "$VNRRG,05" must read back the target: READY.
 * Every command of 2..4 has IMCBF_VN_SETUP_TRIES tries of IMCBF_VN_SETUP_REPLY_US each; when
 * they are used up: FAILED, IMCBF_VN_SETUP_REJECTED. Nothing is saved in the sensor.
 * Times in us on the wrapper's clock (wrapping modulo 2^32).
 */
#ifndef IMCBF_VN_SETUP_H
#define IMCBF_VN_SETUP_H

#include "imcbf_app.h"

#ifdef __cplusplus
extern "C" {
#endif

/** @brief Number of baud rates the probe scans (every rate of the VN-200's serial ports). */
#define IMCBF_VN_SETUP_BAUDS (9U)
/** @brief The probe's wait for a reply at one baud rate, us. */
#define IMCBF_VN_SETUP_PROBE_US (50000U)
/** @brief Wait for the reply to a configuration command, us. */
#define IMCBF_VN_SETUP_REPLY_US (100000U)
/** @brief Tries of each configuration command. */
#define IMCBF_VN_SETUP_TRIES (3U)
/** @brief Longest reply line kept, characters (longer lines are dropped). */
#define IMCBF_VN_SETUP_LINE_MAX (64U)
/** @brief Longest boot wait accepted, us. */
#define IMCBF_VN_SETUP_BOOT_WAIT_MAX_US (60000000U)

/** @brief State of the bring-up. */
typedef enum {
    IMCBF_VN_SETUP_RUNNING = 0, /**< Probing or configuring. */
    IMCBF_VN_SETUP_READY = 1,   /**< Configured and read back at the target baud. */
    IMCBF_VN_SETUP_FAILED = 2   /**< Given up (reason in imcbf_vn_setup_status). */
} imcbf_vn_setup_state_t;

/** @brief Why the bring-up failed. */
typedef enum {
    IMCBF_VN_SETUP_NO_FAILURE = 0, /**< Not failed. */
    IMCBF_VN_SETUP_SILENT = 1,     /**< No reply at any baud within the boot wait. */
    IMCBF_VN_SETUP_REJECTED = 2    /**< The sensor answered, but a command was refused or read back
                                        wrong on every try (failed_command names it). */
} imcbf_vn_setup_failure_t;

/** @brief Bring-up state (caller-allocated; members private). */
typedef struct {
    uint32_t target_baud;   /**< Private: baud the app reads at. */
    uint32_t boot_wait_us;  /**< Private. */
    uint32_t start_us;      /**< Private: time of init. */
    uint32_t state;         /**< Private: imcbf_vn_setup_state_t. */
    uint32_t failure;       /**< Private: imcbf_vn_setup_failure_t. */
    uint32_t step;          /**< Private: index in the sequence. */
    uint32_t scan;          /**< Private: index in the scan list. */
    uint32_t baud;          /**< Private: baud the UART is at. */
    uint32_t tries;         /**< Private: tries of the current command. */
    uint32_t waiting;       /**< Private: 1 while a reply is awaited. */
    uint32_t sent_us;       /**< Private: time of the last command. */
    uint32_t answered;      /**< Private: 1 when the awaited reply came (2: a wrong one). */
    char line[IMCBF_VN_SETUP_LINE_MAX]; /**< Private: reply line in progress. */
    uint32_t line_len;      /**< Private. */
    uint32_t in_line;       /**< Private: 1 between '$' and the line end. */
    uint32_t commands;      /**< Private: commands sent (telemetry). */
    uint32_t magic;         /**< Private: set by init. */
} imcbf_vn_setup_t;

/**
 * @brief Start the bring-up.
 * @param[out] s state.
 * @param[in] target_baud the baud the app reads the sensor at: one of the scan list.
 * @param[in] boot_wait_us how long to probe before giving up, us, in [IMCBF_VN_SETUP_PROBE_US,
 *            IMCBF_VN_SETUP_BOOT_WAIT_MAX_US].
 * @param[in] now_us current time.
 * @return IMCBF_OK, IMCBF_ERR_NULL_POINTER or IMCBF_ERR_ARGUMENT_OUT_OF_RANGE (s is then in the
 *         FAILED state, reason REJECTED, so that a caller that ignores the return still sees a failure).
 */
imcbf_error_t imcbf_vn_setup_init(imcbf_vn_setup_t *s, uint32_t target_baud, uint32_t boot_wait_us, uint32_t now_us);

/**
 * @brief Advance the bring-up; call every main-loop pass.
 * @param[in,out] s state.
 * @param[in] now_us current time.
 * @param[out] out bytes to send to the sensor now (not NUL-terminated).
 * @param[in] cap size of out (IMCBF_APP_VN_COMMAND_MAX is enough).
 * @param[out] baud the baud the sensor's UART must be at before out is sent (and from now on:
 *             the wrapper re-initialises the UART when it changes).
 * @return number of bytes in out (0: nothing to send; always 0 once READY or FAILED, and for NULL
 *         arguments or a state that was never initialised).
 */
uint32_t imcbf_vn_setup_poll(imcbf_vn_setup_t *s, uint32_t now_us, char *out, uint32_t cap, uint32_t *baud);

/**
 * @brief Bytes received from the sensor (ASCII replies; binary output bytes are skipped).
 * @param[in,out] s state.
 * @param[in] bytes received bytes.
 * @param[in] len number of bytes.
 */
void imcbf_vn_setup_rx(imcbf_vn_setup_t *s, const uint8_t *bytes, uint32_t len);

/**
 * @brief State of the bring-up.
 * @param[in] s state (NULL or never initialised: FAILED).
 * @param[out] failure why it failed; may be NULL.
 * @param[out] failed_command while RUNNING or after a failure: the imcbf_app_vn_command index of
 *             the command in progress (IMCBF_APP_VN_READ_BAUD while probing); may be NULL.
 * @return imcbf_vn_setup_state_t.
 */
imcbf_vn_setup_state_t imcbf_vn_setup_status(const imcbf_vn_setup_t *s, imcbf_vn_setup_failure_t *failure,
                                             uint32_t *failed_command);

#ifdef __cplusplus
}
#endif

#endif /* IMCBF_VN_SETUP_H */
