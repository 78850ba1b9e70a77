/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file test_vn_setup.c
 * @brief Host tests of the VN-200 bring-up (imcbf_vn_setup.h) against a scripted sensor: factory
 *        settings, a slow boot, a sensor saved at another baud or already at the target, a
 *        silent one, one that refuses the binary output, and one that reads back other values.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "imcbf_vn_setup.h"

#define TARGET_BAUD (921600U)
/** The boot wait of the Teensy image (FW_VN200_BOOT_WAIT_US). */
#define BOOT_WAIT_US (5000000U)

/** The scripted sensor: it hears the host only at its own baud, and only after it has booted;
 *  it answers register reads and writes as the VN-200 does ("$VNRRG,<reg>,<values>*cs",
 *  writes echoed, "$VNERR,<code>" otherwise), switches its baud after the reply to a write of
 *  register 5, talks ASCII asynchronous output until register 6 is 0 and binary output once
 *  register 75 is set. */
typedef struct {
    uint32_t boot_us;      /* answers from this time on */
    uint32_t baud;         /* its serial port 1 baud */
    int silent;            /* never answers (not wired, not powered) */
    int refuse_binary;     /* answers VNERR to a write of register 75 */
    int wrong_readback;    /* reads register 75 back with another rate divisor */
    uint32_t async_on;     /* register 6 */
    char reg75[32];        /* register 75's values as it prints them */
    char in[96];
    uint32_t in_len;
    char out[512];         /* bytes on their way to the host */
    uint32_t out_len;
    uint32_t out_baud;     /* the baud they are sent at */
    uint32_t switch_to;    /* baud after the pending reply, 0 if none */
    uint32_t heard;        /* commands understood */
} sensor_t;

static void sensor_say(sensor_t *s, const char *body)
{
    unsigned cs = 0;
    for (const char *c = body; *c; c++) cs ^= (unsigned char)*c;
    char line[96];
    const int n = snprintf(line, sizeof line, "$%s*%02X\r\n", body, cs);
    assert_true(n > 0 && s->out_len + (uint32_t)n < sizeof s->out);
    memcpy(&s->out[s->out_len], line, (size_t)n);
    s->out_len += (uint32_t)n;
    s->out_baud = s->baud;
}

static void sensor_command(sensor_t *s, const char *line)
{
    /* "$BODY*XY" */
    const char *star = strchr(line, '*');
    if (line[0] != '$' || !star) return;
    unsigned cs = 0;
    for (const char *c = line + 1; c < star; c++) cs ^= (unsigned char)*c;
    unsigned want = 0;
    if (sscanf(star + 1, "%2X", &want) != 1 || want != cs) {
        sensor_say(s, "VNERR,04"); /* checksum */
        return;
    }
    char body[80];
    const size_t n = (size_t)(star - line - 1);
    assert_true(n < sizeof body);
    memcpy(body, line + 1, n);
    body[n] = '\0';
    s->heard++;
    char reply[96];
    int reg = -1;
    if (sscanf(body, "VNRRG,%d", &reg) == 1) {
        if (reg == 5) snprintf(reply, sizeof reply, "VNRRG,05,%u", (unsigned)s->baud);
        else if (reg == 6) snprintf(reply, sizeof reply, "VNRRG,06,%u", (unsigned)s->async_on);
        else if (reg == 75) snprintf(reply, sizeof reply, "VNRRG,75,%s", s->reg75);
        else snprintf(reply, sizeof reply, "VNERR,05");
        sensor_say(s, reply);
    } else if (sscanf(body, "VNWRG,%d", &reg) == 1) {
        const char *values = strchr(body + 6, ',');
        values = values ? values + 1 : "";
        if (reg == 5) {
            s->switch_to = (uint32_t)strtoul(values, NULL, 10);
            sensor_say(s, body);
        } else if (reg == 6) {
            s->async_on = (uint32_t)strtoul(values, NULL, 10);
            sensor_say(s, body);
        } else if (reg == 75 && !s->refuse_binary) {
            unsigned mode, div, group, fields;
            assert_int_equal(sscanf(values, "%u,%u,%x,%x", &mode, &div, &group, &fields), 4);
            /* the sensor prints the group without the leading zero */
            snprintf(s->reg75, sizeof s->reg75, "%u,%u,%X,%X", mode, s->wrong_readback ? div * 2U : div, group, fields);
            sensor_say(s, body);
        } else {
            sensor_say(s, "VNERR,03");
        }
    } else {
        sensor_say(s, "VNERR,01");
    }
}

