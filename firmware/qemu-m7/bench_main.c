/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file bench_main.c
 * @brief QEMU mps2-an500 benchmark image: instructions per imcbf_filter_step for
 *        every benchmark configuration over the shared state set (testkit/bench_states.h),
 *        and the stack high-water mark of the step. Output over semihosting, one line each:
 *          `C <expected> <measured>`                 icount calibration (resolution ICOUNT_PER_TICK)
 *          `S <config> <sample> <kind> <instructions>` one filter step
 *          `K <config> <stack_bytes> <workspace_bytes>` per configuration (filter, with its output
 *                                                   history, and plan buffer)
 *          `N <config> <steps> <name>`               each configuration's horizon steps and name
 *          `F <config> <faces> <cylinders> <mode> <fallback> <slide_decel_mm_s2> <delay_us>
 *             <tube_ep_um> <tube_ev_um_s> <tube_d_um_s2>` what each configuration has on: its
 *                                                   fence's constraints, the mode and fallback
 *                                                   enums, the slide's deceleration, the age of
 *                                                   the predicted state and the tube's coefficients
 *                                                   (imcbf_robust_tube_derive), in micro-units
 *        Configurations 0 .. BENCH_CONFIG_COUNT - 1 are those of bench_states.h (the step alone).
 *        Two more measure what the firmware application (firmware/app) runs per control period:
 *          BENCH_CONFIG_COUNT      `airframe`: the step alone, with the configuration that
 *                                  imcbf_airframe_config derives from imcbf_default_airframe;
 *          BENCH_CONFIG_COUNT + 1  `airframe+latency`: the same filter stepped as the app steps it,
 *                                  imcbf_filter_step_timed on a state as old as the airframe's
 *                                  nominal latency (its nav_delay) with a full output history
 *                                  at the 400 Hz control period: the prediction over the age,
 *                                  the step and the recording of the output.
 *        Both use the bench fence of bench_config. Run with -icount shift=0 (one instruction per
 *        virtual ns). Semihosting arguments: `<image> [samples [config [faces cylinders
 *        [steps]]]]`: the sample count (default 1000, at most 100000), one configuration index to
 *        run alone (default: all), and for the benchmark of how the cost grows with the work
 *        (tools/bench/scaling.py) a fence of `faces` half-spaces (6..IMCBF_MAX_HALFSPACES: the
 *        bench box and faces - 6 vertical faces around it) and `cylinders` keep-out poles
 *        (0..IMCBF_MAX_CYLINDERS, radius 1 m on a circle of 30 m) in place of the configuration's,
 *        and `steps` integrator steps over the horizon (1..IMCBF_MAX_STEPS, the configuration's
 *        step length; no fine steps). 0 or absent keeps the configuration's own.
 *
 * Run: qemu-system-arm -M mps2-an500 -nographic -monitor none -serial none -icount shift=0
 *      -kernel imcbf_qemu_bench.elf -semihosting-config enable=on,target=native,arg=x,arg=1000
 */
#include <stdint.h>
#include <string.h>

#include "bench_states.h"
#include "icount.h"
#include "imcbf/imcbf_airframe.h"
#include "imcbf/imcbf_latency.h"
#include "imcbf/imcbf_robust.h"
#include "semihost.h"

#define CAL_ITERATIONS (100000U)
#define MAX_SAMPLES (100000U)
/** Bytes of stack painted below the caller's frame before each configuration. */
#define PAINT_BYTES (16384U)
#define PAINT_WORD (0xA5C3E1F7UL)
/** The image's configurations: bench_states.h's, then `airframe` and `airframe+latency`. */
#define CONFIG_AIRFRAME BENCH_CONFIG_COUNT
#define CONFIG_AIRFRAME_LATENCY (BENCH_CONFIG_COUNT + 1U)
#define CONFIG_COUNT (BENCH_CONFIG_COUNT + 2U)

static imcbf_filter_t filter;
/** The age of the navigation state in `airframe+latency`, us. */
static uint32_t nav_delay_us;
static imcbf_real_t plan[IMCBF_PLAN_BUFFER_LEN(IMCBF_MAX_STEPS, IMCBF_QUAD_INPUTS)];
static void put_text(const char *s)
{
    semihost_console_write(s, (uint32_t)strlen(s));
}

