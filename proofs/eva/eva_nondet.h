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

/** *dst = any value in [lo, hi], or any non-finite bit pattern: +-Inf and every NaN (quiet or
 *  signalling, either sign, any payload), written through memory as the bits of an integer, so
 *  that no real is read to make it. */
static void eva_any_real(imcbf_real_t *dst, imcbf_real_t lo, imcbf_real_t hi)
{
    if (Frama_C_nondet(0, 1) != 0) {
        *dst = Frama_C_double_interval(lo, hi);
    } else {
        const uint64_t sign = (Frama_C_nondet(0, 1) != 0) ? 0x8000000000000000ULL : 0ULL;
        const uint64_t bits = sign | 0x7FF0000000000000ULL |
                              Frama_C_unsigned_long_long_interval(0ULL, 0x000FFFFFFFFFFFFFULL);
        (void)memcpy(dst, &bits, sizeof bits);
    }
}

#endif /* EVA_NONDET_H */
