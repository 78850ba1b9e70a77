/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file eva_nondet.h
 * @brief Non-deterministic reals for the Frama-C Eva entry points (proofs/eva/run_eva.sh); not
 *        part of any build.
 */
#ifndef EVA_NONDET_H
#define EVA_NONDET_H

#include <stdint.h>
#include <string.h>
#include "__fc_builtin.h"
#include "imcbf/imcbf_types.h"

/** Any value in [lo, hi] of the build's real type (binary64, or binary32 with IMCBF_USE_FLOAT). */
static imcbf_real_t eva_real_interval(imcbf_real_t lo, imcbf_real_t hi)
{
#ifdef IMCBF_USE_FLOAT
    return Frama_C_float_interval(lo, hi);
#else
    return Frama_C_double_interval(lo, hi);
#endif
}

/** *dst = any value in [lo, hi], or any non-finite bit pattern: +-Inf and every NaN (quiet or
 *  signalling, either sign, any payload), written through memory as the bits of an integer, so
 *  that no real is read to make it. */
static void eva_any_real(imcbf_real_t *dst, imcbf_real_t lo, imcbf_real_t hi)
{
    if (Frama_C_nondet(0, 1) != 0) {
        *dst = eva_real_interval(lo, hi);
    } else {
#ifdef IMCBF_USE_FLOAT
        const uint32_t sign = (Frama_C_nondet(0, 1) != 0) ? 0x80000000U : 0U;
        const uint32_t bits = sign | 0x7F800000U | Frama_C_unsigned_int_interval(0U, 0x007FFFFFU);
#else
        const uint64_t sign = (Frama_C_nondet(0, 1) != 0) ? 0x8000000000000000ULL : 0ULL;
        const uint64_t bits = sign | 0x7FF0000000000000ULL |
                              Frama_C_unsigned_long_long_interval(0ULL, 0x000FFFFFFFFFFFFFULL);
#endif
        (void)memcpy(dst, &bits, sizeof bits);
    }
}

#endif /* EVA_NONDET_H */