static void put_u(uint32_t v)
{
    char tmp[11];
    uint32_t n = 0U;
    uint32_t x = v;
    char s[12];
    uint32_t k = 0U;
    do {
        tmp[n] = (char)('0' + (char)(x % 10U));
        x /= 10U;
        n++;
    } while ((x > 0U) && (n < 10U));
    while (n > 0U) {
        n--;
        s[k] = tmp[n];
        k++;
    }
    s[k] = '\0';
    put_text(s);
}

/** round(1e6 x) for x in [0, 4294]; 0 below, the largest uint32_t above (a figure to print). */
static uint32_t micro(imcbf_real_t x)
{
    const imcbf_real_t v = x * IMCBF_REAL(1.0e6);
    uint32_t r = 0U;
    if (v >= IMCBF_REAL(4.0e9)) {
        r = 0xFFFFFFFFUL;
    } else if (v > IMCBF_REAL(0.0)) {
        r = (uint32_t)(v + IMCBF_REAL(0.5));
    } else {
        /* negative or NaN: 0 */
    }
    return r;
}

/* Paint the stack from below the current frame down PAINT_BYTES, then find the deepest word
 * that a call changed. noinline so that their frames do not merge with the measured call. */
static __attribute__((noinline)) uintptr_t paint_stack(void)
{
    volatile uint32_t marker = 0U;
    uintptr_t top = ((uintptr_t)&marker - 64U) & ~(uintptr_t)7U;
    volatile uint32_t *p = (volatile uint32_t *)(top - PAINT_BYTES);
    while ((uintptr_t)p < top) {
        *p = PAINT_WORD;
        p++;
    }
    return top;
}

static __attribute__((noinline)) uint32_t stack_used(uintptr_t top)
{
    const volatile uint32_t *p = (const volatile uint32_t *)(top - PAINT_BYTES);
    while (((uintptr_t)p < top) && (*p == PAINT_WORD)) {
        p++;
    }
    return (uint32_t)(top - (uintptr_t)p);
}

/** The unsigned decimal number of argument `arg` (0 = the image name) of the command line, or
 *  `fallback` if it is absent, not a number, or outside [lo, hi]. */
static uint32_t parse_arg(const char *cmd, uint32_t arg, uint32_t lo, uint32_t hi, uint32_t fallback)
{
    uint32_t i = 0U;
    uint32_t a;
    uint32_t v = 0U;
    uint32_t digits = 0U;
    for (a = 0U; a < arg; a++) {
        while ((cmd[i] != '\0') && (cmd[i] != ' ')) {
            i++;
        }
        while (cmd[i] == ' ') {
            i++;
        }
    }
    while ((cmd[i] >= '0') && (cmd[i] <= '9') && (digits < 7U)) {
        v = (v * 10U) + (uint32_t)(cmd[i] - '0');
        i++;
        digits++;
    }
    return ((digits == 0U) || (v < lo) || (v > hi) || ((cmd[i] != '\0') && (cmd[i] != ' '))) ? fallback : v;
}

static const char *config_name(uint32_t c)
{
    const char *name = bench_config_name(c);
    if (c == CONFIG_AIRFRAME) {
        name = "airframe";
    } else if (c == CONFIG_AIRFRAME_LATENCY) {
        name = "airframe+latency";
    } else {
        /* bench_states.h's configurations */
    }
    return name;
}

/** Configuration c of the image and its control period in us; for CONFIG_AIRFRAME_LATENCY the age
 *  of the state (nav_delay_us). */
static imcbf_error_t setup_config(uint32_t c, imcbf_config_t *cfg, uint32_t *period_us, uint32_t *now_us)
{
    imcbf_error_t err;
    *now_us = 0U;
    if (c < BENCH_CONFIG_COUNT) {
        err = bench_config(c, cfg);
    } else {
        imcbf_config_t bench;
        imcbf_airframe_t af;
        imcbf_real_t nav_delay_s = IMCBF_REAL(0.0);
        imcbf_default_airframe(&af);
        err = bench_config(0U, &bench);
        if (err == IMCBF_OK) {
            err = imcbf_airframe_config(&af, cfg, &nav_delay_s);
        }
        if (err == IMCBF_OK) {
            cfg->fence = bench.fence;
        }
        /* control_period is validated by imcbf_airframe_config (positive, at most 1 s); the
         * nominal latency is at most 0.1 s (imcbf_airframe_validate) */
        *period_us = (uint32_t)((cfg->settings.control_period * IMCBF_REAL(1.0e6)) + IMCBF_REAL(0.5));
        nav_delay_us = (uint32_t)((nav_delay_s * IMCBF_REAL(1.0e6)) + IMCBF_REAL(0.5));
    }
    return err;
}

