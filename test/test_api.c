/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file test_api.c
 * @brief Unit tests of every public function, happy and unhappy paths.
 */
#include <errno.h>
#include <fenv.h>
#include "test_util.h"
#include "imcbf_math.h" /* internal: the helpers whose contracts the proofs assume */
#include "imcbf_check.h" /* internal: the validators' rule recorder */

static imcbf_real_t plan[TEST_PLAN_LEN];

/* ------------------------------------------------------------ messages */

static void test_messages(void **state)
{
    (void)state;
    for (int e = 0; e < (int)IMCBF_ERR_COUNT; e++) {
        const char *m = imcbf_error_message((imcbf_error_t)e);
        assert_non_null(m);
        assert_true(strlen(m) > 1U);
        assert_string_not_equal(m, "unknown error code");
    }
    for (int s = 0; s < (int)IMCBF_STATUS_COUNT; s++) {
        const char *m = imcbf_status_message((imcbf_status_t)s);
        assert_non_null(m);
        assert_string_not_equal(m, "unknown status");
    }
    assert_string_equal(imcbf_error_message(IMCBF_ERR_COUNT), "unknown error code");
    assert_string_equal(imcbf_error_message((imcbf_error_t)-1), "unknown error code");
    assert_string_equal(imcbf_status_message(IMCBF_STATUS_COUNT), "unknown status");
    /* distinct messages */
    assert_string_not_equal(imcbf_error_message(IMCBF_ERR_NONFINITE_STATE),
                            imcbf_error_message(IMCBF_ERR_NONFINITE_INPUT));
}

/* ------------------------------------------------------------ model */

static void test_model_defaults_and_thrust(void **state)
{
    (void)state;
    imcbf_quad_model_t m;
    imcbf_quad_default_model(&m);
    imcbf_quad_default_model(NULL);
    assert_int_equal(imcbf_quad_validate_model(&m, NULL), IMCBF_OK);
    /* The paper's fit: hover near throttle 0.315, about 8.3 g at full throttle. */
    const double a_full = (double)imcbf_quad_thrust_accel(&m, (imcbf_real_t)1.0);
    assert_true(a_full > 8.2 * 9.81 && a_full < 8.4 * 9.81);
    const double a_hover = (double)imcbf_quad_thrust_accel(&m, (imcbf_real_t)0.315644);
    assert_true(fabs(a_hover - 9.81) < 0.05);
    /* SBUS form at s = 172 + 1639 t for t = 0.6 */
    const double s = 172.0 + 1639.0 * 0.6;
    const double sbus = 2.7508e-5 * s * s - 4.7314e-3 * s;
    assert_true(fabs((double)imcbf_quad_thrust_accel(&m, (imcbf_real_t)0.6) - sbus) < 1e-3);
    /* clamped to U, NaN and NULL give 0 */
    assert_true(imcbf_quad_thrust_accel(&m, (imcbf_real_t)7.0) == imcbf_quad_thrust_accel(&m, (imcbf_real_t)1.0));
    assert_true(imcbf_quad_thrust_accel(&m, (imcbf_real_t)NAN) == (imcbf_real_t)0.0);
    assert_true(imcbf_quad_thrust_accel(NULL, (imcbf_real_t)0.5) == (imcbf_real_t)0.0);
}

static void test_model_validation(void **state)
{
    (void)state;
    imcbf_quad_model_t m;
    assert_int_equal(imcbf_quad_validate_model(NULL, NULL), IMCBF_ERR_NULL_POINTER);
    imcbf_real_t *fields[] = {&m.rate_lag, &m.thrust_coeff[1], &m.gravity, &m.throttle_max, &m.rate_max[0],
                              &m.rate_max[2], &m.position_limit, &m.speed_limit, &m.body_rate_limit};
    for (size_t i = 0; i < sizeof fields / sizeof fields[0]; i++) {
        const imcbf_real_t bad[] = {(imcbf_real_t)NAN, (imcbf_real_t)INFINITY, (imcbf_real_t)-1.0, (imcbf_real_t)0.0};
        for (size_t j = 0; j < 4; j++) {
            imcbf_quad_default_model(&m);
            *fields[i] = bad[j];
            assert_int_equal(imcbf_quad_validate_model(&m, NULL), IMCBF_ERR_INVALID_MODEL);
        }
    }
    imcbf_quad_default_model(&m);
    m.throttle_min = (imcbf_real_t)0.9;
    m.throttle_max = (imcbf_real_t)0.2;
    assert_int_equal(imcbf_quad_validate_model(&m, NULL), IMCBF_ERR_INVALID_MODEL);
    imcbf_quad_default_model(&m);
    m.throttle_max = (imcbf_real_t)0.2; /* cannot lift off */
    assert_int_equal(imcbf_quad_validate_model(&m, NULL), IMCBF_ERR_INVALID_MODEL);
    imcbf_quad_default_model(&m);
    m.rate_max[1] = m.body_rate_limit * (imcbf_real_t)2.0;
    assert_int_equal(imcbf_quad_validate_model(&m, NULL), IMCBF_ERR_INVALID_MODEL);
}

static void test_model_derivative(void **state)
{
    (void)state;
    imcbf_quad_model_t m;
    imcbf_quad_state_t x, d;
    imcbf_quad_input_t u = {0};
    imcbf_quad_default_model(&m);
    cl_level_state(&x, 1.0, 2.0, 3.0);
    x.v[0] = (imcbf_real_t)4.0;
    x.w[2] = (imcbf_real_t)2.0;
    u.throttle = (imcbf_real_t)0.315644;
    u.rate[0] = (imcbf_real_t)1.0;
    assert_int_equal(imcbf_quad_derivative(&m, &x, &u, &d), IMCBF_OK);
    assert_true(fabs((double)d.p[0] - 4.0) < TEST_TOL);
    assert_true(fabs((double)d.v[2]) < 0.05);       /* hover thrust balances gravity */
    assert_true(fabs((double)d.w[0] - 50.0) < 1e-4); /* C (w_des - w) */
    assert_true(fabs((double)d.w[2] + 100.0) < 1e-4);
    /* q' = 1/2 q (x) [0, w] with q = 1: [0, w/2] */
    assert_true(fabs((double)d.q[3] - 1.0) < TEST_TOL);
    assert_true(fabs((double)d.q[0]) < TEST_TOL);
    assert_int_equal(imcbf_quad_derivative(NULL, &x, &u, &d), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_quad_derivative(&m, NULL, &u, &d), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_quad_derivative(&m, &x, NULL, &d), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_quad_derivative(&m, &x, &u, NULL), IMCBF_ERR_NULL_POINTER);
}

static void test_state_validation(void **state)
{
    (void)state;
    imcbf_quad_model_t m;
    imcbf_quad_state_t x;
    imcbf_quad_default_model(&m);
    cl_level_state(&x, 0, 0, 10);
    assert_int_equal(imcbf_quad_validate_state(&m, &x), IMCBF_OK);
    assert_int_equal(imcbf_quad_validate_state(NULL, &x), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_quad_validate_state(&m, NULL), IMCBF_ERR_NULL_POINTER);
    imcbf_real_t *vals = &x.p[0];
    for (int i = 0; i < 13; i++) {
        cl_level_state(&x, 0, 0, 10);
        vals[i] = (imcbf_real_t)NAN;
        assert_int_equal(imcbf_quad_validate_state(&m, &x), IMCBF_ERR_NONFINITE_STATE);
        vals[i] = (imcbf_real_t)-INFINITY;
        assert_int_equal(imcbf_quad_validate_state(&m, &x), IMCBF_ERR_NONFINITE_STATE);
    }
    cl_level_state(&x, 0, 0, 10);
    x.q[0] = (imcbf_real_t)1.5;
    assert_int_equal(imcbf_quad_validate_state(&m, &x), IMCBF_ERR_STATE_OUT_OF_RANGE);
    x.q[0] = (imcbf_real_t)0.0;
    assert_int_equal(imcbf_quad_validate_state(&m, &x), IMCBF_ERR_STATE_OUT_OF_RANGE);
    cl_level_state(&x, 0, 0, 10);
    x.v[1] = m.speed_limit * (imcbf_real_t)1.01;
    assert_int_equal(imcbf_quad_validate_state(&m, &x), IMCBF_ERR_STATE_OUT_OF_RANGE);
    cl_level_state(&x, 0, 0, 10);
    x.w[0] = m.body_rate_limit * (imcbf_real_t)1.01;
    assert_int_equal(imcbf_quad_validate_state(&m, &x), IMCBF_ERR_STATE_OUT_OF_RANGE);
    cl_level_state(&x, 0, 0, 10);
    x.p[2] = m.position_limit * (imcbf_real_t)2.0;
    assert_int_equal(imcbf_quad_validate_state(&m, &x), IMCBF_ERR_STATE_OUT_OF_RANGE);
}

/* ------------------------------------------------------------ fence */