/** Bytes from the host at host_baud at time t. */
static void sensor_hear(sensor_t *s, const char *bytes, uint32_t n, uint32_t host_baud, uint32_t t)
{
    if (s->silent || t < s->boot_us || host_baud != s->baud) return; /* asleep or garbage to it */
    for (uint32_t i = 0; i < n; i++) {
        if (bytes[i] == '$') s->in_len = 0;
        if (bytes[i] == '\n') {
            s->in[s->in_len] = '\0';
            sensor_command(s, s->in);
            s->in_len = 0;
        } else if (bytes[i] != '\r' && s->in_len + 1 < sizeof s->in) {
            s->in[s->in_len++] = bytes[i];
        }
    }
}

/** What the sensor sends within 1 ms: its pending replies, and its periodic output (ASCII at
 *  factory settings, a binary packet start once register 75 is set). Bytes sent at another baud
 *  than the host's arrive as garbage. */
static uint32_t sensor_talk(sensor_t *s, uint32_t t, uint32_t host_baud, uint8_t *buf, uint32_t cap)
{
    uint32_t n = 0;
    if (s->silent || t < s->boot_us) return 0;
    if (s->async_on && (t % 25000U) == 0U) sensor_say(s, "VNYMR,+010.000,-000.500,+001.250,+1.0,+0.0,+0.5");
    if (s->reg75[0] && (t % 2500U) == 0U && s->out_len + 4 < sizeof s->out) {
        const char bin[4] = {(char)0xFA, 0x01, (char)0xF1, 0x10};
        memcpy(&s->out[s->out_len], bin, 4);
        s->out_len += 4;
        s->out_baud = s->baud;
    }
    for (uint32_t i = 0; i < s->out_len && n < cap; i++) {
        buf[n++] = (s->out_baud == host_baud) ? (uint8_t)s->out[i] : (uint8_t)(0x80U | (i * 37U));
    }
    s->out_len = 0;
    if (s->switch_to) {
        s->baud = s->switch_to;
        s->switch_to = 0;
    }
    return n;
}

typedef struct {
    imcbf_vn_setup_state_t state;
    imcbf_vn_setup_failure_t failure;
    uint32_t failed_command;
    uint32_t done_us;  /* time the bring-up ended */
    uint32_t host_baud;
    uint32_t baud_changes;
} outcome_t;

/** The wrapper's loop: every 1 ms, the bring-up's bytes to the sensor (after moving the UART to
 *  the baud it names) and the sensor's bytes back, until READY or FAILED (or 70 s). */
static void run(sensor_t *s, uint32_t boot_wait_us, outcome_t *o)
{
    imcbf_vn_setup_t setup;
    memset(o, 0, sizeof *o);
    const uint32_t t0 = 4000000000U; /* near the wrap of the clock */
    assert_int_equal(imcbf_vn_setup_init(&setup, TARGET_BAUD, boot_wait_us, t0), IMCBF_OK);
    o->host_baud = 0;
    for (uint32_t t = 0; t <= 70000000U; t += 1000U) {
        char cmd[IMCBF_APP_VN_COMMAND_MAX];
        uint32_t baud = 0;
        const uint32_t n = imcbf_vn_setup_poll(&setup, t0 + t, cmd, sizeof cmd, &baud);
        assert_int_not_equal(baud, 0U);
        if (baud != o->host_baud) {
            o->host_baud = baud;
            o->baud_changes++;
        }
        if (n > 0) sensor_hear(s, cmd, n, o->host_baud, t);
        uint8_t back[512];
        const uint32_t m = sensor_talk(s, t, o->host_baud, back, sizeof back);
        imcbf_vn_setup_rx(&setup, back, m);
        o->state = imcbf_vn_setup_status(&setup, &o->failure, &o->failed_command);
        if (o->state != IMCBF_VN_SETUP_RUNNING) {
            o->done_us = t;
            /* nothing more is sent once it has ended */
            assert_int_equal(imcbf_vn_setup_poll(&setup, t0 + t + 1000U, cmd, sizeof cmd, &baud), 0U);
            return;
        }
    }
    fail_msg("the bring-up did not end");
}

/** Run a sensor whose bring-up must fail, for this reason, at this command. */
static void run_failing(sensor_t *s, uint32_t boot_wait_us, imcbf_vn_setup_failure_t why, uint32_t command, outcome_t *o)
{
    run(s, boot_wait_us, o);
    assert_int_equal(o->state, IMCBF_VN_SETUP_FAILED);
    assert_int_equal(o->failure, why);
    assert_int_equal(o->failed_command, command);
}

static void factory_sensor(sensor_t *s)
{
    memset(s, 0, sizeof *s);
    s->baud = 115200U;
    s->async_on = 1U;
}

