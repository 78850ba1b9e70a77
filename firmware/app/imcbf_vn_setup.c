/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file imcbf_vn_setup.c
 * @brief Bring-up of the VN-200 (sequence in imcbf_vn_setup.h).
 */
#include "imcbf_vn_setup.h"

#include <string.h>

#define SETUP_MAGIC (0x564E5355UL)
/* steps of the sequence: the probe, then (1..4) the writes of registers 6 and 75 and their
 * read-back, the baud write, the baud read at the target */
#define STEP_PROBE (0U)
#define STEP_WRITE_BAUD (5U)
#define STEP_READ_BAUD (6U)
#define STEPS (7U)
/* reply of the awaited command */
#define ANSWER_NONE (0U)
#define ANSWER_RIGHT (1U)
#define ANSWER_WRONG (2U)
/* most fields in a reply line */
#define FIELDS_MAX (8U)

/** The VN-200's serial baud rates, the factory rate first. */
static const uint32_t vn_bauds[IMCBF_VN_SETUP_BAUDS] = {115200U, 921600U, 460800U, 230400U, 128000U,
                                                        57600U,  38400U,  19200U,  9600U};

/** Baud i of the scan: the target first, then the others in the order of vn_bauds. */
static uint32_t scan_baud(uint32_t target, uint32_t i)
{
    uint32_t b = target;
    uint32_t n = 0U;
    uint32_t j;
    for (j = 0U; j < IMCBF_VN_SETUP_BAUDS; j++) {
        if (vn_bauds[j] != target) {
            n++;
            if (n == i) {
                b = vn_bauds[j];
            }
        }
    }
    return b;
}

/** Command (imcbf_app_vn_command index) of each step, and the write whose text its reply repeats. */
static const uint32_t step_command[STEPS] = {IMCBF_APP_VN_READ_BAUD, 0U, 1U, IMCBF_APP_VN_READ_BINARY,
                                             IMCBF_APP_VN_READ_ASYNC, 2U, IMCBF_APP_VN_READ_BAUD};

imcbf_error_t imcbf_vn_setup_init(imcbf_vn_setup_t *s, uint32_t target_baud, uint32_t boot_wait_us, uint32_t now_us)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if (s != NULL) {
        uint32_t known = 0U;
        uint32_t j;
        for (j = 0U; j < IMCBF_VN_SETUP_BAUDS; j++) {
            known |= (vn_bauds[j] == target_baud) ? 1U : 0U;
        }
        (void)memset(s, 0, sizeof(*s));
        s->target_baud = target_baud;
        s->boot_wait_us = boot_wait_us;
        s->start_us = now_us;
        s->baud = target_baud;
        s->magic = SETUP_MAGIC;
        if ((known == 0U) || (boot_wait_us < IMCBF_VN_SETUP_PROBE_US) || (boot_wait_us > IMCBF_VN_SETUP_BOOT_WAIT_MAX_US)) {
            s->state = (uint32_t)IMCBF_VN_SETUP_FAILED;
            s->failure = (uint32_t)IMCBF_VN_SETUP_REJECTED;
            err = IMCBF_ERR_ARGUMENT_OUT_OF_RANGE;
        } else {
            s->state = (uint32_t)IMCBF_VN_SETUP_RUNNING;
            err = IMCBF_OK;
        }
    }
    return err;
}

static uint32_t hex_digit(char c, uint32_t *v)
{
    uint32_t ok = 1U;
    if ((c >= '0') && (c <= '9')) {
        *v = (uint32_t)c - (uint32_t)'0';
    } else if ((c >= 'A') && (c <= 'F')) {
        *v = ((uint32_t)c - (uint32_t)'A') + 10U;
    } else if ((c >= 'a') && (c <= 'f')) {
        *v = ((uint32_t)c - (uint32_t)'a') + 10U;
    } else {
        ok = 0U;
    }
    return ok;
}

/** Fields of a line body (no '$', no checksum), split at ','; returns their count (at most
 *  FIELDS_MAX; 0 if there are more). start[i] and len[i] locate field i. */
static uint32_t split_fields(const char *body, uint32_t n, uint32_t start[FIELDS_MAX], uint32_t len[FIELDS_MAX])
{
    uint32_t count = 1U;
    uint32_t i;
    uint32_t ok = 1U;
    start[0] = 0U;
    len[0] = 0U;
    for (i = 0U; i < n; i++) {
        if (body[i] != ',') {
            len[count - 1U]++;
        } else if (count < FIELDS_MAX) {
            start[count] = i + 1U;
            len[count] = 0U;
            count++;
        } else {
            ok = 0U;
        }
    }
    return (ok != 0U) ? count : 0U;
}

/** The number in a field, read in hexadecimal (decimal numbers then compare equal exactly when
 *  their digits do, leading zeros aside); 0 if it is empty, longer than 8 digits or not a number. */