static void test_fence_box_and_h(void **state)
{
    (void)state;
    imcbf_fence_t f;
    imcbf_constraint_t c;
    imcbf_fence_default(&f);
    imcbf_fence_default(NULL);
    assert_int_equal(imcbf_fence_validate(&f, NULL), IMCBF_OK);
    const imcbf_real_t lo[3] = {-10, -20, 1};
    const imcbf_real_t hi[3] = {10, 20, 31};
    assert_int_equal(imcbf_fence_set_box(&f, lo, hi), IMCBF_OK);
    assert_int_equal(f.n_halfspaces, 6U);
    const imcbf_real_t p[3] = {7, 0, 11};
    assert_true(fabs((double)imcbf_fence_h(&f, p, &c) - 3.0) < TEST_TOL);
    assert_int_equal(c.kind, IMCBF_CONSTRAINT_HALFSPACE);
    assert_int_equal(c.index, 0U); /* +x face */
    const imcbf_real_t p2[3] = {0, 0, 1.5};
    assert_true(fabs((double)imcbf_fence_h(&f, p2, &c) - 0.5) < TEST_TOL);
    assert_int_equal(c.index, 5U); /* floor */
    const imcbf_real_t out[3] = {12, 0, 10};
    assert_true(fabs((double)imcbf_fence_h(&f, out, NULL) + 2.0) < TEST_TOL);
    assert_true(imcbf_fence_h(NULL, p, NULL) < (imcbf_real_t)-1e29);
    assert_true(imcbf_fence_h(&f, NULL, NULL) < (imcbf_real_t)-1e29);
    {
        /* a keep-out cylinder attains h where it is the nearest constraint, on and off its axis */
        imcbf_fence_t fc = f;
        const imcbf_real_t cc[2] = {0, 0};
        assert_int_equal(imcbf_fence_add_cylinder(&fc, cc, 2.0), IMCBF_OK);
        const imcbf_real_t near_pole[3] = {3, 0, 11};
        assert_true(fabs((double)imcbf_fence_h(&fc, near_pole, &c) - 1.0) < TEST_TOL);
        assert_int_equal(c.kind, IMCBF_CONSTRAINT_CYLINDER);
        const imcbf_real_t on_axis[3] = {0, 0, 11};
        assert_true(fabs((double)imcbf_fence_h(&fc, on_axis, &c) + 2.0) < TEST_TOL);
        /* the paper's squared box: r^2 - d^2 of the nearest axis */
        imcbf_fence_t fp;
        const imcbf_real_t pc[3] = {0, 0, 16}, pr[3] = {10, 20, 15};
        assert_int_equal(imcbf_fence_set_paper_box(&fp, pc, pr), IMCBF_OK);
        const imcbf_real_t q[3] = {8, 0, 16};
        assert_true(fabs((double)imcbf_fence_h(&fp, q, &c) - 36.0) < 1e3 * TEST_TOL);
        assert_int_equal(c.kind, IMCBF_CONSTRAINT_BOX_AXIS);
        assert_int_equal(c.index, 0U);
        const imcbf_real_t qn[3] = {-8, 0, 16};
        assert_true(fabs((double)imcbf_fence_h(&fp, qn, &c) - 36.0) < 1e3 * TEST_TOL);
    }
    /* bad boxes leave the fence untouched */
    imcbf_fence_t before = f;
    const imcbf_real_t flat[3] = {10, 20, 1};
    assert_int_equal(imcbf_fence_set_box(&f, lo, flat), IMCBF_ERR_INVALID_FENCE);
    const imcbf_real_t nan3[3] = {(imcbf_real_t)NAN, 0, 0};
    assert_int_equal(imcbf_fence_set_box(&f, nan3, hi), IMCBF_ERR_INVALID_FENCE);
    assert_memory_equal(&before, &f, sizeof f);
    assert_int_equal(imcbf_fence_set_box(NULL, lo, hi), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_fence_set_box(&f, NULL, hi), IMCBF_ERR_NULL_POINTER);
}

static void test_fence_paper_box(void **state)
{
    (void)state;
    imcbf_fence_t f;
    imcbf_constraint_t c;
    const imcbf_real_t ctr[3] = {0, 0, 20};
    const imcbf_real_t r[3] = {10, 10, 19.5};
    assert_int_equal(imcbf_fence_set_paper_box(&f, ctr, r), IMCBF_OK);
    assert_int_equal(imcbf_fence_validate(&f, NULL), IMCBF_OK);
    const imcbf_real_t p[3] = {8, 0, 20};
    /* (16): r^2 - (x - c)^2 = 100 - 64 */
    assert_true(fabs((double)imcbf_fence_h(&f, p, &c) - 36.0) < 1e-3);
    assert_int_equal(c.kind, IMCBF_CONSTRAINT_BOX_AXIS);
    assert_int_equal(c.index, 0U);
    /* room of the paper box: its centre (where h is largest, min r_i^2 = 100 m^2) must lie
     * within the bound on both sides of every axis */
    imcbf_fence_room_t room;
    imcbf_fence_room(&f, 0, 1000, &room);
    assert_int_equal(room.has_room, 1U);
    assert_true(fabs((double)room.extent - 39.5) < 1e-3);
    imcbf_fence_room(&f, 100, 1000, &room);
    assert_int_equal(room.has_room, 1U);
    imcbf_fence_room(&f, 101, 1000, &room);
    assert_int_equal(room.has_room, 0U);
    imcbf_fence_room(&f, 0, 19, &room); /* centre z = 20 above the bound */
    assert_int_equal(room.has_room, 0U);
    const imcbf_real_t below[3] = {-30, 0, 5};
    const imcbf_real_t small[3] = {5, 5, 4.5};
    assert_int_equal(imcbf_fence_set_paper_box(&f, below, small), IMCBF_OK);
    imcbf_fence_room(&f, 0, 29, &room); /* centre x = -30 below -bound */
    assert_int_equal(room.has_room, 0U);
    imcbf_fence_room(&f, 0, 30, &room);
    assert_int_equal(room.has_room, 1U);
    assert_int_equal(imcbf_fence_set_paper_box(&f, ctr, r), IMCBF_OK);
    const imcbf_real_t bad[3] = {10, 0, 10};
    assert_int_equal(imcbf_fence_set_paper_box(&f, ctr, bad), IMCBF_ERR_INVALID_FENCE);
    assert_int_equal(imcbf_fence_set_paper_box(NULL, ctr, r), IMCBF_ERR_NULL_POINTER);
    /* no cylinders in paper form */
    const imcbf_real_t cc[2] = {0, 0};
    assert_int_equal(imcbf_fence_add_cylinder(&f, cc, 1), IMCBF_ERR_INVALID_FENCE);
    f.n_halfspaces = 1U;
    assert_int_equal(imcbf_fence_validate(&f, NULL), IMCBF_ERR_INVALID_FENCE);
}

static void test_fence_cylinders_and_validation(void **state)
{
    (void)state;
    imcbf_fence_t f;
    imcbf_constraint_t c;
    imcbf_fence_default(&f);
    const imcbf_real_t cc[2] = {5, 0};
    assert_int_equal(imcbf_fence_add_cylinder(&f, cc, 2), IMCBF_OK);
    const imcbf_real_t p[3] = {9, 3, 20};
    assert_true(fabs((double)imcbf_fence_h(&f, p, &c) - 3.0) < TEST_TOL); /* 5 - 2 */
    assert_int_equal(c.kind, IMCBF_CONSTRAINT_CYLINDER);
    const imcbf_real_t axis[3] = {5, 0, 20};
    assert_true(fabs((double)imcbf_fence_h(&f, axis, NULL) + 2.0) < TEST_TOL);
    assert_int_equal(imcbf_fence_add_cylinder(&f, cc, 0), IMCBF_ERR_INVALID_FENCE);
    assert_int_equal(imcbf_fence_add_cylinder(&f, cc, (imcbf_real_t)NAN), IMCBF_ERR_INVALID_FENCE);
    assert_int_equal(imcbf_fence_add_cylinder(NULL, cc, 1), IMCBF_ERR_NULL_POINTER);
    for (uint32_t i = f.n_cylinders; i < IMCBF_MAX_CYLINDERS; i++) {
        assert_int_equal(imcbf_fence_add_cylinder(&f, cc, 1), IMCBF_OK);
    }
    assert_int_equal(imcbf_fence_add_cylinder(&f, cc, 1), IMCBF_ERR_INVALID_FENCE);
    assert_int_equal(imcbf_fence_validate(&f, NULL), IMCBF_OK);
    /* validation */
    assert_int_equal(imcbf_fence_validate(NULL, NULL), IMCBF_ERR_NULL_POINTER);
    imcbf_fence_default(&f);
    f.halfspaces[2].normal[0] = (imcbf_real_t)0.5; /* not unit */
    assert_int_equal(imcbf_fence_validate(&f, NULL), IMCBF_ERR_INVALID_FENCE);
    imcbf_fence_default(&f);
    f.halfspaces[0].offset = (imcbf_real_t)INFINITY;
    assert_int_equal(imcbf_fence_validate(&f, NULL), IMCBF_ERR_INVALID_FENCE);
    imcbf_fence_default(&f);
    f.n_halfspaces = IMCBF_MAX_HALFSPACES + 1U;
    assert_int_equal(imcbf_fence_validate(&f, NULL), IMCBF_ERR_INVALID_FENCE);
    imcbf_fence_default(&f);
    f.n_halfspaces = 0U;
    assert_int_equal(imcbf_fence_validate(&f, NULL), IMCBF_ERR_INVALID_FENCE);
    imcbf_fence_default(&f);
    f.form = (imcbf_fence_form_t)7;
    assert_int_equal(imcbf_fence_validate(&f, NULL), IMCBF_ERR_INVALID_FENCE);
}

