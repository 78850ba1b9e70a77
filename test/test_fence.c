/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file test_fence.c
 * @brief The fence (lib/imcbf_fence.c): the distance-form box and its h, the paper box, keep-out
 *        cylinders and validation.
 */
#include "test_util.h"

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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fence_box_and_h),
        cmocka_unit_test(test_fence_paper_box),
        cmocka_unit_test(test_fence_cylinders_and_validation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