/** Factory settings: found at 115200, configured, read back, moved to the target baud. */
static void test_factory(void **state)
{
    (void)state;
    sensor_t s;
    outcome_t o;
    factory_sensor(&s);
    run(&s, BOOT_WAIT_US, &o);
    assert_int_equal(o.state, IMCBF_VN_SETUP_READY);
    assert_int_equal(o.failure, IMCBF_VN_SETUP_NO_FAILURE);
    assert_int_equal(s.baud, TARGET_BAUD);
    assert_int_equal(o.host_baud, TARGET_BAUD);
    assert_int_equal(s.async_on, 0U);
    assert_string_equal(s.reg75, "1,2,1,10F1");
    printf("  factory settings: ready after %.0f ms\n", o.done_us / 1000.0);
    assert_true(o.done_us < 1000000U);
}

/** A slow boot (2 s): the probe goes on over the baud rates until the sensor answers. */
static void test_slow_boot(void **state)
{
    (void)state;
    sensor_t s;
    outcome_t o;
    factory_sensor(&s);
    s.boot_us = 2000000U;
    run(&s, BOOT_WAIT_US, &o);
    assert_int_equal(o.state, IMCBF_VN_SETUP_READY);
    assert_int_equal(s.baud, TARGET_BAUD);
    printf("  boot in 2 s: ready after %.0f ms\n", o.done_us / 1000.0);
    assert_true(o.done_us >= 2000000U && o.done_us < 3000000U);
    /* the same sensor with a boot wait shorter than its boot: a clear failure, in bounded time */
    factory_sensor(&s);
    s.boot_us = 2000000U;
    run_failing(&s, 1000000U, IMCBF_VN_SETUP_SILENT, IMCBF_APP_VN_READ_BAUD, &o);
    assert_true(o.done_us >= 1000000U && o.done_us <= 1000000U + IMCBF_VN_SETUP_PROBE_US + 1000U);
}

/** Saved at another baud (230400, ASCII output off): found by the scan. Already at the target:
 *  no baud write. */
static void test_other_baud(void **state)
{
    (void)state;
    sensor_t s;
    outcome_t o;
    factory_sensor(&s);
    s.baud = 230400U;
    s.async_on = 0U;
    run(&s, BOOT_WAIT_US, &o);
    assert_int_equal(o.state, IMCBF_VN_SETUP_READY);
    assert_int_equal(s.baud, TARGET_BAUD);
    printf("  saved at 230400 baud: ready after %.0f ms\n", o.done_us / 1000.0);
    factory_sensor(&s);
    s.baud = TARGET_BAUD;
    run(&s, BOOT_WAIT_US, &o);
    assert_int_equal(o.state, IMCBF_VN_SETUP_READY);
    assert_int_equal(o.baud_changes, 1U); /* the target from the start, never another */
    assert_int_equal(s.heard, 6U);        /* probe, two writes, two reads, the baud read */
}

/** Silent (not wired or not powered): FAILED, SILENT, after the boot wait and not before. */
static void test_silent(void **state)
{
    (void)state;
    sensor_t s;
    outcome_t o;
    factory_sensor(&s);
    s.silent = 1;
    run_failing(&s, BOOT_WAIT_US, IMCBF_VN_SETUP_SILENT, IMCBF_APP_VN_READ_BAUD, &o);
    assert_true(o.done_us >= BOOT_WAIT_US &&
                o.done_us <= BOOT_WAIT_US + IMCBF_VN_SETUP_PROBE_US + 1000U);
    assert_true(o.baud_changes >= IMCBF_VN_SETUP_BAUDS); /* every rate was tried */
}

/** A sensor that refuses the binary output, or reads it back otherwise: FAILED, REJECTED, after
 *  the tries, naming the command. */
static void test_rejected(void **state)
{
    (void)state;
    sensor_t s;
    outcome_t o;
    factory_sensor(&s);
    s.refuse_binary = 1;
    run_failing(&s, BOOT_WAIT_US, IMCBF_VN_SETUP_REJECTED, 1U, &o);
    assert_int_equal(s.heard, 2U + IMCBF_VN_SETUP_TRIES);
    factory_sensor(&s);
    s.wrong_readback = 1;
    run_failing(&s, BOOT_WAIT_US, IMCBF_VN_SETUP_REJECTED, IMCBF_APP_VN_READ_BINARY, &o);
}

