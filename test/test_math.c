/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file test_math.c
 * @brief The internal helpers whose contracts the proofs assume (lib/imcbf_math.h): exp(-x) on
 *        [0, 80], the bit-level finiteness test, the loop count cap and the unit bound.
 */
#include <errno.h>
#include <fenv.h>
#include "test_util.h"
#include "imcbf_math.h" /* internal: the helpers whose contracts the proofs assume */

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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_exp_assumption),
        cmocka_unit_test(test_is_finite_assumption),
        cmocka_unit_test(test_count_cap),
        cmocka_unit_test(test_unit_bound),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