/** The scaling fence: the bench box (imcbf_fence_set_box, kept from the configuration), then
 *  faces - 6 vertical half-spaces 60 m from the centre at evenly spaced headings (those within
 *  about 32 deg of a diagonal cut a corner of the box, the others lie outside it: the step scans
 *  every face the same way), then `cylinders` poles of radius 1 m evenly spaced on a circle of
 *  30 m. */
static imcbf_error_t scaling_fence(imcbf_fence_t *fence, uint32_t faces, uint32_t cylinders)
{
    /* cos and sin of 2 pi k / 16 + pi / 16 for k = 0..15, and 2 pi k / 8 for k = 0..7: the
     * image has no need of libm's trigonometry */
    static const imcbf_real_t c16[16] = {
        IMCBF_REAL(0.98078528040323),  IMCBF_REAL(0.83146961230255),  IMCBF_REAL(0.55557023301960),
        IMCBF_REAL(0.19509032201613),  IMCBF_REAL(-0.19509032201613), IMCBF_REAL(-0.55557023301960),
        IMCBF_REAL(-0.83146961230255), IMCBF_REAL(-0.98078528040323), IMCBF_REAL(-0.98078528040323),
        IMCBF_REAL(-0.83146961230255), IMCBF_REAL(-0.55557023301960), IMCBF_REAL(-0.19509032201613),
        IMCBF_REAL(0.19509032201613),  IMCBF_REAL(0.55557023301960),  IMCBF_REAL(0.83146961230255),
        IMCBF_REAL(0.98078528040323)};
    static const imcbf_real_t c8[8] = {IMCBF_REAL(1.0),  IMCBF_REAL(0.70710678118655),  IMCBF_REAL(0.0),
                                       IMCBF_REAL(-0.70710678118655), IMCBF_REAL(-1.0), IMCBF_REAL(-0.70710678118655),
                                       IMCBF_REAL(0.0),  IMCBF_REAL(0.70710678118655)};
    imcbf_error_t err = IMCBF_OK;
    uint32_t k;
    const uint32_t extra = (faces > 6U) ? (faces - 6U) : 0U;
    fence->n_halfspaces = 6U;
    fence->n_cylinders = 0U;
    for (k = 0U; (k < extra) && ((6U + k) < IMCBF_MAX_HALFSPACES); k++) {
        /* heading index spread over the 16 headings: k * 16 / extra */
        const uint32_t j = (k * 16U) / extra;
        imcbf_halfspace_t *h = &fence->halfspaces[6U + k];
        h->normal[0] = c16[j];
        h->normal[1] = c16[(j + 12U) % 16U]; /* sin(a) = cos(a - pi/2) */
        h->normal[2] = IMCBF_REAL(0.0);
        h->offset = IMCBF_REAL(60.0);
        fence->n_halfspaces++;
    }
    for (k = 0U; (k < cylinders) && (err == IMCBF_OK); k++) {
        const uint32_t j = (cylinders > 0U) ? ((k * 8U) / cylinders) : 0U;
        const imcbf_real_t centre[2] = {IMCBF_REAL(30.0) * c8[j], IMCBF_REAL(30.0) * c8[(j + 6U) % 8U]};
        err = imcbf_fence_add_cylinder(fence, centre, IMCBF_REAL(1.0));
    }
    return err;
}

/** Fill the filter's output history: IMCBF_FILTER_HISTORY_LEN timed steps on the first sample,
 *  one control period apart up to *now_us (the steady state of the app). */
static void fill_history(uint32_t period_us, uint32_t *now_us)
{
    uint32_t i;
    bench_sample_t smp;
    bench_sample(1U, 0U, &smp);
    for (i = 0U; i < IMCBF_FILTER_HISTORY_LEN; i++) {
        imcbf_quad_input_t out;
        *now_us += period_us;
        (void)imcbf_filter_step_timed(&filter, &smp.state, *now_us - nav_delay_us, *now_us, &smp.pilot, &out, NULL);
    }
}