static uint32_t field_value(const char *body, uint32_t start, uint32_t len, uint32_t *value)
{
    uint32_t ok = ((len > 0U) && (len <= 8U)) ? 1U : 0U;
    uint32_t v = 0U;
    uint32_t i;
    for (i = 0U; (i < len) && (ok != 0U); i++) {
        uint32_t d = 0U;
        ok = hex_digit(body[start + i], &d);
        v = (v << 4U) | d;
    }
    *value = v;
    return ok;
}

static uint32_t field_is(const char *body, uint32_t start, uint32_t len, const char *text)
{
    uint32_t same = (len == 5U) ? 1U : 0U;
    uint32_t i;
    for (i = 0U; (i < 5U) && (same != 0U); i++) {
        same = (body[start + i] == text[i]) ? 1U : 0U;
    }
    return same;
}

/** The reply the current step awaits, for a line body with a valid checksum: ANSWER_RIGHT,
 *  ANSWER_WRONG (an error reply, or the step's register with other values), or ANSWER_NONE
 *  (another line, e.g. asynchronous output). */
static uint32_t judge(const imcbf_vn_setup_t *s, const char *body, uint32_t n)
{
    static const uint32_t step_reference[STEPS] = {2U, 0U, 1U, 1U, 0U, 2U, 2U};
    char ref[IMCBF_APP_VN_COMMAND_MAX];
    uint32_t rs[FIELDS_MAX];
    uint32_t rl[FIELDS_MAX];
    uint32_t es[FIELDS_MAX];
    uint32_t el[FIELDS_MAX];
    uint32_t answer = ANSWER_NONE;
    const uint32_t k = step_command[s->step];
    const char *head = (k >= IMCBF_APP_VN_COMMANDS) ? "VNRRG" : "VNWRG";
    /* the reference text "$VNWRG,<reg>,<values>*cs\r\n": its body from index 1 to the '*' */
    const uint32_t m = imcbf_app_vn_command(step_reference[s->step], s->target_baud, ref, (uint32_t)sizeof(ref));
    const uint32_t nr = split_fields(body, n, rs, rl);
    const uint32_t ne = (m > 6U) ? split_fields(&ref[1], m - 6U, es, el) : 0U;
    if ((nr >= 1U) && (field_is(body, rs[0], rl[0], "VNERR") != 0U)) {
        answer = ANSWER_WRONG;
    } else if ((nr >= 2U) && (ne >= 3U) && (field_is(body, rs[0], rl[0], head) != 0U)) {
        uint32_t a = 0U;
        uint32_t b = 1U;
        /* field 1 is the register: another one is not this step's reply */
        if ((field_value(body, rs[1], rl[1], &a) != 0U) && (field_value(&ref[1], es[1], el[1], &b) != 0U) && (a == b)) {
            uint32_t same = (nr == ne) ? 1U : 0U;
            uint32_t i;
            if (s->step == STEP_PROBE) {
                same = (nr >= 3U) ? 1U : 0U; /* the probe takes any baud */
            } else {
                for (i = 2U; (i < nr) && (same != 0U); i++) {
                    same = ((field_value(body, rs[i], rl[i], &a) != 0U) && (field_value(&ref[1], es[i], el[i], &b) != 0U) &&
                            (a == b)) ? 1U : 0U;
                }
            }
            if (same != 0U) {
                answer = ANSWER_RIGHT;
            } else {
                answer = ANSWER_WRONG;
            }
        }
    } else {
        /* not a reply to a register command */
    }
    return answer;
}

/** A complete line "$<body>*XY": the checksum checked, then judged against the awaited reply. */
static void take_line(imcbf_vn_setup_t *s)
{
    uint32_t star = s->line_len;
    uint32_t i;
    uint8_t cs = 0U;
    for (i = 0U; i < s->line_len; i++) {
        const char c = s->line[i];
        if ((c == '*') && (star == s->line_len)) {
            star = i;
        }
    }
    if ((star + 3U) == s->line_len) {
        uint32_t hi = 0U;
        uint32_t lo = 0U;
        for (i = 0U; i < star; i++) {
            cs ^= (uint8_t)s->line[i];
        }
        if ((hex_digit(s->line[star + 1U], &hi) != 0U) && (hex_digit(s->line[star + 2U], &lo) != 0U) &&
            (((hi << 4U) | lo) == (uint32_t)cs) && (s->waiting != 0U) && (s->answered == ANSWER_NONE)) {
            s->answered = judge(s, s->line, star);
        }
    }
}

void imcbf_vn_setup_rx(imcbf_vn_setup_t *s, const uint8_t *bytes, uint32_t len)
{
    if ((s != NULL) && (bytes != NULL) && (s->magic == SETUP_MAGIC)) {
        uint32_t i;
        for (i = 0U; i < len; i++) {
            const uint8_t c = bytes[i];
            if (c == (uint8_t)'$') {
                s->in_line = 1U;
                s->line_len = 0U;
            } else if ((s->in_line != 0U) && ((c == (uint8_t)'\r') || (c == (uint8_t)'\n'))) {
                take_line(s);
                s->in_line = 0U;
            } else if ((s->in_line != 0U) && (c >= 0x20U) && (c < 0x7FU) && (s->line_len < IMCBF_VN_SETUP_LINE_MAX)) {
                s->line[s->line_len] = (char)c;
                s->line_len++;
            } else {
                /* binary output, a control byte or an overlong line: the line is dropped */
                s->in_line = 0U;
            }
        }
    }
}