/* ------------------------------------------------------------ backup */

static void test_backup_config(void **state)
{
    (void)state;
    imcbf_backup_config_t b;
    imcbf_backup_default_config(&b);
    imcbf_backup_default_config(NULL);
    assert_int_equal(imcbf_backup_validate_config(&b, NULL), IMCBF_OK);
    assert_int_equal(imcbf_backup_validate_config(NULL, NULL), IMCBF_ERR_NULL_POINTER);
    b.push_gain = (imcbf_real_t)0.05; /* push_gain * delta <= eps: S_B not invariant */
    assert_int_equal(imcbf_backup_validate_config(&b, NULL), IMCBF_ERR_INVALID_BACKUP);
    imcbf_backup_default_config(&b);
    b.tilt_max = (imcbf_real_t)1.6;
    assert_int_equal(imcbf_backup_validate_config(&b, NULL), IMCBF_ERR_INVALID_BACKUP);
    imcbf_backup_default_config(&b);
    b.eps = (imcbf_real_t)NAN;
    assert_int_equal(imcbf_backup_validate_config(&b, NULL), IMCBF_ERR_INVALID_BACKUP);
    imcbf_backup_default_config(&b);
    b.min_vertical_accel = (imcbf_real_t)0.0;
    assert_int_equal(imcbf_backup_validate_config(&b, NULL), IMCBF_ERR_INVALID_BACKUP);
    imcbf_backup_default_config(&b);
    b.push_speed_max = (imcbf_real_t)0.05;
    assert_int_equal(imcbf_backup_validate_config(&b, NULL), IMCBF_ERR_INVALID_BACKUP);
}

static void test_backup_control(void **state)
{
    (void)state;
    imcbf_config_t cfg;
    imcbf_quad_state_t x;
    imcbf_quad_input_t u;
    imcbf_exact_model_config(&cfg);
    /* at rest, level, mid-fence: hover throttle, zero rates */
    cl_level_state(&x, 0, 0, 50);
    assert_int_equal(imcbf_backup_control(&cfg.model, &cfg.fence, &cfg.backup, &x, &u), IMCBF_OK);
    assert_true(fabs((double)imcbf_quad_thrust_accel(&cfg.model, u.throttle) - 9.81) < 1e-3);
    assert_true(fabs((double)u.rate[0]) < TEST_TOL && fabs((double)u.rate[1]) < TEST_TOL);
    /* flying +x: braking tilts the thrust axis toward -x, i.e. a negative pitch rate */
    x.v[0] = (imcbf_real_t)20.0;
    assert_int_equal(imcbf_backup_control(&cfg.model, &cfg.fence, &cfg.backup, &x, &u), IMCBF_OK);
    assert_true(u.rate[1] < (imcbf_real_t)0.0);
    assert_true(input_in_bounds(&cfg.model, &u));
    /* near the +x face at rest: push-off velocity points inward (-x): again tilt toward -x */
    cl_level_state(&x, 49.7, 0, 50);
    assert_int_equal(imcbf_backup_control(&cfg.model, &cfg.fence, &cfg.backup, &x, &u), IMCBF_OK);
    assert_true(u.rate[1] < (imcbf_real_t)0.0);
    /* upside down: full-rate recovery, inside U */
    cl_level_state(&x, 0, 0, 50);
    x.q[0] = (imcbf_real_t)0.0;
    x.q[1] = (imcbf_real_t)1.0;
    assert_int_equal(imcbf_backup_control(&cfg.model, &cfg.fence, &cfg.backup, &x, &u), IMCBF_OK);
    assert_true(input_in_bounds(&cfg.model, &u));
    assert_true(fabs((double)u.rate[0]) > 1.0);
    /* random states: always inside U */
    uint64_t rng = 0x1234567ULL;
    for (int k = 0; k < 2000; k++) {
        cl_level_state(&x, 100.0 * cl_uniform(&rng) - 50.0, 100.0 * cl_uniform(&rng) - 50.0,
                       100.0 * cl_uniform(&rng));
        cl_random_attitude(&rng, M_PI, x.q);
        for (int i = 0; i < 3; i++) {
            x.v[i] = (imcbf_real_t)(100.0 * cl_uniform(&rng) - 50.0);
            x.w[i] = (imcbf_real_t)(60.0 * cl_uniform(&rng) - 30.0);
        }
        assert_int_equal(imcbf_backup_control(&cfg.model, &cfg.fence, &cfg.backup, &x, &u), IMCBF_OK);
        assert_true(input_in_bounds(&cfg.model, &u));
    }
    /* unhappy paths: hover output */
    x.p[0] = (imcbf_real_t)NAN;
    assert_int_equal(imcbf_backup_control(&cfg.model, &cfg.fence, &cfg.backup, &x, &u), IMCBF_ERR_NONFINITE_STATE);
    assert_true(fabs((double)imcbf_quad_thrust_accel(&cfg.model, u.throttle) - 9.81) < 1e-3);
    assert_true(u.rate[0] == (imcbf_real_t)0.0);
    cl_level_state(&x, 0, 0, 50);
    cfg.backup.eps = (imcbf_real_t)-1.0;
    assert_int_equal(imcbf_backup_control(&cfg.model, &cfg.fence, &cfg.backup, &x, &u), IMCBF_ERR_INVALID_BACKUP);
    assert_int_equal(imcbf_backup_control(NULL, &cfg.fence, &cfg.backup, &x, &u), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_backup_control(&cfg.model, &cfg.fence, &cfg.backup, &x, NULL), IMCBF_ERR_NULL_POINTER);
}