/** Bad arguments: a defined failure state, never RUNNING on garbage. */
static void test_arguments(void **state)
{
    (void)state;
    imcbf_vn_setup_t s;
    imcbf_vn_setup_failure_t why;
    char cmd[IMCBF_APP_VN_COMMAND_MAX];
    uint32_t baud = 0;
    assert_int_equal(imcbf_vn_setup_init(NULL, TARGET_BAUD, 1000000U, 0), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_vn_setup_init(&s, 100000U, 1000000U, 0), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    assert_int_equal(imcbf_vn_setup_status(&s, &why, NULL), IMCBF_VN_SETUP_FAILED);
    assert_int_equal(why, IMCBF_VN_SETUP_REJECTED);
    assert_int_equal(imcbf_vn_setup_poll(&s, 0, cmd, sizeof cmd, &baud), 0U);
    assert_int_equal(imcbf_vn_setup_init(&s, TARGET_BAUD, 0U, 0), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    assert_int_equal(imcbf_vn_setup_init(&s, TARGET_BAUD, IMCBF_VN_SETUP_BOOT_WAIT_MAX_US + 1U, 0),
                     IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    assert_int_equal(imcbf_vn_setup_status(NULL, &why, NULL), IMCBF_VN_SETUP_FAILED);
    memset(&s, 0, sizeof s);
    assert_int_equal(imcbf_vn_setup_status(&s, NULL, NULL), IMCBF_VN_SETUP_FAILED);
    assert_int_equal(imcbf_vn_setup_poll(&s, 0, cmd, sizeof cmd, &baud), 0U);
    imcbf_vn_setup_rx(&s, (const uint8_t *)"$VN", 3);
    imcbf_vn_setup_rx(NULL, (const uint8_t *)"$VN", 3);
    /* a buffer too small for a command: a failure, not a cut command */
    assert_int_equal(imcbf_vn_setup_init(&s, TARGET_BAUD, 1000000U, 0), IMCBF_OK);
    assert_int_equal(imcbf_vn_setup_poll(&s, 0, cmd, 8U, &baud), 0U);
    assert_int_equal(imcbf_vn_setup_status(&s, &why, NULL), IMCBF_VN_SETUP_FAILED);
    /* NULL outputs: nothing happens */
    assert_int_equal(imcbf_vn_setup_init(&s, TARGET_BAUD, 1000000U, 0), IMCBF_OK);
    assert_int_equal(imcbf_vn_setup_poll(&s, 0, NULL, sizeof cmd, &baud), 0U);
    assert_int_equal(imcbf_vn_setup_poll(&s, 0, cmd, sizeof cmd, NULL), 0U);
    assert_int_equal(imcbf_vn_setup_status(&s, NULL, NULL), IMCBF_VN_SETUP_RUNNING);
}

/** Replies with a bad checksum, cut short or too long are not taken. */
static void test_bad_replies(void **state)
{
    (void)state;
    imcbf_vn_setup_t s;
    char cmd[IMCBF_APP_VN_COMMAND_MAX];
    uint32_t baud = 0;
    assert_int_equal(imcbf_vn_setup_init(&s, TARGET_BAUD, 1000000U, 0), IMCBF_OK);
    assert_true(imcbf_vn_setup_poll(&s, 0, cmd, sizeof cmd, &baud) > 0U); /* the probe */
    const char *bad[] = {"$VNRRG,05,921600*00\r\n", "$VNRRG,05,9216\00100*5C\r\n" /* a control byte (octal: three digits at most) */, "$VNRRG,05,921600\r\n",
                         "$VNRRG,05,921600,0,0,0,0,0,0,0,0,0*11\r\n",
                         "$VNRRG,05,1234567890123456789012345678901234567890123456789012345678901234567890*00\r\n"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        imcbf_vn_setup_rx(&s, (const uint8_t *)bad[i], (uint32_t)strlen(bad[i]));
        assert_int_equal(imcbf_vn_setup_poll(&s, 1000U, cmd, sizeof cmd, &baud), 0U); /* still waiting */
        assert_int_equal(imcbf_vn_setup_status(&s, NULL, NULL), IMCBF_VN_SETUP_RUNNING);
    }
    /* the right one: the next command follows at once */
    const char good[] = "$VNRRG,05,921600*56\r\n";
    imcbf_vn_setup_rx(&s, (const uint8_t *)good, (uint32_t)strlen(good));
    assert_true(imcbf_vn_setup_poll(&s, 2000U, cmd, sizeof cmd, &baud) > 0U);
    assert_memory_equal(cmd, "$VNWRG,06,0*", 12);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_factory),   cmocka_unit_test(test_slow_boot), cmocka_unit_test(test_other_baud),
        cmocka_unit_test(test_silent),    cmocka_unit_test(test_rejected),  cmocka_unit_test(test_arguments),
        cmocka_unit_test(test_bad_replies),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