/** The awaited reply came, was wrong, or timed out: the next step, try or baud. */
static void settle(imcbf_vn_setup_t *s, uint32_t now_us)
{
    const uint32_t timeout = (s->step == STEP_PROBE) ? IMCBF_VN_SETUP_PROBE_US : IMCBF_VN_SETUP_REPLY_US;
    if (s->answered == ANSWER_RIGHT) {
        s->waiting = 0U;
        s->tries = 0U;
        if (s->step == STEP_READ_BAUD) {
            s->state = (uint32_t)IMCBF_VN_SETUP_READY;
        } else {
            if (s->step == STEP_WRITE_BAUD) {
                s->baud = s->target_baud; /* the sensor switched after its reply */
            }
            s->step++;
            if ((s->step == STEP_WRITE_BAUD) && (s->baud == s->target_baud)) {
                s->step = STEP_READ_BAUD;
            }
        }
    } else if ((s->answered == ANSWER_WRONG) || ((now_us - s->sent_us) >= timeout)) {
        s->waiting = 0U;
        if (s->step == STEP_PROBE) {
            if ((now_us - s->start_us) >= s->boot_wait_us) {
                s->state = (uint32_t)IMCBF_VN_SETUP_FAILED;
                s->failure = (uint32_t)IMCBF_VN_SETUP_SILENT;
            } else {
                s->scan = (s->scan + 1U) % IMCBF_VN_SETUP_BAUDS;
                s->baud = scan_baud(s->target_baud, s->scan);
            }
        } else {
            s->tries++;
            if (s->tries >= IMCBF_VN_SETUP_TRIES) {
                s->state = (uint32_t)IMCBF_VN_SETUP_FAILED;
                s->failure = (uint32_t)IMCBF_VN_SETUP_REJECTED;
            }
        }
    } else {
        /* still waiting */
    }
}

uint32_t imcbf_vn_setup_poll(imcbf_vn_setup_t *s, uint32_t now_us, char *out, uint32_t cap, uint32_t *baud)
{
    uint32_t n = 0U;
    if ((s != NULL) && (out != NULL) && (baud != NULL) && (s->magic == SETUP_MAGIC)) {
        if ((s->state == (uint32_t)IMCBF_VN_SETUP_RUNNING) && (s->waiting != 0U)) {
            settle(s, now_us);
        }
        if ((s->state == (uint32_t)IMCBF_VN_SETUP_RUNNING) && (s->waiting == 0U)) {
            n = imcbf_app_vn_command(step_command[s->step], s->target_baud, out, cap);
            if (n == 0U) {
                /* out too small for the command: nothing can be sent */
                s->state = (uint32_t)IMCBF_VN_SETUP_FAILED;
                s->failure = (uint32_t)IMCBF_VN_SETUP_REJECTED;
            } else {
                s->waiting = 1U;
                s->answered = ANSWER_NONE;
                s->in_line = 0U;
                s->sent_us = now_us;
                s->commands++;
            }
        }
        *baud = s->baud;
    }
    return n;
}

imcbf_vn_setup_state_t imcbf_vn_setup_status(const imcbf_vn_setup_t *s, imcbf_vn_setup_failure_t *failure,
                                             uint32_t *failed_command)
{
    imcbf_vn_setup_state_t st = IMCBF_VN_SETUP_FAILED;
    imcbf_vn_setup_failure_t why = IMCBF_VN_SETUP_REJECTED;
    uint32_t k = IMCBF_APP_VN_READ_BAUD;
    if ((s != NULL) && (s->magic == SETUP_MAGIC)) {
        if (s->state == (uint32_t)IMCBF_VN_SETUP_READY) {
            st = IMCBF_VN_SETUP_READY;
        } else if (s->state == (uint32_t)IMCBF_VN_SETUP_RUNNING) {
            st = IMCBF_VN_SETUP_RUNNING;
        } else {
            st = IMCBF_VN_SETUP_FAILED;
        }
        if (s->failure == (uint32_t)IMCBF_VN_SETUP_SILENT) {
            why = IMCBF_VN_SETUP_SILENT;
        } else if (s->failure == (uint32_t)IMCBF_VN_SETUP_REJECTED) {
            why = IMCBF_VN_SETUP_REJECTED;
        } else {
            why = IMCBF_VN_SETUP_NO_FAILURE;
        }
        k = step_command[(s->step < STEPS) ? s->step : STEP_READ_BAUD];
    }
    if (failure != NULL) {
        *failure = why;
    }
    if (failed_command != NULL) {
        *failed_command = k;
    }
    return st;
}
