/**
 * @file imcbf_math.h
 * @brief Internal: math functions mapped to the real type, and branch-free helpers.
 *
 * Only functions with ACSL specifications in Frama-C's libc are used from math.h
 * (sqrt, exp, tan, fabs); min/max/clamp are written here, branch-free, so that the analyses
 * see the same operations whatever the values.
 *
 * Every library source includes this header, so it also holds the firmware guard: the test-only
 * sabotage switches (IMCBF_PLANTED_BUG for the campaign and fuzzer checks, IMCBF_PROOF_BROKEN_*
 * for the proof gates) stop the build of any firmware (an ARM target, or a build that CMake marks
 * with IMCBF_FIRMWARE_BUILD).
 */
#ifndef IMCBF_MATH_H
#define IMCBF_MATH_H

#include <math.h>
#include <stddef.h>
#include <string.h>
#include "imcbf/imcbf_types.h"

#if defined(__arm__) || defined(IMCBF_FIRMWARE_BUILD)
#if defined(IMCBF_PLANTED_BUG) || defined(IMCBF_PLANTED_BUG_TRACK) || defined(IMCBF_PLANTED_BUG_SATURATION) || \
    defined(IMCBF_PROOF_BROKEN_REBOUND) || \
    defined(IMCBF_PROOF_BROKEN_WP)
#error "test-only sabotage (IMCBF_PLANTED_BUG* / IMCBF_PROOF_BROKEN_*) cannot be compiled into a firmware build"
#endif
#endif

#ifdef IMCBF_USE_FLOAT
#define IMCBF_SQRT(x) imcbf_sqrt(x)
#define IMCBF_EXP(x) expf(x)
#define IMCBF_TAN(x) tanf(x)
#define IMCBF_FABS(x) fabsf(x)
#else
#define IMCBF_SQRT(x) imcbf_sqrt(x)
#define IMCBF_EXP(x) exp(x)
#define IMCBF_TAN(x) tan(x)
#define IMCBF_FABS(x) fabs(x)
#endif

/** Smallest magnitude used to guard a division or normalisation. */
#define IMCBF_TINY IMCBF_REAL(1.0e-9)
/** Value of h reported when it cannot be evaluated (NULL argument, rejected state). */
#define IMCBF_H_INVALID IMCBF_REAL(-1.0e30)

/**
 * Square root of a sum of squares. Such a sum is never negative in floating point either, but
 * a non-relational analysis (Frama-C Eva) cannot see that a[0]*b[0] with a == b is a square:
 * the explicit lower cut at 0 gives it the bound, and is a no-op on every value the library
 * computes (a NaN argument still gives NaN, it is not masked).
 */
static inline imcbf_real_t imcbf_sqrt(imcbf_real_t x)
{
#ifdef IMCBF_USE_FLOAT
    return sqrtf((x < IMCBF_REAL(0.0)) ? IMCBF_REAL(0.0) : x);
#else
    return sqrt((x < IMCBF_REAL(0.0)) ? IMCBF_REAL(0.0) : x);
#endif
}

/* WP (proofs/wp/run_wp.sh) inlines min, max and clamp (-inline-calls): no contract needed. */
static inline imcbf_real_t imcbf_min(imcbf_real_t a, imcbf_real_t b) { return (a < b) ? a : b; }
static inline imcbf_real_t imcbf_max(imcbf_real_t a, imcbf_real_t b) { return (a > b) ? a : b; }
static inline imcbf_real_t imcbf_clamp(imcbf_real_t x, imcbf_real_t lo, imcbf_real_t hi)
{
    return imcbf_min(imcbf_max(x, lo), hi);
}

/**
 * A component of a unit vector bounded to [-1, 1]: a no-op on the components of a normalised
 * vector (up to rounding) that gives a non-relational analysis (Frama-C Eva) their range, which
 * it cannot relate to the norm. Unlike imcbf_clamp, a NaN passes (for a validation to reject).
 */
static inline imcbf_real_t imcbf_unit_bound(imcbf_real_t x)
{
    return (x > IMCBF_REAL(1.0)) ? IMCBF_REAL(1.0) : ((x < IMCBF_REAL(-1.0)) ? IMCBF_REAL(-1.0) : x);
}