/** The slide of a backup flow: kept along the binding face, braked across it, zero by slide_time. */
static void test_backup_slide(void **state)
{
    (void)state;
    imcbf_config_t cfg;
    imcbf_quad_state_t x;
    imcbf_quad_input_t u;
    imcbf_quad_input_t u_fresh;
    imcbf_backup_slide_t sl;
    imcbf_exact_model_config(&cfg);
    /* 0.5 m from the +x face, moving along it at 14 m/s and into it at 1 m/s, high above the floor */
    cl_level_state(&x, 49.5, 0, 60);
    x.v[0] = (imcbf_real_t)1.0;
    x.v[1] = (imcbf_real_t)14.0;
    assert_int_equal(imcbf_backup_slide_start(&cfg.fence, &cfg.backup, &x, &sl), IMCBF_OK);
    assert_true(fabs((double)sl.velocity_mps[0]) < 1e-9);        /* the normal speed is removed */
    assert_true(fabs((double)sl.velocity_mps[1] - 14.0) < 1e-9); /* the tangential speed is kept */
    /* coast, then ramp: the slide ends by slide_time, 14 m/s at 30 m/s^2 ramps over 0.467 s */
    assert_true(fabs((double)sl.coast_s - (1.0 - 14.0 / 30.0)) < 1e-6);
    /* pi at the start of the flow is pi with that slide */
    assert_int_equal(imcbf_backup_control(&cfg.model, &cfg.fence, &cfg.backup, &x, &u_fresh), IMCBF_OK);
    assert_int_equal(imcbf_backup_control_slide(&cfg.model, &cfg.fence, &cfg.backup, &x, &sl, &u), IMCBF_OK);
    assert_true(u.throttle == u_fresh.throttle && u.rate[0] == u_fresh.rate[0] && u.rate[1] == u_fresh.rate[1]);
    /* the backup keeps the slide: no roll toward -y (braking y would roll the thrust axis to -y) */
    assert_true(fabs((double)u.rate[0]) < 1e-6);
    for (int k = 0; k < 40; k++) {
        assert_int_equal(imcbf_backup_slide_advance(&cfg.backup, (imcbf_real_t)0.025, &sl), IMCBF_OK);
    }
    assert_true(sl.coast_s == (imcbf_real_t)0.0 && sl.velocity_mps[0] == (imcbf_real_t)0.0 &&
                sl.velocity_mps[1] == (imcbf_real_t)0.0);
    /* another face ahead cuts the coast: 10 m from the +y face, whose room may shrink to the
     * binding +x face's 0.5 m: 14 (coast + ramp / 2) = 10 - 0.5 */
    cl_level_state(&x, 49.5, 40, 60);
    x.v[1] = (imcbf_real_t)14.0;
    assert_int_equal(imcbf_backup_slide_start(&cfg.fence, &cfg.backup, &x, &sl), IMCBF_OK);
    assert_true(fabs((double)sl.coast_s - ((9.5 / 14.0) - (0.5 * 14.0 / 30.0))) < 1e-6);
    /* a slide faster than slide_decel * slide_time is scaled down to it */
    cfg.backup.slide_time = (imcbf_real_t)0.2;
    cl_level_state(&x, 49.5, -40, 60);
    x.v[1] = (imcbf_real_t)14.0;
    assert_int_equal(imcbf_backup_slide_start(&cfg.fence, &cfg.backup, &x, &sl), IMCBF_OK);
    assert_true(fabs((double)sl.velocity_mps[1] - 6.0) < 1e-6 && sl.coast_s == (imcbf_real_t)0.0);
    cfg.backup.slide_time = (imcbf_real_t)1.0;
    /* the paper's backup: no slide */
    cfg.backup.slide_decel = (imcbf_real_t)0.0;
    assert_int_equal(imcbf_backup_slide_start(&cfg.fence, &cfg.backup, &x, &sl), IMCBF_OK);
    assert_true(sl.velocity_mps[0] == (imcbf_real_t)0.0 && sl.velocity_mps[1] == (imcbf_real_t)0.0 &&
                sl.coast_s == (imcbf_real_t)0.0);
    /* unhappy paths: a zero slide, the hover input, the slide left unchanged */
    cfg.backup.slide_decel = (imcbf_real_t)-1.0;
    sl.velocity_mps[0] = (imcbf_real_t)3.0;
    assert_int_equal(imcbf_backup_slide_start(&cfg.fence, &cfg.backup, &x, &sl), IMCBF_ERR_INVALID_BACKUP);
    assert_true(sl.velocity_mps[0] == (imcbf_real_t)0.0);
    assert_int_equal(imcbf_backup_slide_advance(&cfg.backup, (imcbf_real_t)0.01, &sl), IMCBF_ERR_INVALID_BACKUP);
    cfg.backup.slide_decel = (imcbf_real_t)30.0;
    assert_int_equal(imcbf_backup_slide_start(NULL, &cfg.backup, &x, &sl), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_backup_slide_start(&cfg.fence, &cfg.backup, &x, NULL), IMCBF_ERR_NULL_POINTER);
    x.v[0] = (imcbf_real_t)INFINITY;
    assert_int_equal(imcbf_backup_slide_start(&cfg.fence, &cfg.backup, &x, &sl), IMCBF_ERR_NONFINITE_STATE);
    x.v[0] = (imcbf_real_t)0.0;
    sl.velocity_mps[0] = (imcbf_real_t)2.0;
    sl.velocity_mps[1] = (imcbf_real_t)0.0;
    sl.coast_s = (imcbf_real_t)0.5;
    assert_int_equal(imcbf_backup_slide_advance(&cfg.backup, (imcbf_real_t)NAN, &sl), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    assert_int_equal(imcbf_backup_slide_advance(&cfg.backup, (imcbf_real_t)-0.1, &sl), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    assert_int_equal(imcbf_backup_slide_advance(&cfg.backup, (imcbf_real_t)11.0, &sl), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    assert_int_equal(imcbf_backup_slide_advance(NULL, (imcbf_real_t)0.1, &sl), IMCBF_ERR_NULL_POINTER);
    assert_true(sl.velocity_mps[0] == (imcbf_real_t)2.0 && sl.coast_s == (imcbf_real_t)0.5);
    sl.coast_s = (imcbf_real_t)NAN;
    assert_int_equal(imcbf_backup_slide_advance(&cfg.backup, (imcbf_real_t)0.1, &sl), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    sl.coast_s = (imcbf_real_t)0.0;
    sl.velocity_mps[1] = (imcbf_real_t)NAN;
    assert_int_equal(imcbf_backup_control_slide(&cfg.model, &cfg.fence, &cfg.backup, &x, &sl, &u),
                     IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    assert_true(fabs((double)imcbf_quad_thrust_accel(&cfg.model, u.throttle) - 9.81) < 1e-3);
    assert_int_equal(imcbf_backup_control_slide(&cfg.model, &cfg.fence, &cfg.backup, &x, NULL, &u),
                     IMCBF_ERR_NULL_POINTER);
    /* every NULL argument on its own */
    sl.velocity_mps[1] = (imcbf_real_t)0.0;
    assert_int_equal(imcbf_backup_slide_start(&cfg.fence, NULL, &x, &sl), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_backup_slide_start(&cfg.fence, &cfg.backup, NULL, &sl), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_backup_slide_advance(&cfg.backup, (imcbf_real_t)0.1, NULL), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_backup_control_slide(NULL, &cfg.fence, &cfg.backup, &x, &sl, &u), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_backup_control_slide(&cfg.model, NULL, &cfg.backup, &x, &sl, &u), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_backup_control_slide(&cfg.model, &cfg.fence, NULL, &x, &sl, &u), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_backup_control_slide(&cfg.model, &cfg.fence, &cfg.backup, NULL, &sl, &u),
                     IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_backup_control_slide(&cfg.model, &cfg.fence, &cfg.backup, &x, &sl, NULL),
                     IMCBF_ERR_NULL_POINTER);
    /* an invalid model: the idle input */
    {
        imcbf_quad_model_t bad = cfg.model;
        bad.rate_lag = (imcbf_real_t)-1.0;
        assert_int_equal(imcbf_backup_control_slide(&bad, &cfg.fence, &cfg.backup, &x, &sl, &u), IMCBF_ERR_INVALID_MODEL);
        assert_true(u.throttle == (imcbf_real_t)0.0 && u.rate[0] == (imcbf_real_t)0.0);
    }
    /* a slide that starts over keep-out cylinders (the distance form's other faces) */
    {
        imcbf_fence_t fc = cfg.fence;
        imcbf_quad_state_t xc;
        fc.n_cylinders = 1U;
        fc.cylinders[0].center[0] = (imcbf_real_t)10.0;
        fc.cylinders[0].center[1] = (imcbf_real_t)0.0;
        fc.cylinders[0].radius = (imcbf_real_t)2.0;
        cl_level_state(&xc, 7.5, 0, 60); /* 0.5 m from the pole, passing it along y at 14 m/s */
        xc.v[1] = (imcbf_real_t)14.0;
        assert_int_equal(imcbf_backup_slide_start(&fc, &cfg.backup, &xc, &sl), IMCBF_OK);
        assert_true(fabs((double)sl.velocity_mps[1] - 14.0) < 1e-6 && fabs((double)sl.velocity_mps[0]) < 1e-6);
    }
}

static void test_backup_set(void **state)
{
    (void)state;
    imcbf_config_t cfg;
    imcbf_quad_state_t x;
    imcbf_exact_model_config(&cfg);
    cl_level_state(&x, 0, 0, 50);
    /* at rest far from faces: weight * eps */
    assert_true(fabs((double)imcbf_backup_set_h(&cfg.fence, &cfg.backup, &x) - 5.0) < TEST_TOL);
    x.v[2] = (imcbf_real_t)1.1;
    assert_true(fabs((double)imcbf_backup_set_h(&cfg.fence, &cfg.backup, &x) + 50.0) < 1e-6);
    assert_true(imcbf_backup_set_h(NULL, &cfg.backup, &x) < (imcbf_real_t)-1e29);
}

/* ------------------------------------------------------------ settings, regulation */

static void test_settings(void **state)
{
    (void)state;
    imcbf_settings_t s;
    imcbf_default_settings(&s);
    imcbf_default_settings(NULL);
    assert_int_equal(imcbf_validate_settings(&s, NULL), IMCBF_OK);
    assert_int_equal(imcbf_validate_settings(NULL, NULL), IMCBF_ERR_NULL_POINTER);
    /* 1.8 s horizon (60 x 30 ms) */
    assert_true(fabs((double)s.fine_step_dt * s.fine_steps + (double)s.step_dt * (s.steps - s.fine_steps) - 1.8) < 1e-6);
    assert_true(s.regulation == IMCBF_REGULATION_EXP);
    s.fine_steps = s.steps + 1U;
    assert_int_equal(imcbf_validate_settings(&s, NULL), IMCBF_ERR_INVALID_SETTINGS);
    imcbf_default_settings(&s);
    s.fine_step_dt = (imcbf_real_t)0.004; /* not a multiple of 2.5 ms */
    assert_int_equal(imcbf_validate_settings(&s, NULL), IMCBF_ERR_INVALID_SETTINGS);
    imcbf_default_settings(&s);
    s.steps = 0U;
    assert_int_equal(imcbf_validate_settings(&s, NULL), IMCBF_ERR_INVALID_SETTINGS);
    imcbf_default_settings(&s);
    s.steps = IMCBF_MAX_STEPS + 1U;
    assert_int_equal(imcbf_validate_settings(&s, NULL), IMCBF_ERR_INVALID_SETTINGS);
    imcbf_default_settings(&s);
    s.step_dt = (imcbf_real_t)0.041; /* not a multiple of 2.5 ms */
    assert_int_equal(imcbf_validate_settings(&s, NULL), IMCBF_ERR_INVALID_SETTINGS);
    imcbf_default_settings(&s);
    s.beta = (imcbf_real_t)NAN;
    assert_int_equal(imcbf_validate_settings(&s, NULL), IMCBF_ERR_INVALID_SETTINGS);
    imcbf_default_settings(&s);
    s.v_perp_min = (imcbf_real_t)100.0; /* above v_perp_max */
    assert_int_equal(imcbf_validate_settings(&s, NULL), IMCBF_ERR_INVALID_SETTINGS);
    imcbf_default_settings(&s);
    s.mode = (imcbf_mode_t)9;
    assert_int_equal(imcbf_validate_settings(&s, NULL), IMCBF_ERR_INVALID_SETTINGS);
    imcbf_default_settings(&s);
    s.integrator = (imcbf_integrator_t)9;
    assert_int_equal(imcbf_validate_settings(&s, NULL), IMCBF_ERR_INVALID_SETTINGS);
    imcbf_default_settings(&s);
    s.passthrough_tol = (imcbf_real_t)0.5;
    assert_int_equal(imcbf_validate_settings(&s, NULL), IMCBF_ERR_INVALID_SETTINGS);
}

static void test_regulation(void **state)
{
    (void)state;
    imcbf_settings_t s;
    imcbf_default_settings(&s);
    assert_true(imcbf_regulation(&s, (imcbf_real_t)0.0, (imcbf_real_t)10.0) == (imcbf_real_t)0.0);
    assert_true(imcbf_regulation(&s, (imcbf_real_t)-3.0, (imcbf_real_t)10.0) == (imcbf_real_t)0.0);
    assert_true(imcbf_regulation(&s, (imcbf_real_t)NAN, (imcbf_real_t)10.0) == (imcbf_real_t)0.0);
    assert_true(imcbf_regulation(&s, (imcbf_real_t)INFINITY, (imcbf_real_t)10.0) == (imcbf_real_t)0.0);
    assert_true(imcbf_regulation(NULL, (imcbf_real_t)1.0, (imcbf_real_t)1.0) == (imcbf_real_t)0.0);
    assert_true(imcbf_regulation(&s, (imcbf_real_t)1e6, (imcbf_real_t)10.0) == (imcbf_real_t)1.0);
    /* (19): 1 - exp(-beta h / v), with the paper-like beta = 2 1/s */
    s.regulation = IMCBF_REGULATION_EXP_VPERP;
    s.beta = (imcbf_real_t)2.0;
    const double l = (double)imcbf_regulation(&s, (imcbf_real_t)2.0, (imcbf_real_t)20.0);
    assert_true(fabs(l - (1.0 - exp(-(double)s.beta * 2.0 / 20.0))) < 1e-6);
    /* v_perp clamped to [1, 60] */
    assert_true(imcbf_regulation(&s, (imcbf_real_t)0.1, (imcbf_real_t)0.0) ==
                imcbf_regulation(&s, (imcbf_real_t)0.1, (imcbf_real_t)1.0));
    assert_true(imcbf_regulation(&s, (imcbf_real_t)1.0, (imcbf_real_t)500.0) ==
                imcbf_regulation(&s, (imcbf_real_t)1.0, (imcbf_real_t)60.0));
    assert_true(imcbf_regulation(&s, (imcbf_real_t)1.0, (imcbf_real_t)NAN) ==
                imcbf_regulation(&s, (imcbf_real_t)1.0, (imcbf_real_t)60.0));
    /* (10), the default, ignores v_perp */
    imcbf_default_settings(&s);
    assert_true(imcbf_regulation(&s, (imcbf_real_t)0.2, (imcbf_real_t)33.0) ==
                imcbf_regulation(&s, (imcbf_real_t)0.2, (imcbf_real_t)3.0));
    assert_true(fabs((double)imcbf_regulation(&s, (imcbf_real_t)0.2, (imcbf_real_t)33.0) - (1.0 - exp(-0.2 * (double)s.beta))) < 1e-6);
    /* pass-through: exactly 1 once exp(-x) < tol */
    s.passthrough_tol = (imcbf_real_t)1e-3;
    const double h_star = log(1000.0) / (double)s.beta; /* exp(-beta h*) = 1e-3 */
    assert_true(imcbf_regulation(&s, (imcbf_real_t)(1.01 * h_star), (imcbf_real_t)1.0) == (imcbf_real_t)1.0);
    assert_true(imcbf_regulation(&s, (imcbf_real_t)(0.99 * h_star), (imcbf_real_t)1.0) < (imcbf_real_t)1.0);
}

/* ------------------------------------------------------------ proof assumptions */

/* The libm property that imcbf_exp_neg's contract states (proofs/theory.md section 6): on
 * [0, 80], 0 < exp(-x) <= 1, at most EXP_REL_ERR (2 ulp) above the exact value (long
 * double reference), and no errno or FE_INVALID/OVERFLOW/UNDERFLOW/DIVBYZERO. */
#ifdef IMCBF_USE_FLOAT
#define EXP_REL_ERR 0x1p-22L /* imcbf_exp_rel_err of include/imcbf/imcbf_types.h (ACSL) */
#else
#define EXP_REL_ERR 0x1p-51L
#endif

static void check_exp_neg(imcbf_real_t x)
{
    const int raised = FE_INVALID | FE_OVERFLOW | FE_UNDERFLOW | FE_DIVBYZERO;
    errno = 0;
    (void)feclearexcept(FE_ALL_EXCEPT);
    const imcbf_real_t e = imcbf_exp_neg(x);
    assert_int_equal(fetestexcept(raised), 0);
    assert_int_equal(errno, 0);
    assert_true((e > (imcbf_real_t)0.0) && (e <= (imcbf_real_t)1.0));
    assert_true((long double)e <= expl(-(long double)x) * (1.0L + EXP_REL_ERR));
}

static void test_exp_assumption(void **state)
{
    (void)state;
    uint32_t k;
    /* a uniform grid of [0, 80] with both ends */
    for (k = 0U; k <= 400000U; k++) {
        check_exp_neg((imcbf_real_t)(80.0 * (double)k / 400000.0));
    }
    /* every binade near 0 (x down to the smallest subnormal) */
    for (imcbf_real_t x = (imcbf_real_t)1.0; x > (imcbf_real_t)0.0; x *= (imcbf_real_t)0.5) {
        check_exp_neg(x);
    }
    /* a stride through the bit patterns of [0, 80] (every 2^k-th value of the real type) */
#ifdef IMCBF_USE_FLOAT
    for (uint32_t b = 0U; b <= 0x42A00000U; b += 251U) { /* 0x42A00000 = 80.0f */
        float x;
        (void)memcpy(&x, &b, sizeof(x));
        check_exp_neg(x);
    }
#else
    for (uint64_t b = 0U; b <= 0x4054000000000000ULL; b += 0x1000000000ULL + 7U) { /* 80.0 */
        double x;
        (void)memcpy(&x, &b, sizeof(x));
        check_exp_neg(x);
    }
#endif
    /* the edges of the domain the contract does not cover are not called by the library */
    assert_true(imcbf_exp_neg((imcbf_real_t)0.0) == (imcbf_real_t)1.0);
}

/* The IEEE-754 encoding fact of the contracts of imcbf_is_finite and imcbf_is_finite_at: the result is non-zero exactly for
 * the finite values, on every exponent, both signs, several mantissas (signalling NaNs too),
 * without raising FE_INVALID. */
static void test_is_finite_assumption(void **state)
{
    (void)state;
#ifdef IMCBF_USE_FLOAT
    typedef uint32_t bits_t;
    const uint32_t mant_bits = 23U;
    const uint32_t exp_max = 0xFFU;
#else
    typedef uint64_t bits_t;
    const uint32_t mant_bits = 52U;
    const uint32_t exp_max = 0x7FFU;
#endif
    const bits_t one = 1U;
    const bits_t mant_mask = (one << mant_bits) - 1U;
    const bits_t mantissas[5] = {0U, 1U, one << (mant_bits - 1U), (one << (mant_bits - 1U)) - 1U, mant_mask};
    uint32_t ex;
    for (ex = 0U; ex <= exp_max; ex++) {
        for (uint32_t sign = 0U; sign < 2U; sign++) {
            for (uint32_t m = 0U; m < 5U; m++) {
                const bits_t b = ((bits_t)sign << (mant_bits + (exp_max == 0xFFU ? 8U : 11U))) |
                                 ((bits_t)ex << mant_bits) | mantissas[m];
                imcbf_real_t x;
                (void)memcpy(&x, &b, sizeof(x));
                (void)feclearexcept(FE_ALL_EXCEPT);
                const uint32_t f = imcbf_is_finite(x);
                const uint32_t f_at = imcbf_is_finite_at(&x);
                assert_int_equal(fetestexcept(FE_INVALID), 0);
                assert_int_equal(f_at, f);
                assert_int_equal(f != 0U, ex != exp_max);
                assert_int_equal(f != 0U, isfinite(x) != 0);
            }
        }
    }
    assert_true(imcbf_is_finite((imcbf_real_t)NAN) == 0U);
    assert_true(imcbf_is_finite((imcbf_real_t)-INFINITY) == 0U);
    assert_true(imcbf_is_finite((imcbf_real_t)0.0) == 1U);
}

/* The trip count of the loops over a run-time count: the count, never more than the capacity. */
static void test_count_cap(void **state)
{
    (void)state;
    assert_int_equal(imcbf_count_cap(0U, 8U), 0U);
    assert_int_equal(imcbf_count_cap(7U, 8U), 7U);
    assert_int_equal(imcbf_count_cap(8U, 8U), 8U);
    assert_int_equal(imcbf_count_cap(9U, 8U), 8U);
    assert_int_equal(imcbf_count_cap(UINT32_MAX, 8U), 8U);
    assert_int_equal(imcbf_count_cap(5U, 0U), 0U);
}

/* A unit vector's component bounded to [-1, 1]: a value inside passes unchanged, one a rounding
 * above or below is brought to the bound, a NaN stays a NaN (imcbf_clamp would make it -1). */
static void test_unit_bound(void **state)
{
    (void)state;
    const imcbf_real_t one = (imcbf_real_t)1.0;
#ifdef IMCBF_USE_FLOAT
    const imcbf_real_t above = nextafterf(one, 2.0f);
#else
    const imcbf_real_t above = nextafter(one, 2.0);
#endif
    assert_true(imcbf_unit_bound((imcbf_real_t)0.25) == (imcbf_real_t)0.25);
    assert_true(imcbf_unit_bound((imcbf_real_t)-0.75) == (imcbf_real_t)-0.75);
    assert_true(imcbf_unit_bound(one) == one);
    assert_true(imcbf_unit_bound(-one) == -one);
    assert_true(imcbf_unit_bound(above) == one);
    assert_true(imcbf_unit_bound(-above) == -one);
    assert_true(imcbf_unit_bound((imcbf_real_t)INFINITY) == one);
    assert_true(imcbf_unit_bound((imcbf_real_t)-INFINITY) == -one);
    assert_true(isnan(imcbf_unit_bound((imcbf_real_t)NAN)));
}

/* A rule that names a bound reports it (IMCBF_LIMITS_BOUND, limit_lo); one that names none does not. */
static void test_check_rule_bound(void **state)
{
    (void)state;
    imcbf_check_t c;
    imcbf_validation_t r;
    imcbf_check_begin(&c, IMCBF_PART_SETTINGS, IMCBF_ERR_INVALID_SETTINGS);
    imcbf_check_rule(&c, 0U, "plan_buffer_len", IMCBF_VALIDATION_NO_INDEX, IMCBF_RULE_TOO_SHORT, "", "",
                     (imcbf_real_t)3.0, (imcbf_real_t)40.0);
    assert_int_equal(imcbf_check_end(&c, &r), IMCBF_ERR_INVALID_SETTINGS);
    assert_int_equal(r.rule, IMCBF_RULE_TOO_SHORT);
    assert_int_equal(r.limits, IMCBF_LIMITS_BOUND);
    assert_true(r.value == (imcbf_real_t)3.0 && r.limit_lo == (imcbf_real_t)40.0);
    imcbf_check_begin(&c, IMCBF_PART_SETTINGS, IMCBF_ERR_INVALID_SETTINGS);
    imcbf_check_rule(&c, 0U, "mode", IMCBF_VALIDATION_NO_INDEX, IMCBF_RULE_UNSUPPORTED, "", "", (imcbf_real_t)1.0,
                     (imcbf_real_t)2.0);
    assert_int_equal(imcbf_check_end(&c, &r), IMCBF_ERR_INVALID_SETTINGS);
    assert_int_equal(r.limits, IMCBF_LIMITS_NONE);
}

/* ------------------------------------------------------------ filter */

/* Every state component and every pilot input component in turn a signalling NaN (and a
 * quiet NaN, +Inf): the step rejects it with its error, puts out a finite input in U and
 * raises no FE_INVALID (the values are classified by their bits before any is read). */
static void test_filter_step_nonfinite_bits(void **state)
{
    (void)state;
    static imcbf_real_t plan[IMCBF_PLAN_BUFFER_LEN(IMCBF_DEFAULT_STEPS, IMCBF_QUAD_INPUTS)];
    static imcbf_filter_t f;
    imcbf_config_t cfg;
#ifdef IMCBF_USE_FLOAT
    const uint32_t patterns[3] = {0x7F800001U, 0x7FC00000U, 0x7F800000U};
#else
    const uint64_t patterns[3] = {0x7FF0000000000001ULL, 0x7FF8000000000000ULL, 0x7FF0000000000000ULL};
#endif
    imcbf_exact_model_config(&cfg);
    assert_int_equal(imcbf_filter_init(&f, &cfg, plan, (uint32_t)(sizeof plan / sizeof plan[0])), IMCBF_OK);
    for (uint32_t k = 0U; k < 3U; k++) {
        for (uint32_t c = 0U; c < 17U; c++) {
            imcbf_quad_state_t x = {{0.0, 0.0, 10.0}, {1.0, 0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};
            imcbf_quad_input_t pilot = {0.5, {0.0, 0.0, 0.0}};
            imcbf_quad_input_t out;
            imcbf_diagnostics_t d;
            imcbf_real_t *target = (c < 3U) ? &x.p[c] : (c < 7U) ? &x.q[c - 3U] : (c < 10U) ? &x.v[c - 7U]
                                 : (c < 13U) ? &x.w[c - 10U] : (c == 13U) ? &pilot.throttle : &pilot.rate[c - 14U];
            (void)memcpy(target, &patterns[k], sizeof(*target));
            (void)feclearexcept(FE_ALL_EXCEPT);
            const imcbf_error_t err = imcbf_filter_step(&f, &x, &pilot, &out, &d);
            assert_int_equal(fetestexcept(FE_INVALID), 0);
            assert_int_equal(err, (c < 13U) ? IMCBF_ERR_NONFINITE_STATE : IMCBF_ERR_NONFINITE_INPUT);
            assert_int_equal(d.error, err);
            assert_int_equal(d.status, (c < 13U) ? IMCBF_STATUS_REJECTED_HOLD : IMCBF_STATUS_REJECTED_BACKUP);
            assert_true((out.throttle >= cfg.model.throttle_min) && (out.throttle <= cfg.model.throttle_max));
            for (uint32_t i = 0U; i < 3U; i++) {
                assert_true((out.rate[i] >= -cfg.model.rate_max[i]) && (out.rate[i] <= cfg.model.rate_max[i]));
            }
        }
    }
}

static void test_filter_init(void **state)
{
    (void)state;
    imcbf_config_t cfg;
    imcbf_filter_t f;
    imcbf_exact_model_config(&cfg);
    imcbf_exact_model_config(NULL);
    assert_int_equal(imcbf_validate_config(&cfg, NULL), IMCBF_OK);
    assert_int_equal(imcbf_validate_config(NULL, NULL), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_filter_init(&f, &cfg, plan, TEST_PLAN_LEN), IMCBF_OK);
    assert_int_equal(imcbf_filter_init(NULL, &cfg, plan, TEST_PLAN_LEN), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_filter_init(&f, NULL, plan, TEST_PLAN_LEN), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_filter_init(&f, &cfg, NULL, TEST_PLAN_LEN), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_filter_init(&f, &cfg, plan, IMCBF_PLAN_BUFFER_LEN(cfg.settings.steps, 4U) - 1U),
                     IMCBF_ERR_BUFFER_TOO_SMALL);
    assert_int_equal(imcbf_filter_init(&f, &cfg, plan, IMCBF_PLAN_BUFFER_LEN(cfg.settings.steps, 4U)), IMCBF_OK);
    cfg.model.gravity = (imcbf_real_t)NAN;
    assert_int_equal(imcbf_filter_init(&f, &cfg, plan, TEST_PLAN_LEN), IMCBF_ERR_INVALID_MODEL);
    imcbf_exact_model_config(&cfg);
    cfg.fence.n_halfspaces = 0U;
    assert_int_equal(imcbf_filter_init(&f, &cfg, plan, TEST_PLAN_LEN), IMCBF_ERR_INVALID_FENCE);
    imcbf_exact_model_config(&cfg);
    cfg.backup.velocity_gain = (imcbf_real_t)-1.0;
    assert_int_equal(imcbf_filter_init(&f, &cfg, plan, TEST_PLAN_LEN), IMCBF_ERR_INVALID_BACKUP);
    imcbf_exact_model_config(&cfg);
    cfg.settings.steps = 0U;
    assert_int_equal(imcbf_filter_init(&f, &cfg, plan, TEST_PLAN_LEN), IMCBF_ERR_INVALID_SETTINGS);
    imcbf_exact_model_config(&cfg);
    cfg.settings.step_dt = (imcbf_real_t)0.1; /* 40 rad/s x 0.1 s > 2 rad per step */
    assert_int_equal(imcbf_validate_config(&cfg, NULL), IMCBF_ERR_INVALID_SETTINGS);
    /* reset */
    imcbf_exact_model_config(&cfg);
    assert_int_equal(imcbf_filter_init(&f, &cfg, plan, TEST_PLAN_LEN), IMCBF_OK);
    assert_int_equal(imcbf_filter_reset(&f), IMCBF_OK);
    assert_int_equal(imcbf_filter_reset(NULL), IMCBF_ERR_NULL_POINTER);
    imcbf_filter_t raw;
    memset(&raw, 0, sizeof raw);
    assert_int_equal(imcbf_filter_reset(&raw), IMCBF_ERR_NOT_INITIALISED);
}

static void test_filter_step_happy(void **state)
{
    (void)state;
    imcbf_config_t cfg;
    imcbf_filter_t f;
    imcbf_quad_state_t x;
    imcbf_quad_input_t pilot = {(imcbf_real_t)0.4, {(imcbf_real_t)1.0, (imcbf_real_t)-2.0, (imcbf_real_t)0.5}};
    imcbf_quad_input_t out;
    imcbf_diagnostics_t d;
    imcbf_exact_model_config(&cfg);
    assert_int_equal(imcbf_filter_init(&f, &cfg, plan, TEST_PLAN_LEN), IMCBF_OK);
    cl_level_state(&x, 0, 0, 50);
    /* first step in certified mode: the candidate is the backup (no lambda certified yet) */
    assert_int_equal(imcbf_filter_step(&f, &x, &pilot, &out, &d), IMCBF_OK);
    assert_int_equal(d.status, IMCBF_STATUS_BACKUP);
    assert_int_equal(d.certified, 1U);
    assert_true(d.lambda == (imcbf_real_t)0.0);
    assert_true(d.lambda_next == (imcbf_real_t)1.0);
    assert_true(fabs((double)d.h - 49.5) < 1e-6);
    assert_true(d.h_implicit > (imcbf_real_t)4.0);
    assert_true(d.time_to_violation_s == (imcbf_real_t)-1.0);
    /* second step: passive, bit for bit */
    assert_int_equal(imcbf_filter_step(&f, &x, &pilot, &out, &d), IMCBF_OK);
    assert_int_equal(d.status, IMCBF_STATUS_PASSIVE);
    assert_memory_equal(&out, &pilot, sizeof out);
    assert_int_equal(d.pilot_clamped, 0U);
    /* diag may be NULL */
    assert_int_equal(imcbf_filter_step(&f, &x, &pilot, &out, NULL), IMCBF_OK);
    /* clamped pilot */
    imcbf_quad_input_t wild = {(imcbf_real_t)3.0, {(imcbf_real_t)100.0, 0, 0}};
    assert_int_equal(imcbf_filter_step(&f, &x, &wild, &out, &d), IMCBF_OK);
    assert_int_equal(d.pilot_clamped, 1U);
    assert_true(out.throttle == cfg.model.throttle_max && out.rate[0] == cfg.model.rate_max[0]);
    /* evaluate and predict */
    imcbf_real_t hi;
    assert_int_equal(imcbf_filter_evaluate(&f, &x, &hi, &d), IMCBF_OK);
    assert_true(hi > (imcbf_real_t)4.0 && d.lambda == (imcbf_real_t)1.0);
    static imcbf_quad_state_t traj[IMCBF_MAX_STEPS + 1U];
    assert_int_equal(imcbf_filter_predict(&f, &x, traj, IMCBF_MAX_STEPS + 1U), IMCBF_OK);
    assert_true(fabs((double)traj[cfg.settings.steps].p[2] - 50.0) < 1e-3); /* hover stays put */
    assert_int_equal(imcbf_filter_predict(&f, &x, traj, cfg.settings.steps), IMCBF_ERR_BUFFER_TOO_SMALL);
    assert_int_equal(imcbf_filter_predict(NULL, &x, traj, 10U), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_filter_evaluate(&f, NULL, &hi, &d), IMCBF_ERR_NULL_POINTER);
    hi = (imcbf_real_t)7.0;
    assert_int_equal(imcbf_filter_evaluate(NULL, &x, &hi, &d), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(d.error, IMCBF_ERR_NULL_POINTER);
    assert_true(hi == (imcbf_real_t)7.0); /* nothing written through the other arguments */
    assert_int_equal(imcbf_filter_evaluate(&f, &x, NULL, &d), IMCBF_ERR_NULL_POINTER);
}

static void test_filter_step_unhappy(void **state)
{
    (void)state;
    imcbf_config_t cfg;
    imcbf_filter_t f;
    imcbf_quad_state_t x;
    imcbf_quad_input_t pilot = {(imcbf_real_t)0.4, {0, 0, 0}};
    imcbf_quad_input_t out;
    imcbf_diagnostics_t d;
    for (int mode = 0; mode < 2; mode++) {
        imcbf_exact_model_config(&cfg);
        cfg.settings.mode = (imcbf_mode_t)mode;
        assert_int_equal(imcbf_filter_init(&f, &cfg, plan, TEST_PLAN_LEN), IMCBF_OK);
        cl_level_state(&x, 0, 0, 50);
        /* NULLs */
        assert_int_equal(imcbf_filter_step(NULL, &x, &pilot, &out, &d), IMCBF_ERR_NULL_POINTER);
        assert_true(out.throttle == (imcbf_real_t)0.0);
        assert_int_equal(imcbf_filter_step(&f, NULL, &pilot, &out, &d), IMCBF_ERR_NULL_POINTER);
        assert_true(input_in_bounds(&cfg.model, &out) && out.throttle > (imcbf_real_t)0.3);
        assert_int_equal(imcbf_filter_step(&f, &x, NULL, &out, &d), IMCBF_ERR_NULL_POINTER);
        assert_int_equal(imcbf_filter_step(&f, &x, &pilot, NULL, &d), IMCBF_ERR_NULL_POINTER);
        assert_int_equal(d.error, IMCBF_ERR_NULL_POINTER);
        /* not initialised */
        imcbf_filter_t raw;
        memset(&raw, 0, sizeof raw);
        assert_int_equal(imcbf_filter_step(&raw, &x, &pilot, &out, &d), IMCBF_ERR_NOT_INITIALISED);
        assert_true(input_in_bounds(&cfg.model, &out));
        /* two good steps so that a plan exists */
        assert_int_equal(imcbf_filter_step(&f, &x, &pilot, &out, &d), IMCBF_OK);
        assert_int_equal(imcbf_filter_step(&f, &x, &pilot, &out, &d), IMCBF_OK);
        const imcbf_quad_input_t last = out;
        /* NaN / Inf state: hold or follow the plan, finite output in U */
        imcbf_real_t *vals = &x.p[0];
        for (int i = 0; i < 13; i++) {
            const imcbf_real_t bad[] = {(imcbf_real_t)NAN, (imcbf_real_t)INFINITY, (imcbf_real_t)-INFINITY};
            for (int j = 0; j < 3; j++) {
                cl_level_state(&x, 0, 0, 50);
                vals[i] = bad[j];
                assert_int_equal(imcbf_filter_step(&f, &x, &pilot, &out, &d), IMCBF_ERR_NONFINITE_STATE);
                assert_int_equal(d.status, IMCBF_STATUS_REJECTED_HOLD);
                assert_true(input_in_bounds(&cfg.model, &out));
                assert_true(d.lambda == (imcbf_real_t)0.0);
                assert_true(isfinite((double)d.h) && isfinite((double)d.h_implicit));
            }
        }
        if (mode == (int)IMCBF_MODE_PAPER) {
            assert_memory_equal(&out, &last, sizeof out); /* hold */
        }
        /* quaternion far from unit norm */
        cl_level_state(&x, 0, 0, 50);
        x.q[0] = (imcbf_real_t)3.0;
        assert_int_equal(imcbf_filter_step(&f, &x, &pilot, &out, &d), IMCBF_ERR_STATE_OUT_OF_RANGE);
        assert_int_equal(d.status, IMCBF_STATUS_REJECTED_HOLD);
        assert_true(input_in_bounds(&cfg.model, &out));
        /* NaN pilot: backup */
        cl_level_state(&x, 0, 0, 50);
        imcbf_quad_input_t badp = {(imcbf_real_t)NAN, {0, 0, 0}};
        assert_int_equal(imcbf_filter_step(&f, &x, &badp, &out, &d), IMCBF_ERR_NONFINITE_INPUT);
        assert_int_equal(d.status, IMCBF_STATUS_REJECTED_BACKUP);
        assert_true(input_in_bounds(&cfg.model, &out));
        assert_true(fabs((double)imcbf_quad_thrust_accel(&cfg.model, out.throttle) - 9.81) < 0.1);
        badp.throttle = (imcbf_real_t)0.5;
        badp.rate[2] = (imcbf_real_t)-INFINITY;
        assert_int_equal(imcbf_filter_step(&f, &x, &badp, &out, &d), IMCBF_ERR_NONFINITE_INPUT);
        assert_true(input_in_bounds(&cfg.model, &out));
        /* recovery after bad input */
        assert_int_equal(imcbf_filter_step(&f, &x, &pilot, &out, &d), IMCBF_OK);
        assert_int_equal(imcbf_filter_step(&f, &x, &pilot, &out, &d), IMCBF_OK);
        assert_int_equal(d.status, IMCBF_STATUS_PASSIVE);
    }
}

/* ------------------------------------------------------------ generic engine and pendulum */

static void test_pendulum_and_generic(void **state)
{
    (void)state;
    imcbf_pendulum_params_t p;
    imcbf_generic_model_t m;
    imcbf_settings_t s;
    imcbf_generic_filter_t f;
    static imcbf_real_t gplan[IMCBF_PLAN_BUFFER_LEN(IMCBF_MAX_STEPS, 1U)];
    imcbf_pendulum_default_params(&p);
    imcbf_pendulum_default_params(NULL);
    assert_int_equal(imcbf_pendulum_model(&m, &p), IMCBF_OK);
    assert_int_equal(imcbf_pendulum_model(NULL, &p), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_pendulum_model(&m, NULL), IMCBF_ERR_NULL_POINTER);
    imcbf_pendulum_params_t bad = p;
    bad.gain[0] = (imcbf_real_t)0.5; /* does not stabilise sin(theta) */
    assert_int_equal(imcbf_pendulum_model(&m, &bad), IMCBF_ERR_INVALID_MODEL);
    bad = p;
    bad.delta = (imcbf_real_t)NAN;
    assert_int_equal(imcbf_pendulum_model(&m, &bad), IMCBF_ERR_INVALID_MODEL);
    assert_int_equal(imcbf_pendulum_model(&m, &p), IMCBF_OK);
    imcbf_generic_default_settings(&s);
    imcbf_generic_default_settings(NULL);
    assert_int_equal(imcbf_generic_init(&f, &m, &s, gplan, IMCBF_PLAN_BUFFER_LEN(s.steps, 1U)), IMCBF_OK);
    assert_int_equal(imcbf_generic_init(&f, &m, &s, gplan, 3U), IMCBF_ERR_BUFFER_TOO_SMALL);
    assert_int_equal(imcbf_generic_init(NULL, &m, &s, gplan, 400U), IMCBF_ERR_NULL_POINTER);
    imcbf_settings_t s2 = s;
    s2.integrator = IMCBF_INTEGRATOR_LAG_EXACT;
    assert_int_equal(imcbf_generic_init(&f, &m, &s2, gplan, 400U), IMCBF_ERR_INVALID_SETTINGS);
    s2 = s;
    s2.regulation = IMCBF_REGULATION_EXP_VPERP;
    assert_int_equal(imcbf_generic_init(&f, &m, &s2, gplan, 400U), IMCBF_ERR_INVALID_SETTINGS);
    imcbf_generic_model_t m2 = m;
    m2.dynamics = NULL;
    assert_int_equal(imcbf_generic_init(&f, &m2, &s, gplan, 400U), IMCBF_ERR_INVALID_MODEL);
    m2 = m;
    m2.u_min[0] = (imcbf_real_t)5.0;
    assert_int_equal(imcbf_generic_init(&f, &m2, &s, gplan, 400U), IMCBF_ERR_INVALID_MODEL);
    assert_int_equal(imcbf_generic_init(&f, &m, &s, gplan, 400U), IMCBF_OK);

    /* integrate: RK4 far more accurate than Euler on the small-angle solution */
    const imcbf_real_t x0[2] = {(imcbf_real_t)0.01, 0};
    const imcbf_real_t u0[1] = {0};
    imcbf_real_t xe[2], xr[2];
    assert_int_equal(imcbf_generic_integrate(&m, IMCBF_INTEGRATOR_EULER, x0, u0, (imcbf_real_t)0.1, xe), IMCBF_OK);
    assert_int_equal(imcbf_generic_integrate(&m, IMCBF_INTEGRATOR_RK4, x0, u0, (imcbf_real_t)0.1, xr), IMCBF_OK);
    const double exact = 0.01 * cosh(0.1);
    assert_true(fabs((double)xr[0] - exact) < 1e-7);
    assert_true(fabs((double)xe[0] - exact) > 1e-5);
    assert_int_equal(imcbf_generic_integrate(&m, IMCBF_INTEGRATOR_LAG_EXACT, x0, u0, (imcbf_real_t)0.1, xr),
                     IMCBF_ERR_INVALID_SETTINGS);
    assert_int_equal(imcbf_generic_integrate(NULL, IMCBF_INTEGRATOR_RK4, x0, u0, (imcbf_real_t)0.1, xr),
                     IMCBF_ERR_NULL_POINTER);

    /* steps */
    imcbf_real_t x[2] = {0, 0};
    imcbf_real_t ud[1] = {2};
    imcbf_real_t uo[1];
    imcbf_diagnostics_t d;
    assert_int_equal(imcbf_generic_step(&f, x, ud, uo, (uint32_t)(sizeof uo / sizeof uo[0]), &d), IMCBF_OK);
    assert_int_equal(imcbf_generic_step(&f, x, ud, uo, (uint32_t)(sizeof uo / sizeof uo[0]), &d), IMCBF_OK);
    assert_int_equal(d.status, IMCBF_STATUS_PASSIVE);
    assert_true(uo[0] == ud[0]);
    imcbf_real_t hI;
    assert_int_equal(imcbf_generic_evaluate(&f, x, &hI, NULL), IMCBF_OK);
    assert_true(hI > (imcbf_real_t)0.0);
    x[1] = (imcbf_real_t)NAN;
    assert_int_equal(imcbf_generic_step(&f, x, ud, uo, (uint32_t)(sizeof uo / sizeof uo[0]), &d), IMCBF_ERR_NONFINITE_STATE);
    assert_int_equal(d.status, IMCBF_STATUS_REJECTED_HOLD);
    assert_true(isfinite((double)uo[0]) && fabs((double)uo[0]) <= 4.0);
    assert_int_equal(imcbf_generic_evaluate(&f, x, &hI, NULL), IMCBF_ERR_NONFINITE_STATE);
    x[1] = (imcbf_real_t)50.0;
    assert_int_equal(imcbf_generic_step(&f, x, ud, uo, (uint32_t)(sizeof uo / sizeof uo[0]), &d), IMCBF_ERR_STATE_OUT_OF_RANGE);
    x[1] = 0;
    ud[0] = (imcbf_real_t)INFINITY;
    assert_int_equal(imcbf_generic_step(&f, x, ud, uo, (uint32_t)(sizeof uo / sizeof uo[0]), &d), IMCBF_ERR_NONFINITE_INPUT);
    assert_int_equal(d.status, IMCBF_STATUS_REJECTED_BACKUP);
    assert_true(isfinite((double)uo[0]));
    ud[0] = (imcbf_real_t)9.0;
    assert_int_equal(imcbf_generic_step(&f, x, ud, uo, (uint32_t)(sizeof uo / sizeof uo[0]), &d), IMCBF_OK);
    assert_int_equal(d.pilot_clamped, 1U);
    assert_true(fabs((double)uo[0]) <= 4.0);
    assert_int_equal(imcbf_generic_step(NULL, x, ud, uo, (uint32_t)(sizeof uo / sizeof uo[0]), &d), IMCBF_ERR_NULL_POINTER);
    imcbf_generic_filter_t raw;
    memset(&raw, 0, sizeof raw);
    assert_int_equal(imcbf_generic_step(&raw, x, ud, uo, (uint32_t)(sizeof uo / sizeof uo[0]), &d), IMCBF_ERR_NOT_INITIALISED);
    assert_int_equal(imcbf_generic_evaluate(&raw, x, &hI, NULL), IMCBF_ERR_NOT_INITIALISED);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_messages),
        cmocka_unit_test(test_model_defaults_and_thrust),
        cmocka_unit_test(test_model_validation),
        cmocka_unit_test(test_model_derivative),
        cmocka_unit_test(test_state_validation),
        cmocka_unit_test(test_fence_box_and_h),
        cmocka_unit_test(test_fence_paper_box),
        cmocka_unit_test(test_fence_cylinders_and_validation),
        cmocka_unit_test(test_backup_config),
        cmocka_unit_test(test_backup_control),
        cmocka_unit_test(test_backup_slide),
        cmocka_unit_test(test_backup_set),
        cmocka_unit_test(test_settings),
        cmocka_unit_test(test_regulation),
        cmocka_unit_test(test_exp_assumption),
        cmocka_unit_test(test_is_finite_assumption),
        cmocka_unit_test(test_count_cap),
        cmocka_unit_test(test_unit_bound),
        cmocka_unit_test(test_check_rule_bound),
        cmocka_unit_test(test_filter_step_nonfinite_bits),
        cmocka_unit_test(test_filter_init),
        cmocka_unit_test(test_filter_step_happy),
        cmocka_unit_test(test_filter_step_unhappy),
        cmocka_unit_test(test_pendulum_and_generic),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
