/**
 * @file imcbf_math.h
 * @brief Internal: math functions mapped to the real type, and branch-free helpers.
 *
 * Only functions with ACSL specifications in Frama-C's libc are used from math.h
 * (sqrt, exp, tan, fabs); min/max/clamp are written here (see DESIGN.md section 5).
 */
#ifndef IMCBF_MATH_H
#define IMCBF_MATH_H

#include <math.h>
#include <stddef.h>
#include <string.h>
#include "imcbf/imcbf_types.h"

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

static inline imcbf_real_t imcbf_min(imcbf_real_t a, imcbf_real_t b) { return (a < b) ? a : b; }
static inline imcbf_real_t imcbf_max(imcbf_real_t a, imcbf_real_t b) { return (a > b) ? a : b; }
static inline imcbf_real_t imcbf_clamp(imcbf_real_t x, imcbf_real_t lo, imcbf_real_t hi)
{
    return imcbf_min(imcbf_max(x, lo), hi);
}
/**
 * 1 if x is neither NaN nor infinite. Classified by its exponent bits, not by isfinite(): a
 * floating-point comparison of a signalling NaN raises FE_INVALID, and the API must accept
 * any bit pattern without raising (found by fuzz_api with FE_INVALID trapped).
 */
static inline uint32_t imcbf_is_finite(imcbf_real_t x)
{
#ifdef IMCBF_USE_FLOAT
    uint32_t bits;
    /* cppcheck-suppress misra-c2012-21.15 ; MISRA.md D6: IEEE-754 bits of a real */
    (void)memcpy(&bits, &x, sizeof(bits));
    return (((bits >> 23U) & 0xFFU) != 0xFFU) ? 1U : 0U;
#else
    uint64_t bits;
    /* cppcheck-suppress misra-c2012-21.15 ; MISRA.md D6: IEEE-754 bits of a real */
    (void)memcpy(&bits, &x, sizeof(bits));
    return (((bits >> 52U) & 0x7FFU) != 0x7FFU) ? 1U : 0U;
#endif
}

static inline imcbf_real_t imcbf_dot3(const imcbf_real_t a[3], const imcbf_real_t b[3])
{
    return (a[0] * b[0]) + (a[1] * b[1]) + (a[2] * b[2]);
}

#endif /* IMCBF_MATH_H */
