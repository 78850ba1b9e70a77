/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file main.c
 * @brief QEMU mps2-an500 image: replays a recorded stream (path given as the second semihosting
 *        argument) through the application core and writes the output lines (fw_replay.h) to
 *        the semihosting console, preceded by the icount calibration line
 *        `C <expected instructions> <measured>`. Exit code 0 on success.
 *
 * Run: qemu-system-arm -M mps2-an500 -nographic -icount shift=0,sleep=off -kernel imcbf_qemu.elf
 *      -semihosting-config enable=on,target=native,arg=imcbf_qemu.elf,arg=<stream.bin>
 */
#include <stddef.h>
#include <stdint.h>

#include "fw_replay.h"
#include "icount.h"
#include "semihost.h"

#define CAL_ITERATIONS (100000U)

static imcbf_app_t app;
static imcbf_real_t plan[IMCBF_PLAN_BUFFER_LEN(IMCBF_MAX_STEPS, IMCBF_QUAD_INPUTS)];
static void wr(void *ctx, const char *text, uint32_t len)
{
    (void)ctx;
    semihost_console_write(text, len);
}

static int32_t rd(void *ctx, uint8_t *buf, uint32_t n)
{
    return semihost_read(*(const int32_t *)ctx, buf, n);
}

static void put_dec(char *s, uint32_t *k, uint32_t v)
{
    char tmp[10];
    uint32_t n = 0U;
    uint32_t x = v;
    do {
        tmp[n] = (char)('0' + (char)(x % 10U));
        x /= 10U;
        n++;
    } while ((x > 0U) && (n < 10U));
    while (n > 0U) {
        n--;
        s[*k] = tmp[n];
        (*k)++;
    }
}

int main(void)
{
    static char cmd[512];
    char line[40];
    uint32_t k = 0U;
    const char *path = NULL;
    int32_t in;
    int32_t rc;
    uint32_t i;

    semihost_console_open();
    icount_init();
    const uint32_t measured = icount_calibrate(CAL_ITERATIONS);
    line[k++] = 'C';
    line[k++] = ' ';
    put_dec(line, &k, 2U * CAL_ITERATIONS);
    line[k++] = ' ';
    put_dec(line, &k, measured);
    line[k++] = '\n';
    wr(NULL, line, k);

    if (semihost_cmdline(cmd, sizeof cmd) != 0) {
        return 2;
    }
    /* the second argument is the stream */
    for (i = 0U; (i < (sizeof cmd - 1U)) && (cmd[i] != '\0') && (path == NULL); i++) {
        if (cmd[i] == ' ') {
            path = &cmd[i + 1U];
        }
    }
    if (path == NULL) {
        return 2;
    }
    in = semihost_open(path, 1U);
    if (in < 0) {
        return 3;
    }
    rc = fw_replay_run(rd, &in, wr, NULL, icount_now, &app, plan);
    semihost_console_flush();
    return (rc == 0) ? 0 : (10 - rc);
}