int main(void)
{
    static char cmd[256];
    uint32_t n_samples = 1000U;
    uint32_t only = CONFIG_COUNT;
    uint32_t faces = 0U;
    uint32_t cylinders = 0U;
    uint32_t steps = 0U;
    uint32_t c;

    semihost_console_open();
    icount_init();
    {
        const uint32_t measured = icount_calibrate(CAL_ITERATIONS);
        put_text("C ");
        put_u(2U * CAL_ITERATIONS);
        put_text(" ");
        put_u(measured);
        put_text("\n");
    }
    if (semihost_cmdline(cmd, sizeof cmd) == 0) {
        n_samples = parse_arg(cmd, 1U, 1U, MAX_SAMPLES, 1000U);
        only = parse_arg(cmd, 2U, 0U, CONFIG_COUNT - 1U, CONFIG_COUNT);
        faces = parse_arg(cmd, 3U, 6U, IMCBF_MAX_HALFSPACES, 0U);
        cylinders = parse_arg(cmd, 4U, 0U, IMCBF_MAX_CYLINDERS, 0U);
        steps = parse_arg(cmd, 5U, 1U, IMCBF_MAX_STEPS, 0U);
    }
    for (c = 0U; c < CONFIG_COUNT; c++) {
        imcbf_config_t cfg;
        uint32_t k;
        uint32_t stack_max = 0U;
        uint32_t now_us = 0U;
        uint32_t period_us = 0U;
        if ((only != CONFIG_COUNT) && (c != only)) {
            continue;
        }
        imcbf_robust_tube_t tube;
        imcbf_error_t err = setup_config(c, &cfg, &period_us, &now_us);
        if ((err == IMCBF_OK) && (faces != 0U)) {
            err = scaling_fence(&cfg.fence, faces, cylinders);
        }
        if (steps != 0U) {
            cfg.settings.steps = steps;
            cfg.settings.fine_steps = 0U;
        }
        if ((err != IMCBF_OK) || (imcbf_robust_tube_derive(&cfg.model, &cfg.backup, &cfg.settings, &tube) != IMCBF_OK) ||
            (imcbf_filter_init(&filter, &cfg, plan, (uint32_t)(sizeof plan / sizeof plan[0])) != IMCBF_OK)) {
            semihost_console_flush();
            return 4;
        }
        if (c == CONFIG_AIRFRAME_LATENCY) {
            fill_history(period_us, &now_us);
        }
        put_text("N ");
        put_u(c);
        put_text(" ");
        put_u(cfg.settings.steps);
        put_text(" ");
        put_text(config_name(c));
        put_text("\n");
        put_text("F ");
        put_u(c);
        put_text(" ");
        put_u(cfg.fence.n_halfspaces);
        put_text(" ");
        put_u(cfg.fence.n_cylinders);
        put_text(" ");
        put_u((uint32_t)cfg.settings.mode);
        put_text(" ");
        put_u((uint32_t)cfg.settings.fallback);
        put_text(" ");
        put_u(micro(cfg.backup.slide_decel * IMCBF_REAL(1.0e-3)));
        put_text(" ");
        put_u((c == CONFIG_AIRFRAME_LATENCY) ? nav_delay_us : 0U);
        put_text(" ");
        put_u(micro(tube.position_m));
        put_text(" ");
        put_u(micro(tube.velocity_mps));
        put_text(" ");
        put_u(micro(tube.accel_mps2));
        put_text("\n");
        for (k = 0U; k < n_samples; k++) {
            bench_sample_t smp;
            imcbf_quad_input_t out;
            imcbf_diagnostics_t diag;
            uint32_t t0;
            uint32_t t1;
            uintptr_t top;
            bench_sample(1U, k, &smp);
            now_us += period_us;
            top = paint_stack();
            t0 = icount_now();
            if (c == CONFIG_AIRFRAME_LATENCY) {
                (void)imcbf_filter_step_timed(&filter, &smp.state, now_us - nav_delay_us, now_us, &smp.pilot, &out,
                                              &diag);
            } else {
                (void)imcbf_filter_step(&filter, &smp.state, &smp.pilot, &out, &diag);
            }
            t1 = icount_now();
            {
                const uint32_t used = stack_used(top);
                stack_max = (used > stack_max) ? used : stack_max;
            }
            put_text("S ");
            put_u(c);
            put_text(" ");
            put_u(k);
            put_text(" ");
            put_u((uint32_t)smp.kind);
            put_text(" ");
            put_u(t1 - t0);
            put_text("\n");
        }
        put_text("K ");
        put_u(c);
        put_text(" ");
        put_u(stack_max);
        put_text(" ");
        /* the filter holds its output history for the latency prediction */
        put_u((uint32_t)(sizeof(imcbf_filter_t) +
                         (sizeof(imcbf_real_t) * IMCBF_PLAN_BUFFER_LEN(cfg.settings.steps, IMCBF_QUAD_INPUTS))));
        put_text("\n");
    }
    semihost_console_flush();
    return 0;
}