/**
 * Trip count of a loop over a count n and an array of compile-time capacity cap: n, or cap if n
 * exceeds it. Every loop over a run-time count is bounded this way (`i < imcbf_count_cap(n, CAP)`),
 * so that it never runs past the array whatever the count, validated or not.
 */
static inline uint32_t imcbf_count_cap(uint32_t n, uint32_t cap) { return (n < cap) ? n : cap; }

/**
 * exp(-x) for x in [0, 80]. The contract is the libm property assumed in proofs/theory.md
 * section 6 (exp on [-80, 0] is positive, at most 1 and at most 2 ulp above the real
 * exponential; no errno, no exception: exp(-80) = 1.8e-35 is a normal float), checked over the
 * domain in both builds by test_api (test_exp_assumption); WP uses it, Eva checks libm_range.
 */
/*@ requires arg_range: 0.0 <= x <= 80.0;
    assigns \nothing;
    ensures libm_range: 0.0 < \result <= 1.0;
    ensures libm_value: \result <= imcbf_exp_neg_r(x) * (1.0 + imcbf_exp_rel_err); */
static inline imcbf_real_t imcbf_exp_neg(imcbf_real_t x) { return IMCBF_EXP(-x); }
/**
 * 1 if *p is neither NaN nor infinite, classified by the exponent bits of the object at p: no
 * real is read (its bits are copied), so no floating-point instruction runs and a signalling
 * NaN raises no FE_INVALID (fuzz_api runs with FE_INVALID trapped), and an analysis sees no read
 * of a value that may not be finite. The contract is the IEEE-754 encoding fact assumed in
 * proofs/theory.md section 6 (WP cannot read the bits of a real; tested by test_api on every
 * class of value in both builds).
 */
/*@ requires valid: \valid_read(p);
    assigns \result \from *p;
    ensures flag: \result == 0 || \result == 1;
    ensures ieee_finite_at: \result != 0 <==> \is_finite(*p); */
static inline uint32_t imcbf_is_finite_at(const imcbf_real_t *p)
{
#ifdef IMCBF_USE_FLOAT
    uint32_t bits;
    /* cppcheck-suppress misra-c2012-21.15 ; MISRA.md D6: IEEE-754 bits of a real */
    (void)memcpy(&bits, p, sizeof(bits));
    return (((bits >> 23U) & 0xFFU) != 0xFFU) ? 1U : 0U;
#else
    uint64_t bits;
    /* cppcheck-suppress misra-c2012-21.15 ; MISRA.md D6: IEEE-754 bits of a real */
    (void)memcpy(&bits, p, sizeof(bits));
    return (((bits >> 52U) & 0x7FFU) != 0x7FFU) ? 1U : 0U;
#endif
}

/** 1 if x is neither NaN nor infinite: imcbf_is_finite_at of the argument's copy. */
/*@ assigns \result \from x;
    ensures ieee_finite: \result != 0 <==> \is_finite(x); */
static inline uint32_t imcbf_is_finite(imcbf_real_t x)
{
    return imcbf_is_finite_at(&x);
}

/** *dst = *src by its bits: no real is read (a signalling NaN stays as it is and raises nothing). */
/*@ requires valid: \valid(dst) && \valid_read(src);
    assigns *dst \from *src; */
static inline void imcbf_copy_real(imcbf_real_t *dst, const imcbf_real_t *src)
{
    (void)memcpy(dst, src, sizeof(*dst));
}

/** 1 if x is finite and in [lo, hi]: the range check of the validators. */
static inline uint32_t imcbf_in_range(imcbf_real_t x, imcbf_real_t lo, imcbf_real_t hi)
{
    return ((imcbf_is_finite(x) != 0U) && (x >= lo) && (x <= hi)) ? 1U : 0U;
}

static inline imcbf_real_t imcbf_dot3(const imcbf_real_t a[3], const imcbf_real_t b[3])
{
    return (a[0] * b[0]) + (a[1] * b[1]) + (a[2] * b[2]);
}

#endif /* IMCBF_MATH_H */
