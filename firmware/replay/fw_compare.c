/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file fw_compare.c
 * @brief Compares the host replay with the QEMU replay of the same stream and prints the
 *        agreement and the instructions per filter step measured on QEMU.
 *
 * Usage: fw_compare <host.txt> <qemu.txt> <h_tol>
 * Frames (F lines), counters (S) and the integer fields of telemetry (time, step, status, error,
 * flags) must be equal; h_I and lambda may differ by at most h_tol (units of h; lambda in 1).
 * The QEMU file also has a calibration line `C <expected instructions> <measured>` (icount.h).
 * Per-step instruction counts are the ticks of T lines with a full filter step (navigation
 * present); stale steps (the plan is followed, no prediction) are reported apart.
 * Exit 0 when everything agrees.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAXL 256
#define FLAG_NAV_STALE 32u

static double bits_to_double(const char *hex)
{
    uint64_t b = strtoull(hex, NULL, 16);
    double d;
    memcpy(&d, &b, 8);
    return d;
}

static int cmp_u32(const void *a, const void *b)
{
    const uint32_t x = *(const uint32_t *)a, y = *(const uint32_t *)b;
    return (x > y) - (x < y);
}

typedef struct {
    unsigned t, step, status, err, flags, ticks;
    double h, lambda;
} tel_t;

static int parse_t(const char *l, tel_t *o)
{
    char hh[32], hl[32];
    if (sscanf(l, "T %x %x %x %x %x %31s %31s %x", &o->t, &o->step, &o->status, &o->err, &o->flags, hh, hl, &o->ticks) != 8)
        return -1;
    o->h = bits_to_double(hh);
    o->lambda = bits_to_double(hl);
    return 0;
}

static int next_line(FILE *f, char *buf)
{
    while (fgets(buf, MAXL, f)) {
        if (buf[0] == 'F' || buf[0] == 'T' || buf[0] == 'S') return 1;
        /* other lines (calibration, messages) are skipped here */
    }
    return 0;
}

int main(int argc, char **argv)
{
    if (argc != 4) {
        fprintf(stderr, "usage: fw_compare <host.txt> <qemu.txt> <h_tol>\n");
        return 2;
    }
    FILE *a = fopen(argv[1], "r"), *b = fopen(argv[2], "r");
    if (!a || !b) {
        perror("fw_compare");
        return 2;
    }
    const double tol = atof(argv[3]);
    char la[MAXL], lb[MAXL];
    unsigned long frames = 0, frames_diff = 0, tels = 0, int_diff = 0, lines = 0;
    double max_dh = 0.0, max_dl = 0.0;
    int summary_ok = 0, structure_ok = 1;
    size_t cap = 1 << 16, n_full = 0, n_stale = 0;
    uint32_t *full = malloc(cap * sizeof *full), *stale = malloc(cap * sizeof *stale);
    for (;;) {
        const int ga = next_line(a, la), gb = next_line(b, lb);
        if (!ga || !gb) {
            if (ga != gb) structure_ok = 0;
            break;
        }
        lines++;
        if (la[0] != lb[0]) {
            structure_ok = 0;
            break;
        }
        if (la[0] == 'F') {
            frames++;
            if (strcmp(la, lb) != 0) {
                if (frames_diff < 5) fprintf(stderr, "frame differs:\n  host %s  qemu %s", la, lb);
                frames_diff++;
            }
        } else if (la[0] == 'S') {
            summary_ok = (strcmp(la, lb) == 0);
            if (!summary_ok) fprintf(stderr, "counters differ:\n  host %s  qemu %s", la, lb);
        } else {
            tel_t x, y;
            if (parse_t(la, &x) || parse_t(lb, &y)) {
                structure_ok = 0;
                break;
            }
            tels++;
            if (x.t != y.t || x.step != y.step || x.status != y.status || x.err != y.err || x.flags != y.flags) {
                if (int_diff < 5) fprintf(stderr, "telemetry differs:\n  host %s  qemu %s", la, lb);
                int_diff++;
            }
            const double dh = fabs(x.h - y.h), dl = fabs(x.lambda - y.lambda);
            if (dh > max_dh || dh != dh) max_dh = (dh != dh) ? HUGE_VAL : dh;
            if (dl > max_dl || dl != dl) max_dl = (dl != dl) ? HUGE_VAL : dl;
            if (n_full == cap || n_stale == cap) {
                cap *= 2;
                full = realloc(full, cap * sizeof *full);
                stale = realloc(stale, cap * sizeof *stale);
            }
            if (y.flags & FLAG_NAV_STALE)
                stale[n_stale++] = y.ticks;
            else
                full[n_full++] = y.ticks;
        }
    }
    /* calibration line of the QEMU image */
    rewind(b);
    long cal_expected = -1, cal_measured = -1;
    while (fgets(lb, MAXL, b)) {
        if (lb[0] == 'C') sscanf(lb, "C %ld %ld", &cal_expected, &cal_measured);
    }
    printf("host vs QEMU: %lu lines, %lu frames (%lu differ), %lu steps (%lu with different status/flags)\n", lines,
           frames, frames_diff, tels, int_diff);
    printf("host vs QEMU: max |h_I difference| = %.3g m, max |lambda difference| = %.3g (tolerance %.3g)\n", max_dh,
           max_dl, tol);
    if (cal_expected > 0)
        printf("icount calibration: loop of %ld instructions measured as %ld (SysTick resolution 40)\n", cal_expected,
               cal_measured);
    if (n_full > 0) {
        qsort(full, n_full, sizeof *full, cmp_u32);
        printf("QEMU instructions per filter step (%zu steps with navigation): min %u, median %u, max %u, max/min %.3f\n",
               n_full, full[0], full[n_full / 2], full[n_full - 1], full[0] ? (double)full[n_full - 1] / full[0] : 0.0);
    }
    if (n_stale > 0) {
        qsort(stale, n_stale, sizeof *stale, cmp_u32);
        printf("QEMU instructions per stale step (%zu, plan followed): min %u, median %u, max %u\n", n_stale, stale[0],
               stale[n_stale / 2], stale[n_stale - 1]);
    }
    const int cal_ok = cal_expected > 0 && labs(cal_measured - cal_expected) <= 80;
    int ok = structure_ok && summary_ok && frames_diff == 0 && int_diff == 0 && max_dh <= tol && max_dl <= tol &&
             tels > 0 && frames > 0 && cal_ok && n_full > 0 && full[0] > 0;
    if (!structure_ok) fprintf(stderr, "fw_compare: the outputs have different structure or length\n");
    if (!cal_ok) fprintf(stderr, "fw_compare: icount calibration missing or off by more than 80 instructions\n");
    printf("%s\n", ok ? "host and QEMU agree" : "host and QEMU DISAGREE");
    free(full);
    free(stale);
    fclose(a);
    fclose(b);
    return ok ? 0 : 1;
}
